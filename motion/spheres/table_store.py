"""Self-collision distance tables kept on disk, so a process does not tabulate again what an
earlier one did (``make demo`` built 33 tables, about 3 s of its 30).

A table is a function of the robot's geometry and of its key alone (``pair_tables`` builds it
at a canonical configuration, not the current one), so a stored table is the one a build would
make, bit for bit, and a run reads the same numbers whether the store was empty or full. The
file name is a digest of everything the values depend on: the robot's links and joints (their
shapes, mesh files, frames, axes and limits), the pair, the tabulated joints and their limits,
the key's state of the joints between the pair, and this module's format and grid constants.
A file that cannot be read is built again and replaced; a folder that cannot be written
leaves tables in memory only.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path

import numpy as np
import pybullet as p

from core.paths import user_cache_dir

FORMAT = 1
_FOLDER: list = []  # [Path | None], looked up once per process


def folder() -> Path | None:
    if not _FOLDER:
        _FOLDER.append(user_cache_dir("pair_tables"))
    return _FOLDER[0]


def robot_signature(client: int, body: int) -> str:
    """A digest of what the robot's self-distances depend on: every link's collision shapes
    (a mesh by its file's path, size and modification time) and every joint's frame, axis,
    type and limits."""
    digest = hashlib.sha256(p.getBodyInfo(body, physicsClientId=client)[1])
    for link in range(-1, p.getNumJoints(body, physicsClientId=client)):
        if link >= 0:
            digest.update(repr(p.getJointInfo(body, link, physicsClientId=client)).encode())
        for shape in p.getCollisionShapeData(body, link, physicsClientId=client):
            digest.update(repr(shape).encode())
            mesh = shape[4].decode(errors="replace") if isinstance(shape[4], bytes) else ""
            if mesh and os.path.isfile(mesh):
                stat = os.stat(mesh)
                digest.update(f"{stat.st_size}:{stat.st_mtime_ns}".encode())
    return digest.hexdigest()


def table_name(signature: str, key: tuple, columns, lower: np.ndarray, upper: np.ndarray,
               constants: tuple) -> str:
    digest = hashlib.sha256(f"{FORMAT}|{signature}|{key!r}|{list(map(int, columns))}|{constants!r}".encode())
    digest.update(np.asarray(lower, float).tobytes() + np.asarray(upper, float).tobytes())
    return digest.hexdigest()[:32] + ".npy"


def load(name: str, shape: tuple) -> np.ndarray | None:
    """The stored values, or None (no store, no file, or a file that is not such a table)."""
    place = folder()
    if place is None:
        return None
    try:
        values = np.load(place / name, allow_pickle=False)
    except (OSError, ValueError):
        return None
    if values.shape != shape or values.dtype != np.float64 or not np.all(np.isfinite(values)):
        return None
    return values


def save(name: str, values: np.ndarray) -> None:
    """Store ``values`` atomically (a whole file or none: workers may write the same table)."""
    place = folder()
    if place is None:
        return
    temporary = None
    try:
        with tempfile.NamedTemporaryFile(dir=place, suffix=".tmp", delete=False) as handle:
            temporary = Path(handle.name)
            np.save(handle, values, allow_pickle=False)
        os.replace(temporary, place / name)
    except OSError:
        if temporary is not None:
            temporary.unlink(missing_ok=True)
