"""``knowplan serve``: the app under uvicorn, on 127.0.0.1 unless told (with a token) otherwise."""

from __future__ import annotations

import threading

from knowplan.web.config import ServeConfig, check_serve_options

GRACEFUL_SHUTDOWN_S = 2  # open event streams must not hold a shutdown


def uvicorn_server(config: ServeConfig):
    """A ``uvicorn.Server`` over ``create_app(config)`` (not started)."""
    import uvicorn

    from knowplan.web.app import create_app

    app = create_app(config)
    settings = uvicorn.Config(app, host=config.host, port=config.port, log_level="warning", access_log=False,
                              timeout_graceful_shutdown=GRACEFUL_SHUTDOWN_S, lifespan="on")
    return uvicorn.Server(settings)


def serve(**options) -> int:
    """Check the options (``OptionError`` before anything starts), then serve until Ctrl-C."""
    config = check_serve_options(**options)
    server = uvicorn_server(config)
    where = f"http://{'[' + config.host + ']' if ':' in config.host else config.host}:{config.port}/"
    print(f"knowplan serve: {where} (API docs {where}docs), data in {config.data_dir}/"
          + (", speech off" if config.mute else ""), flush=True)
    server.run()
    return 0


class ServerThread(threading.Thread):
    """uvicorn in a background thread (tests, benchmarks): ``start()``, ``wait_started()``, ``stop()``."""

    def __init__(self, config: ServeConfig):
        super().__init__(name="knowplan-uvicorn", daemon=True)
        self.server = uvicorn_server(config)

    def run(self) -> None:
        self.server.run()

    def wait_started(self, timeout_s: float = 60.0) -> None:
        started = threading.Event()
        for _ in range(int(timeout_s / 0.05)):
            if self.server.started:
                return
            started.wait(0.05)
        raise RuntimeError("the server did not start")

    def stop(self, timeout_s: float = 60.0) -> None:
        self.server.should_exit = True
        self.join(timeout_s)
