"""Import PyBullet without its build-time banner (it would make a one-line error two lines)."""

from __future__ import annotations

import os
import sys


def import_pybullet_quietly() -> None:
    """Import PyBullet with the C-level stderr closed. Later imports find the module loaded
    and print nothing. The web server's own process never calls this: only its worker
    child (``knowplan.web.child``) loads the physics."""
    if "pybullet" in sys.modules:
        return
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), 2)
            import pybullet  # noqa: F401
    finally:
        os.dup2(saved, 2)
        os.close(saved)
