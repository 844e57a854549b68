"""``POST /api/robots`` bodies: JSON (``{"urdf"}`` / ``{"dh"}``), a zip, or a folder's files, and the
one-file download of a user robot (docs/LAB_PROTOCOL.md, "User robots").

Reading an upload, checking it, loading its meshes and building the robot run in a worker thread
bounded by :data:`UPLOAD_LIMITER`, never on the event loop: the lab's sockets and the other requests
go on while a large package is processed."""

from __future__ import annotations

import io
import json
import zipfile
from collections.abc import Callable

import anyio
from anyio import to_thread
from fastapi import HTTPException, Request
from fastapi.exceptions import RequestValidationError
from pydantic import ValidationError

from app.dynamics import package
from app.dynamics.chain import ModelError, Robot

from .registry import RobotRegistry
from .schemas import RobotCreate

#: at most this many uploads are processed at once (each holds up to MAX_UNPACKED_BYTES in memory)
UPLOAD_LIMITER = anyio.CapacityLimiter(2)
ZIP_TYPES = ("application/zip", "application/x-zip-compressed", "application/octet-stream")
ZIP_TYPES_B = tuple(t.encode() for t in ZIP_TYPES)
#: the request body of a zip or folder upload (the archive bound plus room for the form's framing)
MAX_UPLOAD_BODY = package.MAX_ARCHIVE_BYTES + 1_000_000

#: the request body schemas shown at /docs (the route reads the body itself)
OPENAPI_BODY = {
    "requestBody": {
        "required": True,
        "content": {
            "application/json": {"schema": RobotCreate.model_json_schema()},
            "multipart/form-data": {
                "schema": {
                    "type": "object",
                    "properties": {
                        "file": {
                            "type": "array",
                            "items": {"type": "string", "format": "binary"},
                            "description": "a .zip of the description package, a downloaded robot "
                            "(.zip or .json), or a folder's files named by their paths in the folder",
                        },
                        "tip": {"type": "string"},
                        "locked": {"type": "string", "description": "JSON object: joint → value"},
                        "urdf_path": {"type": "string", "description": "which URDF of the upload"},
                    },
                }
            },
            "application/zip": {"schema": {"type": "string", "format": "binary"}},
        },
    }
}


def _json_job(registry: RobotRegistry, raw: bytes) -> Callable[[], Robot]:
    try:
        data = json.loads(raw)
    except (ValueError, UnicodeDecodeError):
        raise HTTPException(422, "the body is not valid JSON") from None
    try:
        body = RobotCreate.model_validate(data)
    except ValidationError as exc:
        raise RequestValidationError(exc.errors()) from None
    return lambda: registry.add(urdf=body.urdf, dh=body.dh, tip=body.tip, locked=body.locked)


def _locked(text: str | None) -> dict[str, float] | None:
    if not text:
        return None
    try:
        value = json.loads(text)
        assert isinstance(value, dict)
        return {str(k): float(v) for k, v in value.items()}
    except (ValueError, TypeError, AssertionError):
        raise ModelError("'locked' must be a JSON object of joint names and numbers") from None


async def robot_from_request(request: Request, registry: RobotRegistry) -> Robot:
    """Build the robot a ``POST /api/robots`` asks for (see the module doc)."""
    ctype = request.headers.get("content-type", "").split(";")[0].strip().lower()
    if ctype == "multipart/form-data":
        form = await request.form(max_files=package.MAX_FILES + 1, max_fields=20, max_part_size=200_000)
        uploads = [v for k, v in form.multi_items() if k in ("file", "files") and not isinstance(v, str)]
        fields = {k: v for k, v in form.multi_items() if isinstance(v, str)}
        if not uploads:
            raise ModelError("the form has no file: send the package as 'file' (a .zip or a folder's files)")

        def job() -> Robot:
            parts = [(u.filename or "upload", u.file.read()) for u in uploads]
            tip, locked = fields.get("tip") or None, _locked(fields.get("locked"))
            if len(parts) == 1 and parts[0][0].lower().endswith(".json"):
                return _json_job(registry, parts[0][1])()
            single = len(parts) == 1
            if single and (
                parts[0][0].lower().endswith(".zip") or zipfile.is_zipfile(io.BytesIO(parts[0][1]))
            ):
                files = package.read_zip(parts[0][1])
            else:
                files = package.read_files(parts)
            return registry.add_package(
                files, urdf_path=fields.get("urdf_path") or None, tip=tip, locked=locked
            )

        try:
            return await to_thread.run_sync(job, limiter=UPLOAD_LIMITER)
        finally:
            await form.close()
    if ctype in ZIP_TYPES:
        data = await request.body()
        q = request.query_params

        def zip_job() -> Robot:
            files = package.read_zip(data)
            return registry.add_package(files, urdf_path=q.get("urdf_path"), tip=q.get("tip"))

        return await to_thread.run_sync(zip_job, limiter=UPLOAD_LIMITER)
    return await to_thread.run_sync(_json_job(registry, await request.body()), limiter=UPLOAD_LIMITER)


def download(registry: RobotRegistry, robot_id: str) -> tuple[bytes, str, str]:
    """A user robot as one file: (content, media type, file name). A URDF robot is a zip with the
    URDF, its files at their paths and the manifest ``robodyn-robot.json``; a DH robot its table as
    JSON (``{"dh": …}``, the body ``POST /api/robots`` takes). Either, uploaded anywhere, gives the
    same id."""
    d = registry.definition(robot_id)
    if d["kind"] == "dh":
        text = json.dumps({"dh": d["dh"]}, indent=2, ensure_ascii=False) + "\n"
        return text.encode(), "application/json", f"{robot_id}.json"
    buf = io.BytesIO()
    manifest = {
        "format": "robodyn-robot",
        "version": 1,
        "id": robot_id,
        "urdf": d["urdf_path"],
        "tip": d["tip"],
        "locked": d["locked"],
        "files": d["files"],
    }
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        zf.writestr(package.MANIFEST, json.dumps(manifest, indent=2, ensure_ascii=False) + "\n")
        zf.writestr(d["urdf_path"], d["urdf"].encode("utf-8"))
        for rel, sha in d["files"].items():
            zf.writestr(rel, registry.store.read(sha))
    return buf.getvalue(), "application/zip", f"{robot_id}.zip"
