"""Orders and the report survive a killed server: SIGKILL, restart on the same data folder.

The order that ran when the server died is marked ``interrupted`` and re-queued (served
again at its turn, by a world rebuilt from the scene file); waiting orders keep waiting.
"""

from __future__ import annotations

import json
import signal
import sqlite3


from tests.web.conftest import order_row, spawn_cli_server, wait_until
from tests.web.test_process import is_gone


def _report_records(client):
    return [json.loads(line) for line in client.get("/report").text.splitlines()]


def test_a_killed_server_keeps_its_waiting_orders_and_its_report(tmp_path):
    data = tmp_path / "data"
    with open(tmp_path / "server.out", "wb") as log:
        process, client = spawn_cli_server(data, log)
        try:
            wait_until(lambda: client.get("/state").json()["status"] != "starting", "the engine")
            first = client.post("/orders", json={"item_class": "CoffeeCan"}).json()
            later = [client.post("/orders", json=body).json() for body in
                     ({"instance": "juice_bottle_1", "priority": 5}, {"item_class": "TeaBox", "priority": 1})]
            wait_until(lambda: order_row(client, first["id"])["status"] == "running"
                       and any(r["type"] == "action" for r in _report_records(client)), "the first action")
            before = client.get("/report").text
            worker = client.get("/state").json()["worker_pid"]
        finally:
            process.send_signal(signal.SIGKILL)
            process.wait(60)
        wait_until(lambda: is_gone(worker), "the orphaned worker process to exit")  # no robot left running alone

        process, client = spawn_cli_server(data, log)
        try:
            rows = {row["id"]: row for row in client.get("/orders").json()}
            assert rows[first["id"]]["status"] in ("interrupted", "running")  # re-queued: it may run again already
            assert "re-queued" in rows[first["id"]]["cause"]
            # Either the new server found it still `running` (recovered), or the orphaned worker
            # marked it `interrupted` itself on its way out (the parent's death seen first).
            assert client.get("/state").json()["recovered"] in ([first["id"]], [])
            assert [rows[o["id"]]["status"] for o in later] == ["waiting", "waiting"]
            assert client.get("/report").text.startswith(before)           # every line written before the kill
            resumed = wait_until(lambda: (row := order_row(client, first["id"]))["attempts"] == 2 and row,
                                 "the interrupted order to run again")
            assert resumed["status"] in ("running", "served")
        finally:
            process.send_signal(signal.SIGTERM)  # a clean stop interrupts the running order between actions
            assert process.wait(120) in (0, -signal.SIGTERM)  # uvicorn re-raises the signal after its shutdown
    assert (data / "server.log").read_text().splitlines()[-1].endswith("event stopped {}")  # a clean stop
    db = sqlite3.connect(str(data / "orders.sqlite3"))
    statuses = dict(db.execute("SELECT id, status FROM orders"))
    db.close()
    assert statuses[first["id"]] in ("interrupted", "served")
    assert "running" not in statuses.values()
