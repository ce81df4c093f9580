"""The web front end: orders from a page, the live plan, the knowledge graph, speech.

One Engine runs in a worker child process (``knowplan.web.child``, ``knowplan.web.worker``),
so planning never holds the web process's GIL; the FastAPI app
(``knowplan.web.app.create_app``) answers from a snapshot the worker publishes and from
the SQLite order store, so no request waits on planning. ``knowplan serve`` starts it.
"""

from __future__ import annotations

from knowplan.web.config import ServeConfig, check_serve_options

__all__ = ["ServeConfig", "check_serve_options", "create_app", "serve"]


def create_app(config: ServeConfig):
    from knowplan.web.app import create_app as build

    return build(config)


def serve(**options) -> int:
    from knowplan.web.server import serve as run

    return run(**options)
