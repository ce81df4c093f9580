"""The REST API over a real Engine on grocery.yaml (a real uvicorn server, one Engine here).

The tests run in file order and share the one robot: a coffee-can order served, a
juice bottle ordered by instance, the store then out of bottles, a mug too wide to grasp, then a
burst of 100 orders that are
served (the bottle is already home) or fail at once (no bottle left) - both honestly.
"""

from __future__ import annotations

import json
import threading

import numpy as np
import pytest

from sim.scene import load_scene

from tests.web.conftest import FINAL, order_row, wait_final, wait_until


@pytest.fixture(scope="module")
def client(grocery_server):
    with grocery_server.client() as client:
        yield client


def test_the_catalogue_is_the_kb_s_item_classes_and_instances(client):
    scene = load_scene("grocery")
    catalogue = client.get("/state").json()["catalogue"]
    assert {c["name"] for c in catalogue["classes"]} == {item.cls for item in scene.items}
    assert {i["id"]: i["cls"] for i in catalogue["instances"]} == {item.id: item.cls for item in scene.items}
    coffee = next(c for c in catalogue["classes"] if c["name"] == "CoffeeCan")
    assert coffee["instances"] == sorted(item.id for item in scene.items if item.cls == "CoffeeCan")


def test_an_unknown_class_or_instance_gets_422_naming_it_and_the_known_ones(client):
    known = sorted({item.cls for item in load_scene("grocery").items})
    response = client.post("/orders", json={"item_class": "Caviar"})
    assert response.status_code == 422
    detail = response.json()["detail"][0]
    assert detail["loc"] == ["body", "item_class"] and detail["input"] == "Caviar"
    assert detail["known"] == known and "'Caviar'" in detail["msg"] and "CoffeeCan" in detail["msg"]
    response = client.post("/orders", json={"instance": "coffee_can_9); (on x y"})
    assert response.status_code == 422
    detail = response.json()["detail"][0]
    assert detail["loc"] == ["body", "instance"] and "coffee_can_1" in detail["known"]
    assert client.get("/orders").json() == []  # nothing was queued


@pytest.mark.parametrize("body, field", [
    ({"item_class": "CoffeeCan", "priority": "high"}, "priority"),
    ({"item_class": "CoffeeCan", "priority": -1}, "priority"),
    ({"item_class": "CoffeeCan", "priority": 2.5}, "priority"),
    ({"item_class": "CoffeeCan", "priority": True}, "priority"),
    ({"item_class": 7}, "item_class"),
    ({"item_class": ""}, "item_class"),
    ({"item_class": "CoffeeCan", "colour": "red"}, "colour"),
])
def test_a_malformed_body_gets_422_naming_the_field(client, body, field):
    response = client.post("/orders", json=body)
    assert response.status_code == 422
    assert field in [part for d in response.json()["detail"] for part in d["loc"]]


@pytest.mark.parametrize("content, kind", [
    (json.dumps({}), "application/json"),
    (json.dumps({"item_class": "CoffeeCan", "instance": "coffee_can_1"}), "application/json"),
    ("{not json", "application/json"),
    (json.dumps({"item_class": "CoffeeCan"}), "text/plain"),  # what a cross-site form could send
])
def test_a_body_that_is_not_one_json_order_gets_422(client, content, kind):
    response = client.post("/orders", content=content, headers={"Content-Type": kind})
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"][0] == "body"
    assert client.get("/orders").json() == []


def test_a_foreign_host_header_is_refused_on_loopback(client):
    """No DNS rebinding: a page of evil.example resolving to 127.0.0.1 gets nothing."""
    assert client.get("/state", headers={"Host": "evil.example"}).status_code == 400
    assert client.options("/orders", headers={"Origin": "http://evil.example",
                                               "Access-Control-Request-Method": "POST"}).status_code == 405  # no CORS


def test_orders_go_waiting_running_served_and_a_waiting_one_can_be_cancelled(client):
    first = client.post("/orders", json={"item_class": "CoffeeCan"})
    assert first.status_code == 201 and first.json()["status"] == "waiting"
    first_id = first.json()["id"]
    seen = wait_until(lambda: order_row(client, first_id)["status"] == "running" and {"running"}, "the order to run")
    bottle = client.post("/orders", json={"instance": "juice_bottle_1", "priority": 5}).json()
    spare = client.post("/orders", json={"item_class": "TeaBox", "priority": 1}).json()
    assert [bottle["status"], spare["status"]] == ["waiting", "waiting"]
    assert [row["id"] for row in client.get("/orders").json()] == [first_id, bottle["id"], spare["id"]]

    cancelled = client.delete(f"/orders/{spare['id']}")
    assert cancelled.status_code == 200 and cancelled.json()["status"] == "cancelled"
    assert client.delete(f"/orders/{spare['id']}").status_code == 409     # already cancelled
    running = client.delete(f"/orders/{first_id}")
    assert running.status_code == 409 and "running" in running.json()["detail"]
    assert client.delete("/orders/999999").status_code == 404

    served = wait_final(client, first_id)
    seen.add(served["status"])
    assert seen == {"running", "served"} and served["item"] == "coffee_can_1" and served["cause"] == ""
    assert wait_final(client, bottle["id"])["status"] == "served"
    assert client.delete(f"/orders/{first_id}").status_code == 409        # finished
    assert order_row(client, spare["id"])["status"] == "cancelled"        # never posted, never run
    state = client.get("/state").json()
    assert "PickObject(robot_1, juice_bottle_1, display_1)" in [line["action"] for line in state["plan"]]
    assert all(line["say"] for line in state["plan"])
    edges = {(e["from"], e["relation"], e["to"]) for e in client.get("/graph").json()["edges"]}
    assert {("coffee_can_1", "on_physical", state["home"]), ("juice_bottle_1", "on_physical", state["home"])} <= edges


def test_an_order_of_a_class_the_store_ran_out_of_fails_with_its_cause(client):
    row = client.post("/orders", json={"item_class": "JuiceBottle"}).json()
    failed = wait_final(client, row["id"])
    assert failed["status"] == "failed"
    assert failed["cause"].startswith("DomainError: No JuiceBottle available to order") and "juice_bottle_1" in failed["cause"]


def test_an_item_too_wide_for_the_gripper_fails_with_the_cause_before_any_try(client):
    row = client.post("/orders", json={"instance": "mug_1"}).json()
    failed = wait_final(client, row["id"])
    assert failed["status"] == "failed" and "mug_1 is too wide for the gripper" in failed["cause"]
    records = [json.loads(line) for line in client.get("/report").text.splitlines()]
    assert not [r for r in records if r["type"] == "action" and "mug_1" in r["action"]]


def test_a_burst_of_100_orders_from_4_clients_is_queued_by_priority_and_every_one_finishes(grocery_server, client):
    rng = np.random.default_rng(14)
    bodies = [{"instance": "juice_bottle_1"} if rng.random() < 0.3 else {"item_class": "JuiceBottle"} for _ in range(100)]
    for body in bodies:
        body["priority"] = int(rng.integers(0, 20))
    accepted: list[dict] = []
    lock = threading.Lock()

    def post(part):
        with grocery_server.client() as own:
            for body in part:
                response = own.post("/orders", json=body)
                with lock:
                    accepted.append({"code": response.status_code, **response.json(), "sent": body})

    threads = [threading.Thread(target=post, args=(bodies[k::4],)) for k in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert [a["code"] for a in accepted] == [201] * 100
    ids = [a["id"] for a in accepted]
    assert len(set(ids)) == 100
    for a in accepted:
        assert a["priority"] == a["sent"]["priority"]

    def burst():
        return [row for row in client.get("/orders").json() if row["id"] in set(ids)]

    listed = burst()
    assert sorted(r["id"] for r in listed) == sorted(ids)              # none dropped, none duplicated
    keys = [(-r["priority"], r["id"]) for r in listed]
    assert keys == sorted(keys)                                         # listed in serving order
    def finished():
        rows = burst()
        return rows if all(r["status"] in FINAL for r in rows) else None

    done = wait_until(finished, "the burst to finish")
    by_kind = {r["id"]: r for r in done}
    for a in accepted:
        row = by_kind[a["id"]]
        if "instance" in a["sent"]:
            assert row["status"] == "served", row                        # the bottle is home already
        else:
            assert row["status"] == "failed" and row["cause"].startswith("DomainError: No JuiceBottle available"), row
    for first in done:  # whenever an order was taken, no order waiting then came before it
        waiting = [r for r in done if r["created"] < first["started"] < r["started"]]
        assert all((-first["priority"], first["id"]) < (-r["priority"], r["id"]) for r in waiting), first


def test_the_report_is_the_json_lines_of_the_run_so_far(client):
    response = client.get("/report")
    assert response.status_code == 200 and response.headers["content-type"].startswith("application/x-ndjson")
    records = [json.loads(line) for line in response.text.splitlines()]
    actions = [r["action"] for r in records if r["type"] == "action"]
    assert "ReleaseObject(robot_1, coffee_can_1, counter_1)" in actions
    assert "ReleaseObject(robot_1, juice_bottle_1, counter_1)" in actions
    summaries = [r for r in records if r["type"] == "summary"]
    assert len(summaries) == sum(1 for r in records if r["type"] == "header") and summaries[0]["success"]
