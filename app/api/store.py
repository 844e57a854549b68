"""User robots that last: an embedded SQLite database and content-addressed files in a data directory.

Layout of the data directory (``--data DIR``; default :func:`default_data_dir`)::

    robots.sqlite3          table robots(id, kind, name, definition JSON, created, used)
    blobs/ab/abcdef…        every file of an upload once, named by its SHA-256
    packages/<id>/…         a robot's package tree (hard links to the blobs), rebuilt from them if missing

A robot's ``definition`` is what its id is derived from (:mod:`app.dynamics.package`): the URDF text,
the paths and SHA-256 of its files, tip and locked joints — or the DH table. The database holds
definitions only; robots are built from them on first use.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import sqlite3
import tempfile
import threading
import time
from pathlib import Path


def default_data_dir() -> Path:
    """``$XDG_DATA_HOME/robodyn-lab``, else ``~/.local/share/robodyn-lab`` (``%APPDATA%`` on Windows)."""
    base = os.environ.get("XDG_DATA_HOME") or os.environ.get("APPDATA")
    return (Path(base) if base else Path.home() / ".local" / "share") / "robodyn-lab"


class RobotStore:
    """The definitions of user robots and their files; safe to use from several threads."""

    def __init__(self, data_dir: str | os.PathLike | None):
        if data_dir is None:  # nothing lasts: a folder of its own, removed with the process
            self._tmp = tempfile.TemporaryDirectory(prefix="robodyn-data-")
            data_dir = self._tmp.name
        self.dir = Path(data_dir).expanduser().resolve()
        (self.dir / "blobs").mkdir(parents=True, exist_ok=True)
        (self.dir / "packages").mkdir(exist_ok=True)
        self._lock = threading.Lock()
        self._db = sqlite3.connect(self.dir / "robots.sqlite3", check_same_thread=False, isolation_level=None)
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute(
            "CREATE TABLE IF NOT EXISTS robots (id TEXT PRIMARY KEY, kind TEXT NOT NULL, name TEXT, "
            "definition TEXT NOT NULL, created REAL NOT NULL, used REAL NOT NULL)"
        )

    def get(self, robot_id: str) -> dict | None:
        """The stored definition of ``robot_id`` (None if unknown)."""
        with self._lock:
            row = self._db.execute("SELECT definition FROM robots WHERE id = ?", (robot_id,)).fetchone()
            if row is not None:
                self._db.execute("UPDATE robots SET used = ? WHERE id = ?", (time.time(), robot_id))
        return json.loads(row[0]) if row else None

    def put(self, robot_id: str, definition: dict, name: str) -> None:
        now = time.time()
        with self._lock:
            self._db.execute(
                "INSERT OR IGNORE INTO robots (id, kind, name, definition, created, used) "
                "VALUES (?, ?, ?, ?, ?, ?)",
                (robot_id, definition["kind"], name, json.dumps(definition, sort_keys=True), now, now),
            )

    def ids(self) -> list[str]:
        with self._lock:
            return [r[0] for r in self._db.execute("SELECT id FROM robots ORDER BY created")]

    def blob(self, sha: str) -> Path:
        return self.dir / "blobs" / sha[:2] / sha

    def put_files(self, files: dict[str, bytes]) -> list[str]:
        """Store each file once by its SHA-256; returns the SHA-256 of the files that were new."""
        new = []
        for data in files.values():
            sha = hashlib.sha256(data).hexdigest()
            target = self.blob(sha)
            if not target.is_file():
                target.parent.mkdir(exist_ok=True)
                tmp = target.with_name(f".{sha}.{threading.get_ident()}.tmp")
                tmp.write_bytes(data)
                os.replace(tmp, target)
                new.append(sha)
        return new

    def forget(self, robot_id: str, new_blobs: list[str]) -> None:
        """Remove what a refused upload left: its package tree and the blobs it added."""
        shutil.rmtree(self.dir / "packages" / robot_id, ignore_errors=True)
        for sha in new_blobs:
            self.blob(sha).unlink(missing_ok=True)

    def tree(self, robot_id: str, files: dict[str, str]) -> Path:
        """The package folder of ``robot_id`` with ``files`` (path → SHA-256) in place, made if missing."""
        root = self.dir / "packages" / robot_id
        for rel, sha in files.items():
            target = root / rel
            if target.is_file():
                continue
            src = self.blob(sha)
            if not src.is_file():
                raise FileNotFoundError(f"file '{rel}' of robot '{robot_id}' is missing in the data folder")
            target.parent.mkdir(parents=True, exist_ok=True)
            try:
                os.link(src, target)
            except OSError:
                shutil.copyfile(src, target)
        root.mkdir(parents=True, exist_ok=True)
        return root

    def read(self, sha: str) -> bytes:
        return self.blob(sha).read_bytes()

    def close(self) -> None:
        with self._lock:
            self._db.close()
