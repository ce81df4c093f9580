"""Where numba keeps compiled kernels, and the decorator every kernel uses.

Compiling the sphere kernels takes ~30 s; cached, a process loads them in well under a
second. The cache goes to NUMBA_CACHE_DIR, else ~/.cache/knowplan/numba, else a per-user
directory under the temp dir: never into the package (it may be read-only, and compiled
files there would be shipped); there, in a directory per version of the kernel sources
(``_kernel_digest``).
"""

from __future__ import annotations

import functools
import hashlib
import os
import tempfile
from pathlib import Path

import numba.core.config
from numba import njit


def _cache_directory() -> str | None:
    """A writable directory for numba's cache (see the module docstring), or None."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return os.environ["NUMBA_CACHE_DIR"]
    for place in (Path.home() / ".cache" / "knowplan" / "numba",
                  Path(tempfile.gettempdir()) / f"knowplan-numba-{os.getuid() if hasattr(os, 'getuid') else 0}"):
        try:
            place.mkdir(parents=True, exist_ok=True)
        except OSError:
            continue
        if os.access(place, os.W_OK):
            return str(place)
    return None


def _kernel_digest() -> str:
    """A digest of every module here that compiles kernels. numba re-validates a cached
    function against its own file only; a kernel that calls into another module (or reads
    its slot constants) would load stale machine code after that module changed (seen: a
    segfault), so the cache lives in a directory per version of all the kernel sources."""
    digest = hashlib.sha256()
    for source in sorted(Path(__file__).parent.glob("*.py")):
        text = source.read_bytes()
        if b"@compiled" in text:
            digest.update(source.name.encode() + b"\0" + text)
    return digest.hexdigest()[:16]


CACHE_DIRECTORY = _cache_directory()
if CACHE_DIRECTORY is not None:
    CACHE_DIRECTORY = os.path.join(CACHE_DIRECTORY, _kernel_digest())
    numba.core.config.CACHE_DIR = CACHE_DIRECTORY  # read by numba's locator at each decoration below


compiled = functools.partial(njit, cache=CACHE_DIRECTORY is not None)  # njit, cached where the cache can go
