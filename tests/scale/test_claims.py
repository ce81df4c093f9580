"""Claims in the shared store (kb.store_claims): exactly one robot holds an item whatever
the order in which the robots' requests reach the store - every interleaving of two
claimants' first eight steps (both choose their tickets within them), seeded schedules of
three (two Engines in two processes sent for one item at once: tests/scale/
test_shared_world.py); a robot killed mid-claim is waited for, named, and cleared when it comes
back; a released claim can be taken."""

from __future__ import annotations

import itertools
import numpy as np
import pytest

from core.errors import ClaimStuck
from kb import store_claims as claims
from kb import store_rdf as rdf
from kb.store import open_store
from tests.scale.test_store import small_kb


def drive(backend, item: str, sources: list[str], schedule) -> dict[str, str]:
    """Run one claim per source, stepping the source ``schedule`` names at each step (a
    finished one is skipped), then the rest round-robin; source -> the holder it read."""
    steps = {source: claims.claim_steps(backend, item, source) for source in sources}
    read: dict[str, str] = {}

    def step(source: str) -> None:
        try:
            next(steps[source])
        except StopIteration as finished:
            read[source] = finished.value
            del steps[source]

    for index in schedule:
        running = [source for source in sources if source in steps]
        if not running:
            break
        step(running[index % len(running)])
    while steps:
        for source in [source for source in sources if source in steps]:
            step(source)
    return read


def check_one_holder(backend, item: str, read: dict[str, str]) -> None:
    assert len(set(read.values())) == 1, read           # every robot read the same holder
    holder = next(iter(read.values()))
    assert holder in read and claims.holders(backend)[item] == holder
    assert list(claims._tickets(backend, item)) == [holder]  # the others took their tickets back


def test_every_interleaving_of_two_claimants_gives_one_holder(tmp_path):
    backend = rdf.open_backend(tmp_path / "store")
    holders = set()
    for number, schedule in enumerate(itertools.product((0, 1), repeat=8)):
        item = f"tea_box_{number}"
        read = drive(backend, item, ["robot_1", "robot_2"], schedule)
        check_one_holder(backend, item, read)
        holders.add(read["robot_1"])
    assert holders == {"robot_1", "robot_2"}  # both orders happen: the test does race them
    backend.close()


def test_seeded_schedules_of_three_claimants(tmp_path):
    backend = rdf.open_backend(tmp_path / "store")
    rng = np.random.default_rng(30)
    for number in range(150):
        item = f"can_{number}"
        check_one_holder(backend, item, drive(backend, item, ["r1", "r2", "r3"], rng.integers(0, 3, size=18)))
    backend.close()


def test_a_claim_is_kept_and_released(tmp_path):
    backend = rdf.open_backend(tmp_path / "store")
    assert claims.claim(backend, "mug_1", "robot_2") == "robot_2"
    assert claims.claim(backend, "mug_1", "robot_1") == "robot_2"  # refused, and its ticket taken back
    assert claims.holders(backend) == {"mug_1": "robot_2"}
    assert claims.claim(backend, "mug_1", "robot_2") == "robot_2"  # claiming again keeps it
    claims.release(backend, "mug_1", "robot_2")
    assert claims.claim(backend, "mug_1", "robot_1") == "robot_1"
    backend.close()


def test_a_robot_killed_mid_claim_is_named_then_cleared(tmp_path, monkeypatch):
    path = tmp_path / "store"
    store = open_store(path)
    store.attach(small_kb(), source="robot_2")
    half = claims.claim_steps(store._backend, "coffee_can_1", "robot_2")
    next(half), next(half)  # robot_2 wrote "choosing" and is killed before its ticket
    store.close()
    monkeypatch.setattr(claims, "CLAIM_POLLS", 3)
    monkeypatch.setattr(claims, "POLL_S", 0.0)
    other = open_store(path)
    other.attach(small_kb(), source="robot_1")
    with pytest.raises(ClaimStuck, match=r"'coffee_can_1'.*'robot_2'"):
        other.claim("coffee_can_1")
    other.close()
    back = open_store(path)
    back.attach(small_kb(), source="robot_2")  # robot_2 comes back: its mark is cleared
    back.close()
    again = open_store(path)
    again.attach(small_kb(), source="robot_1")
    assert again.claim("coffee_can_1") == "robot_1"
    again.close()
