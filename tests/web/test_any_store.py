"""The catalogue and the order checks come from the KB: a renamed store (tests/e2e/scenes)."""

from __future__ import annotations

from pathlib import Path

import pytest

from sim.scene import load_scene

from tests.web.conftest import serving, wait_final

SCENE = Path(__file__).resolve().parents[1] / "e2e" / "scenes" / "renamed_store.yaml"


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    with serving(tmp_path_factory.mktemp("renamed"), scene=SCENE) as client:
        yield client


def test_the_catalogue_of_a_renamed_store_is_its_own(client):
    scene = load_scene(SCENE)
    state = client.get("/state").json()
    assert state["home"] == "till_1"
    assert {c["name"] for c in state["catalogue"]["classes"]} == {item.cls for item in scene.items}
    assert {i["id"] for i in state["catalogue"]["instances"]} == {item.id for item in scene.items}
    response = client.post("/orders", json={"item_class": "CoffeeCan"})  # grocery's, not this store's
    assert response.status_code == 422
    assert response.json()["detail"][0]["known"] == sorted({item.cls for item in scene.items})


def test_an_order_of_a_declared_class_is_delivered_to_the_store_s_home(client):
    row = client.post("/orders", json={"item_class": "Yogurt"}).json()
    served = wait_final(client, row["id"])
    assert served["status"] == "served" and served["goal"] == "(on yogurt_1 till_1)", served
