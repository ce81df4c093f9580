"""The Engine runs in a child process: the web process never loads PyBullet, and a worker
that dies is reported on ``GET /state`` (a real ``knowplan serve``, a real SIGKILL)."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import pytest

from tests.web.conftest import order_row, spawn_cli_server, wait_until


def loaded_libraries(pid: int) -> str:
    """The shared objects mapped into process ``pid`` (``/proc/PID/maps``)."""
    return Path(f"/proc/{pid}/maps").read_text()


def is_gone(pid: int) -> bool:
    """No such process, or only its zombie left for a reaper."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except FileNotFoundError:
        return True
    return "\nState:\tZ" in status


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    data = tmp_path_factory.mktemp("process")
    with open(data / "server.out", "wb") as log:
        process, client = spawn_cli_server(data / "data", log)

        def ready():
            state = client.get("/state").json()
            return state if state["status"] != "starting" else None

        try:
            yield process, client, wait_until(ready, "the engine")
        finally:
            process.send_signal(signal.SIGTERM)
            process.wait(120)
            client.close()


def test_the_engine_and_pybullet_live_in_another_process_than_the_web_server(server):
    process, client, state = server
    assert state["status"] == "idle" and state["catalogue"]["classes"]
    worker = state["worker_pid"]
    assert isinstance(worker, int) and worker != process.pid
    assert Path(f"/proc/{worker}/status").read_text().count(f"PPid:\t{process.pid}\n") == 1  # the server's child
    assert "pybullet" in loaded_libraries(worker)           # the child holds the physics client
    assert "pybullet" not in loaded_libraries(process.pid)  # the web process never loaded it


def test_a_killed_worker_is_reported_with_its_cause_and_its_order_stays_running(server):
    process, client, state = server
    worker = state["worker_pid"]
    order = client.post("/orders", json={"item_class": "CoffeeCan"}).json()
    wait_until(lambda: order_row(client, order["id"])["status"] == "running", "the order to run")
    os.kill(worker, signal.SIGKILL)
    reported = wait_until(lambda: (s := client.get("/state").json())["status"] == "error" and s, "the death report")
    assert f"pid {worker}" in reported["error"] and "SIGKILL" in reported["error"]
    assert order_row(client, order["id"])["status"] == "running"  # marked interrupted at the next start
    assert process.poll() is None and client.get("/orders").status_code == 200  # the web process still answers
