"""Web front-end fixtures: a real uvicorn server (in a thread or a child process) over a
real Engine; ``wait_until`` polls the API. The waits have a wall-clock safety net only:
what the tests assert are states, codes and rows, never durations."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import httpx
import pytest

from knowplan.web.config import check_serve_options
from knowplan.web.server import ServerThread

SAFETY_NET_S = 600.0  # a loaded 2-core machine serves an order in ~15-40 s
FINAL = ("served", "failed", "cancelled")


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@dataclass
class Running:
    url: str
    thread: ServerThread
    data_dir: Path
    headers: dict

    def client(self, **options) -> httpx.Client:
        return httpx.Client(base_url=self.url, headers=self.headers, timeout=30.0, **options)


def start_server(data_dir: Path, *, scene="grocery", host="127.0.0.1", token=None, mute=True,
                 speech_wait_s=2.0, hand_over=False) -> Running:
    port = free_port()
    config = check_serve_options(scene=scene, host=host, port=port, token=token, data_dir=data_dir, mute=mute,
                                 speech_wait_s=speech_wait_s, hand_over=hand_over)
    thread = ServerThread(config)
    thread.start()
    thread.wait_started()
    headers = {"Authorization": f"Bearer {token}"} if token else {}
    return Running(f"http://127.0.0.1:{port}", thread, data_dir, headers)


@contextmanager
def serving(data_dir: Path, **options):
    """A client of a server (in a thread) whose Engine is built; the server stops after."""
    running = start_server(data_dir, **options)
    with running.client() as client:
        wait_ready(client)
        yield client
    running.thread.stop()


def spawn_cli_server(data_dir: Path, log) -> tuple[subprocess.Popen, httpx.Client]:
    """``knowplan serve grocery --mute`` as a real child process, and a client of it once it
    answers (its Engine may still be starting)."""
    port = free_port()
    process = subprocess.Popen([sys.executable, "-m", "knowplan.cli", "serve", "grocery", "--port", str(port),
                                "--data", str(data_dir), "--mute"], stdout=log, stderr=subprocess.STDOUT,
                               env={**os.environ, "PYTHONUNBUFFERED": "1"})
    client = httpx.Client(base_url=f"http://127.0.0.1:{port}", timeout=30)

    def answers():
        if process.poll() is not None:
            pytest.fail(f"the server exited with {process.returncode}")
        try:
            return client.get("/orders").status_code == 200
        except httpx.TransportError:
            return False

    wait_until(answers, "the server to answer")
    return process, client


def wait_until(check, what: str, *, poll_s: float = 0.2, safety_net_s: float = SAFETY_NET_S):
    """Poll ``check()`` until it returns a truthy value (returned); fail naming ``what``."""
    deadline = time.monotonic() + safety_net_s
    while time.monotonic() < deadline:
        value = check()
        if value:
            return value
        time.sleep(poll_s)
    pytest.fail(f"gave up waiting for {what} after {safety_net_s:.0f} s")


def wait_ready(client: httpx.Client) -> dict:
    return wait_until(lambda: (s := client.get("/state").json())["status"] not in ("starting",) and s,
                      "the engine to be built")


def order_row(client: httpx.Client, order_id: int) -> dict:
    return next(row for row in client.get("/orders").json() if row["id"] == order_id)


def wait_final(client: httpx.Client, order_id: int) -> dict:
    return wait_until(lambda: (row := order_row(client, order_id))["status"] in FINAL and row,
                      f"order {order_id} to finish")


@pytest.fixture(scope="module")
def grocery_server(tmp_path_factory):
    """A muted server on grocery.yaml, one Engine for the module."""
    running = start_server(tmp_path_factory.mktemp("serve"))
    with running.client() as client:
        wait_ready(client)
    yield running
    running.thread.stop()
