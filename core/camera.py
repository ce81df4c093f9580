"""Camera geometry every layer shares: pixels of a depth buffer back to world points.

The simulator's perception, the point-cloud pipeline and the skills' cube counting all turn
an OpenGL depth image into points; numpy only, so importing it costs nothing.
"""

from __future__ import annotations

import numpy as np


def back_project(depth: np.ndarray, view, projection) -> np.ndarray:
    """(h, w, 3) world points of every pixel of an OpenGL depth buffer (values in [0, 1]) through
    the inverse view-projection matrix (``view``, ``projection``: 16 floats, column-major).
    The buffer's dtype is kept, so a simulator's float32 image gives the points it always gave."""
    h, w = depth.shape
    u = (2.0 * (np.arange(w) + 0.5) / w) - 1.0
    v = 1.0 - (2.0 * (np.arange(h) + 0.5) / h)
    uu, vv = np.meshgrid(u, v)
    ndc = np.stack([uu, vv, 2.0 * depth - 1.0, np.ones_like(depth)], axis=-1).reshape(-1, 4)
    matrix = np.asarray(projection, float).reshape(4, 4).T @ np.asarray(view, float).reshape(4, 4).T
    world = ndc @ np.linalg.inv(matrix).T
    return (world[:, :3] / world[:, 3:4]).reshape(h, w, 3)
