"""An ``oxigraph serve`` process on 127.0.0.1 and a free port, for the store's tests and
``benchmarks/scale.py`` (the binary comes with the pip package ``oxigraph``, next to the
Python that runs: ``.venv/bin/oxigraph``)."""

from __future__ import annotations

import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx

#: how many times (0.1 s apart) the server is asked whether it answers after a start
START_POLLS = 150


def oxigraph_binary() -> Path:
    """The ``oxigraph`` executable beside ``sys.executable`` (or on PATH)."""
    beside = Path(sys.executable).parent / "oxigraph"
    found = beside if beside.exists() else shutil.which("oxigraph")
    if not found:
        raise FileNotFoundError(f"no oxigraph executable beside {sys.executable} or on PATH; "
                                "install the scale extra: pip install -e '.[scale]'")
    return Path(found)


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


class OxigraphServer:
    """``oxigraph serve --location DIR --bind 127.0.0.1:PORT``; ``url`` is the endpoint.
    ``stop()`` ends it (SIGTERM, then SIGKILL), ``start()`` starts it again on the same port."""

    def __init__(self, location: str | Path, port: int | None = None):
        self.location = Path(location)
        self.port = port or free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.process: subprocess.Popen | None = None

    def start(self) -> "OxigraphServer":
        self.process = subprocess.Popen([str(oxigraph_binary()), "serve", "--location", str(self.location),
                                         "--bind", f"127.0.0.1:{self.port}"],
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for _ in range(START_POLLS):
            if self.process.poll() is not None:
                raise RuntimeError(f"oxigraph serve exited with {self.process.returncode} (port {self.port})")
            try:
                httpx.post(f"{self.url}/query", content=b"ASK {}", timeout=1.0,
                           headers={"Content-Type": "application/sparql-query"}).raise_for_status()
                return self
            except httpx.HTTPError:
                time.sleep(0.1)
        self.stop()
        raise RuntimeError(f"oxigraph serve on port {self.port} did not answer")

    def stop(self) -> None:
        if self.process is None:
            return
        self.process.terminate()
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        self.process = None

    def __enter__(self) -> "OxigraphServer":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()
