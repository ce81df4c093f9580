"""``--hand-over``: a customer takes each served item from the counter. The item leaves the
catalogue and the graph, and a later order of it is refused with 422 naming it. This runs
on a real server over grocery.yaml."""

from __future__ import annotations

import pytest

from tests.web.conftest import serving, wait_final, wait_until


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    with serving(tmp_path_factory.mktemp("hand_over"), hand_over=True) as api:
        yield api


def _instances(state):
    return {i["id"] for i in state["catalogue"]["instances"]}


def test_a_served_item_is_taken_away_and_can_no_longer_be_ordered(client):
    before = client.get("/state").json()
    item = sorted(_instances(before))[0]
    order = client.post("/orders", json={"instance": item}).json()
    assert wait_final(client, order["id"])["status"] == "served"
    after = wait_until(lambda: (s := client.get("/state").json()) and item not in _instances(s) and s,
                       "the item to leave the catalogue")
    assert _instances(after) == _instances(before) - {item}
    assert item not in {node["id"] for node in client.get("/graph").json()["nodes"]}
    refused = client.post("/orders", json={"instance": item})
    assert refused.status_code == 422 and item in refused.text
