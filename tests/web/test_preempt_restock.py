"""The served store behaves like the Engine (issue 31): an order of a higher priority preempts
a running lower-priority one (or the restocking) at the next action boundary, and idle between
orders the robot restocks its displays (``restock``); both shown in GET /state for the page.
A real server and Engine on grocery.yaml, muted."""

from __future__ import annotations

import pytest

from knowplan.web.config import check_serve_options
from knowplan.web.server import ServerThread
from tests.web.conftest import Running, free_port, order_row, wait_final, wait_ready, wait_until


@pytest.fixture(scope="module")
def restocking(tmp_path_factory):
    port = free_port()
    config = check_serve_options(scene="grocery", port=port, data_dir=tmp_path_factory.mktemp("upkeep"), mute=True,
                                 restock=True)
    thread = ServerThread(config)
    thread.start()
    thread.wait_started()
    running = Running(f"http://127.0.0.1:{port}", thread, config.data_dir, {})
    try:
        with running.client() as client:
            wait_ready(client)
            yield client
    finally:
        thread.stop()


def test_an_order_preempts_the_restocking_and_a_higher_one_preempts_a_running_order(restocking):
    client = restocking
    # idle at start: a display lacks a class its storage has, so the robot restocks
    wait_until(lambda: client.get("/state").json().get("restocking") or None, "the robot to restock")
    urgent = client.post("/orders", json={"item_class": "SoupCan", "priority": 10}).json()
    assert wait_final(client, urgent["id"])["status"] == "served"
    state = client.get("/state").json()
    assert state["preempted"]["running"].startswith("restocking") and state["preempted"]["by"] == urgent["id"]
    done = wait_until(lambda: client.get("/state").json().get("restocked") or None, "the restocking to finish")
    assert all(r["goal"].startswith("(on ") for r in done) and any(r["status"] == "ACHIEVED" for r in done)

    low = client.post("/orders", json={"item_class": "CookieBox", "priority": 5}).json()
    wait_until(lambda: order_row(client, low["id"])["status"] == "running"
               and (client.get("/state").json().get("speaking") or None), "the low order to act")
    high = client.post("/orders", json={"item_class": "CoffeeCan", "priority": 50}).json()
    high_row, low_row = wait_final(client, high["id"]), wait_final(client, low["id"])
    assert high_row["status"] == "served" and low_row["status"] == "served"
    assert high_row["finished"] < low_row["finished"], "the higher order was served first"
    assert low_row["cause"] == f"preempted by order #{high['id']} (priority 50)"
