"""A user's robot description package: an uploaded zip (or a folder's files) → the URDF and its meshes.

An upload is untrusted. :func:`read_zip` and :func:`read_files` check it before anything is written:
at most :data:`MAX_ARCHIVE_BYTES` uploaded, :data:`MAX_UNPACKED_BYTES` unpacked (counted while
inflating, so a zip bomb's lying headers do not help it), :data:`MAX_FILES` files; no absolute paths,
no ``..``, no symlinks, no encrypted entries, no duplicates. Too large → :class:`TooLarge` (HTTP 413),
anything else wrong → :class:`~.chain.ModelError` (422).

:func:`collect` picks the URDF (the manifest's, the one named, or the only ``.urdf``) and resolves its
mesh references *inside the upload only*: ``package://pkg/p`` (and ``package:///pkg/p``) as the file
whose path ends in ``pkg/p`` (else in ``p``), a relative path against the URDF's folder, ``file://`` and
absolute paths by their longest trailing part found in the upload. References to the app's own
``package://example-robot-data/…`` meshes stay as they are (the app resolves those). The package kept
is the URDF, the meshes it references and their material/texture companions (``.mtl``, images) in the
same folders, with the folders' common prefix removed — so a zip of the package folder and a zip of
its contents are the same package.

:func:`definition_id` gives the content-derived id: ``user-`` + 12 hex digits of the SHA-256 of the
canonical JSON of the definition (URDF text, file paths with their SHA-256, tip, locked — or the DH
table), so the same definition has the same id on any machine.
"""

from __future__ import annotations

import hashlib
import io
import json
import posixpath
import stat
import struct
import zipfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

from .chain import ModelError
from .urdf_checks import resolve_mesh
from .urdf_tree import parse_urdf

#: bytes: the uploaded archive (or all files of a folder upload) together
MAX_ARCHIVE_BYTES = 50_000_000
#: bytes: all files of the package unpacked
MAX_UNPACKED_BYTES = 200_000_000
MAX_FILES = 2000
#: triangles of all meshes a robot draws (each reference counted); over it the largest meshes are dropped
MAX_TRIANGLES = 2_000_000
MESH_EXTENSIONS = {".stl", ".obj", ".dae", ".ply", ".glb", ".gltf", ".off"}
#: files a mesh file may read beside itself (OBJ materials, textures, glTF buffers)
COMPANION_EXTENSIONS = {".mtl", ".png", ".jpg", ".jpeg", ".tga", ".bmp", ".tif", ".tiff", ".gif", ".bin"}
MANIFEST = "robodyn-robot.json"
APP_PACKAGES = ("example-robot-data",)
_IGNORED = ("__MACOSX/",)


class TooLarge(ModelError):
    """The upload is over one of the bounds (HTTP 413)."""


def clean_name(name: str) -> str:
    """A file name of the upload as a relative POSIX path, refused if it could leave the upload.

    >>> clean_name("pkg\\\\meshes/./a.stl")
    'pkg/meshes/a.stl'
    >>> clean_name("../etc/passwd")
    Traceback (most recent call last):
    app.dynamics.chain.ModelError: the upload's file '../etc/passwd' leaves its folder ('..')
    """
    raw = name
    name = name.replace("\\", "/")
    if name.startswith("/") or (len(name) > 1 and name[1] == ":"):
        raise ModelError(f"the upload's file '{raw[:200]}' has an absolute path")
    parts = [p for p in name.split("/") if p not in ("", ".")]
    if ".." in parts:
        raise ModelError(f"the upload's file '{raw[:200]}' leaves its folder ('..')")
    if not parts or any(len(p) > 255 or "\x00" in p for p in parts):
        raise ModelError(f"the upload's file name '{raw[:200]}' is not usable")
    return "/".join(parts)


def _ignored(name: str) -> bool:
    return name.startswith(_IGNORED) or PurePosixPath(name).name in (".DS_Store", "Thumbs.db")


def read_zip(data: bytes) -> dict[str, bytes]:
    """The files of a zip archive (path → bytes), checked against the bounds in the module doc."""
    if len(data) > MAX_ARCHIVE_BYTES:
        raise TooLarge(f"the archive is larger than {MAX_ARCHIVE_BYTES // 1_000_000} MB")
    if not zipfile.is_zipfile(io.BytesIO(data)):
        raise ModelError("the upload is not a zip archive (send a .zip, a folder's files or URDF text)")
    try:
        zf = zipfile.ZipFile(io.BytesIO(data))
        infos = zf.infolist()
    except (zipfile.BadZipFile, ValueError, NotImplementedError) as exc:
        raise ModelError(f"the zip archive cannot be read: {exc}") from None
    if len(infos) > MAX_FILES:
        raise TooLarge(f"the archive has {len(infos)} entries; at most {MAX_FILES} are allowed")
    if sum(i.file_size for i in infos) > MAX_UNPACKED_BYTES:
        raise TooLarge(f"the archive unpacks to more than {MAX_UNPACKED_BYTES // 1_000_000} MB")
    files: dict[str, bytes] = {}
    total = 0
    for info in infos:
        mode = info.external_attr >> 16
        if stat.S_ISLNK(mode):
            raise ModelError(f"the archive's entry '{info.filename[:200]}' is a symbolic link (not allowed)")
        name = clean_name(info.filename)
        if info.is_dir() or _ignored(name):
            continue
        if info.flag_bits & 0x1:
            raise ModelError(f"the archive's entry '{name}' is encrypted")
        if name in files:
            raise ModelError(f"the archive holds '{name}' twice")
        chunks = []
        try:
            with zf.open(info) as fh:  # counted while inflating: the headers' sizes may lie
                while chunk := fh.read(1 << 20):
                    total += len(chunk)
                    if total > MAX_UNPACKED_BYTES:
                        raise TooLarge(
                            f"the archive unpacks to more than {MAX_UNPACKED_BYTES // 1_000_000} MB"
                        )
                    chunks.append(chunk)
        except (zipfile.BadZipFile, NotImplementedError, EOFError, OSError, ValueError) as exc:
            raise ModelError(f"the archive's entry '{name}' cannot be read: {exc}") from None
        files[name] = b"".join(chunks)
    return _checked(files)


def read_files(parts: list[tuple[str, bytes]]) -> dict[str, bytes]:
    """The files of a folder upload (each named by its path in the folder), checked like a zip's."""
    if len(parts) > MAX_FILES:
        raise TooLarge(f"the upload has {len(parts)} files; at most {MAX_FILES} are allowed")
    if sum(len(b) for _, b in parts) > MAX_ARCHIVE_BYTES:
        raise TooLarge(f"the upload is larger than {MAX_ARCHIVE_BYTES // 1_000_000} MB")
    files: dict[str, bytes] = {}
    for name, data in parts:
        name = clean_name(name)
        if _ignored(name):
            continue
        if name in files:
            raise ModelError(f"the upload holds '{name}' twice")
        files[name] = data
    return _checked(files)


def _checked(files: dict[str, bytes]) -> dict[str, bytes]:
    dirs = {posixpath.dirname(n) for n in files}
    clash = next((n for n in files if n in {d for p in dirs for d in _parents(p)}), None)
    if clash is not None:
        raise ModelError(f"the upload's '{clash}' is both a file and a folder")
    if not files:
        raise ModelError("the upload holds no files")
    return files


def _parents(path: str) -> list[str]:
    out = []
    while path:
        out.append(path)
        path = posixpath.dirname(path)
    return out


@dataclass
class Package:
    """The URDF of an upload and the files it needs (paths relative to the package root)."""

    urdf_path: str
    urdf: str
    files: dict[str, bytes]
    tip: str | None = None
    locked: dict[str, float] = field(default_factory=dict)

    def hashes(self) -> dict[str, str]:
        return {p: hashlib.sha256(b).hexdigest() for p, b in sorted(self.files.items())}


def mesh_refs(urdf: str) -> list[str]:
    """Every ``<mesh filename>`` of a URDF's visuals, in order."""
    root = parse_urdf(urdf)
    return [m.get("filename", "") for v in root.iter("visual") for m in v.iter("mesh")]


def resolve_ref(ref: str, urdf_path: str, paths) -> str | None:
    """The upload's file (a path of ``paths``) a mesh reference names, or None (module doc).

    >>> files = {"robot.urdf", "meshes/base.stl", "meshes/arm.dae"}
    >>> resolve_ref("package://my_robot/meshes/base.stl", "robot.urdf", files)
    'meshes/base.stl'
    >>> resolve_ref("../meshes/arm.dae", "urdf/robot.urdf", {"urdf/robot.urdf", "meshes/arm.dae"})
    'meshes/arm.dae'
    >>> resolve_ref("file:///home/me/ws/meshes/arm.dae", "robot.urdf", files)
    'meshes/arm.dae'
    >>> resolve_ref("../../../etc/passwd", "robot.urdf", files) is None
    True
    """
    paths = set(paths)
    if ref.startswith("package://"):
        rest = [p for p in ref[len("package://") :].split("/") if p]
        return _by_suffix(rest, paths, min_parts=max(len(rest) - 1, 1))
    if ref.startswith("file://"):
        ref = ref[len("file://") :]
    elif "://" in ref or not ref:
        return None
    ref = ref.replace("\\", "/")
    if not ref.startswith("/"):
        joined = posixpath.normpath(posixpath.join(posixpath.dirname(urdf_path), ref))
        if not joined.startswith("../") and joined != ".." and joined in paths:
            return joined
        return None
    return _by_suffix([p for p in ref.split("/") if p], paths, min_parts=1)


def _by_suffix(parts: list[str], paths: set[str], min_parts: int) -> str | None:
    """The one path of ``paths`` ending in the longest tail of ``parts`` (at least ``min_parts`` long)."""
    for k in range(len(parts), min_parts - 1, -1):
        tail = "/".join(parts[-k:])
        hits = sorted(p for p in paths if p == tail or p.endswith("/" + tail))
        if len(hits) == 1:
            return hits[0]
        if len(hits) > 1:
            return None  # ambiguous: never guess between two files
    return None


def is_app_ref(ref: str) -> bool:
    """A reference to the app's own robot data (resolved by the app, not in the upload)."""
    return any(ref.replace("package:///", "package://").startswith(f"package://{p}/") for p in APP_PACKAGES)


def collect(
    files: dict[str, bytes],
    *,
    urdf_path: str | None = None,
    tip: str | None = None,
    locked: dict[str, float] | None = None,
) -> Package:
    """The package of an upload: its URDF, the files it references and their companions (module doc)."""
    manifest = None
    if MANIFEST in files:
        try:
            manifest = json.loads(files[MANIFEST])
            assert isinstance(manifest, dict)
        except (ValueError, AssertionError):
            raise ModelError(f"the upload's {MANIFEST} is not a JSON object") from None
        urdf_path = urdf_path or manifest.get("urdf")
        tip = tip if tip is not None else manifest.get("tip")
        locked = locked if locked else manifest.get("locked") or {}
    urdfs = sorted(p for p in files if p.lower().endswith(".urdf"))
    if urdf_path is not None:
        urdf_path = clean_name(str(urdf_path))
        if urdf_path not in files:
            raise ModelError(f"the URDF '{urdf_path}' is not in the upload (its URDF files: {_list(urdfs)})")
    elif len(urdfs) == 1:
        urdf_path = urdfs[0]
    elif not urdfs:
        xacros = [p for p in files if p.lower().endswith(".xacro")]
        hint = " (expand the .xacro first: xacro robot.urdf.xacro > robot.urdf)" if xacros else ""
        raise ModelError(f"the upload holds no .urdf file{hint}")
    else:
        raise ModelError(
            f"the upload holds {len(urdfs)} URDF files ({_list(urdfs)}); name one as 'urdf_path'"
        )
    try:
        urdf = files[urdf_path].decode("utf-8")
    except UnicodeDecodeError:
        raise ModelError(f"the URDF '{urdf_path}' is not UTF-8 text") from None
    keep = {urdf_path}
    for ref in dict.fromkeys(mesh_refs(urdf)):
        if is_app_ref(ref):
            continue
        hit = resolve_ref(ref, urdf_path, files)
        if hit is not None:
            keep.add(hit)
    mesh_dirs = {posixpath.dirname(p) for p in keep if p != urdf_path}
    for p in files:  # materials and textures beside the meshes
        if posixpath.dirname(p) in mesh_dirs and PurePosixPath(p).suffix.lower() in COMPANION_EXTENSIONS:
            keep.add(p)
    prefix = _common_dir(keep)
    strip = (lambda p: p[len(prefix) + 1 :]) if prefix else (lambda p: p)
    pkg = Package(
        urdf_path=strip(urdf_path),
        urdf=urdf,
        files={strip(p): files[p] for p in sorted(keep) if p != urdf_path},
        tip=tip,
        locked={str(k): float(v) for k, v in (locked or {}).items()},
    )
    return pkg


def _common_dir(paths) -> str:
    dirs = [posixpath.dirname(p).split("/") if posixpath.dirname(p) else [] for p in paths]
    common = []
    for level in zip(*dirs, strict=False):
        if len(set(level)) != 1:
            break
        common.append(level[0])
    return "/".join(common)


def _list(items, n: int = 5) -> str:
    items = list(items)
    shown = ", ".join(f"'{x}'" for x in items[:n])
    return shown + (f" and {len(items) - n} more" if len(items) > n else "") if items else "none"


def canonical(definition: dict) -> bytes:
    """The definition as canonical JSON (sorted keys, no spaces, UTF-8)."""
    return json.dumps(definition, sort_keys=True, separators=(",", ":"), ensure_ascii=False).encode()


def definition_id(definition: dict) -> str:
    """``user-`` + the first 12 hex digits of SHA-256 over the canonical definition.

    >>> definition_id({"kind": "dh", "dh": {"links": []}})
    'user-8603c03cb54d'
    """
    return "user-" + hashlib.sha256(canonical(definition)).hexdigest()[:12]


def urdf_definition(pkg: Package) -> dict:
    """The stored definition of a URDF robot (what its id is derived from)."""
    return {
        "kind": "urdf",
        "urdf": pkg.urdf,
        "urdf_path": pkg.urdf_path,
        "files": pkg.hashes(),
        "tip": pkg.tip,
        "locked": dict(sorted(pkg.locked.items())),
    }


#: the one triangle pinocchio reads in place of an upload's mesh (binary STL: header, count, facet)
_PROXY_STL = b"robodyn proxy".ljust(80) + struct.pack(
    "<I12fH", 1, *[0.0] * 3, *[0, 0, 0, 1e-6, 0, 0, 0, 1e-6, 0], 0
)
PROXY_DIR = ".robodyn-proxy"


def prepared_urdf(
    definition: dict,
    tree: str,
    app_dirs: Sequence[str] = (),
    count_triangles: Callable[[str], int] | None = None,
) -> tuple[str, list[str], dict[str, str]]:
    """The URDF text of a stored definition for pinocchio, the warnings, and proxy path → mesh path.

    Each visual mesh that resolves in the upload is read here by ``count_triangles`` (the viewer's mesh
    reader, :func:`app.viewer.geometry.triangle_count`: its triangles counted, an unreadable one found;
    the core reads no mesh formats itself; without a counter an upload's meshes are dropped, said so)
    and then named in the URDF by a *proxy* under ``tree`` (one triangle): the
    app draws the meshes itself (:mod:`app.viewer.geometry`), so pinocchio never loads them — its mesh
    loader holds the GIL for seconds on a large mesh. :func:`restore_mesh_paths` puts the real paths
    back into pinocchio's geometry objects. A visual whose mesh is not in the upload or cannot be read is
    removed ("drawn without it"); above :data:`MAX_TRIANGLES` (every reference counted) the largest
    meshes are removed until the robot is within the budget. The dynamics never depend on a mesh.
    References to the app's own meshes (``package://example-robot-data/…``, resolved in ``app_dirs``)
    get proxies too, uncounted (trusted files)."""
    import xml.etree.ElementTree as StdET

    root = parse_urdf(definition["urdf"])
    paths = set(definition["files"])
    warnings, missing, unreadable = [], [], []
    visuals = []  # (link, element, file path) of every visual drawn from an upload mesh
    app_meshes = []  # (element, file path) of every visual drawn from one of the app's own meshes
    for link in root.iter("link"):
        for tag in ("visual", "collision"):
            for el in list(link.findall(tag)):
                for mesh in el.iter("mesh"):
                    ref = mesh.get("filename", "")
                    if is_app_ref(ref):
                        found = resolve_mesh(ref, app_dirs) if tag == "visual" else None
                        if found is not None:
                            app_meshes.append((el, str(found)))
                        continue
                    hit = resolve_ref(ref, definition["urdf_path"], paths)
                    if hit is None:
                        link.remove(el)
                        if tag == "visual":
                            missing.append(ref)
                        break
                    path = str(PurePosixPath(tree) / hit)
                    mesh.set("filename", path)
                    if tag == "visual":
                        visuals.append((link, el, path))
    faces: dict[str, int] = {}
    for path in dict.fromkeys(p for _, _, p in visuals):
        try:
            if count_triangles is None:
                raise ValueError("no mesh reader given")
            faces[path] = count_triangles(path)
        except Exception as exc:  # trimesh raises many kinds for a broken file
            faces[path] = -1
            unreadable.append(f"{PurePosixPath(path).relative_to(tree)} ({str(exc)[:80]})")
    dropped_big: list[str] = []
    total = sum(faces[p] for _, _, p in visuals if faces[p] > 0)
    for path in sorted((p for p in faces if faces[p] > 0), key=lambda p: -faces[p]):
        if total <= MAX_TRIANGLES:
            break
        uses = sum(1 for _, _, p in visuals if p == path)
        total -= uses * faces[path]
        faces[path] = -2
        dropped_big.append(str(PurePosixPath(path).relative_to(tree)))
    proxies: dict[str, str] = {}
    for link, el, path in visuals:
        if faces[path] < 0:
            if el in list(link):
                link.remove(el)
            continue
        proxy = Path(tree) / PROXY_DIR / (str(PurePosixPath(path).relative_to(tree)) + ".stl")
        if not proxy.is_file():
            proxy.parent.mkdir(parents=True, exist_ok=True)
            proxy.write_bytes(_PROXY_STL)
        proxies[str(proxy)] = path
        for mesh in el.iter("mesh"):
            mesh.set("filename", str(proxy))
    for el, path in app_meshes:
        name = hashlib.sha256(path.encode()).hexdigest()[:16] + ".stl"
        proxy = Path(tree) / PROXY_DIR / "app" / name
        if not proxy.is_file():
            proxy.parent.mkdir(parents=True, exist_ok=True)
            proxy.write_bytes(_PROXY_STL)
        proxies[str(proxy)] = path
        for mesh in el.iter("mesh"):
            mesh.set("filename", str(proxy))
    for link in root.iter("link"):  # collision geometry is not used by the app
        for el in link.findall("collision"):
            link.remove(el)
    if missing:
        warnings.append(
            f"{len(missing)} mesh(es) not found in the upload, drawn without them: {_list(missing)}"
        )
    if unreadable:
        warnings.append(
            f"{len(unreadable)} mesh file(s) cannot be read, drawn without them: {_list(unreadable)}"
        )
    if dropped_big:
        warnings.append(
            f"the meshes have more than {MAX_TRIANGLES:,} triangles together; the largest are drawn "
            f"without: {_list(dropped_big)}"
        )
    return StdET.tostring(root, encoding="unicode"), warnings, proxies


def restore_mesh_paths(visual_model, proxies: dict[str, str]) -> None:
    """Point pinocchio's geometry objects built from proxies at the real mesh files again."""
    if visual_model is None:
        return
    for geom in visual_model.geometryObjects:
        real = proxies.get(str(Path(geom.meshPath).resolve())) or proxies.get(str(geom.meshPath))
        if real is not None:
            geom.meshPath = real


def tip_candidates(urdf: str) -> list[str]:
    """The links a user may pick as the chain's tip: every leaf link behind at least one moving joint
    (root → leaf order of the file)."""
    root = parse_urdf(urdf)
    parent_of, moving, has_child = {}, {}, set()
    for j in root.findall("joint"):
        p, c = j.find("parent"), j.find("child")
        if p is None or c is None:
            continue
        parent_of[c.get("link")] = p.get("link")
        moving[c.get("link")] = j.get("type") in ("revolute", "continuous", "prismatic")
        has_child.add(p.get("link"))
    out = []
    for link in root.findall("link"):
        name, cur, steps = link.get("name"), link.get("name"), 0
        if name in has_child:
            continue
        while cur in parent_of and steps <= len(parent_of):
            if moving.get(cur):
                out.append(name)
                break
            cur, steps = parent_of[cur], steps + 1
    return out
