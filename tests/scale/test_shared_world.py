"""Two Engines in two processes share one `oxigraph serve` endpoint: what robot A perceives
or grasps is in robot B's KB after one sync, conflicting beliefs are settled by time, an
item A claimed is refused to B, and an endpoint that dies mid-run is survived (local KB,
re-sync, the gap in the report). Durability: an Engine killed by SIGKILL mid-run, and a new
Engine on the same store resumes every event, none twice."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from core.detections import UNKNOWN_CLASS
from core.errors import ItemClaimed, StoreUnavailable
from core.geometry import Pose
from evaluation.oxigraph_server import OxigraphServer, free_port
from knowplan.engine import Engine

CHILD = Path(__file__).with_name("engine_child.py")


def child(*args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, str(CHILD), *args], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True, env=dict(os.environ))


def answer(process: subprocess.Popen, **command):
    process.stdin.write(json.dumps(command) + "\n")
    process.stdin.flush()
    return json.loads(process.stdout.readline())


def test_an_unreachable_store_stops_the_engine_before_it_starts():
    url = f"http://127.0.0.1:{free_port()}"
    with pytest.raises(StoreUnavailable, match=url):
        Engine("grocery", store=url)


def test_two_engines_share_one_endpoint(tmp_path):
    server = OxigraphServer(tmp_path / "served").start()
    robot_b = None
    try:
        with Engine("grocery", seed=0, store=server.url) as robot_a:
            robot_a.kb.perceive("coffee_can_1", None, Pose.from_xyz_yaw(0.1, 0.2, 0.5), None, 1.0, 5.0)
            robot_b = child("serve", server.url, "robot_2")
            assert json.loads(robot_b.stdout.readline()) == {"ready": True}
            assert answer(robot_b, do="belief", item="coffee_can_1") == {"time": 5.0, "x": 0.1}  # replayed on attach
            robot_a.kb.perceive("coffee_can_1", None, Pose.from_xyz_yaw(0.12, 0.2, 0.5), None, 1.0, 9.0)
            assert answer(robot_b, do="sync")["applied"] == 1
            assert answer(robot_b, do="belief", item="coffee_can_1") == {"time": 9.0, "x": 0.12}
            # B saw it earlier (its clock is behind): the later belief stands, in both KBs
            answer(robot_b, do="perceive", item="coffee_can_1", xyz=[0.3, 0.2, 0.5], time=7.0)
            assert answer(robot_b, do="belief", item="coffee_can_1") == {"time": 9.0, "x": 0.12}
            assert robot_a.store.sync() == 1 and robot_a.kb.belief("coffee_can_1")["pose"].position[0] == 0.12
            # A takes the can: after one sync B no longer believes it is on the shelf
            robot_a.kb.grasped("coffee_can_1", "hand_1", 10.0)
            answer(robot_b, do="sync")
            assert answer(robot_b, do="belief", item="coffee_can_1") is None
            # both are sent for the last tea box: the one who claimed it first plans, the other is refused
            robot_a.post_goal("(on tea_box_2 counter_1)")
            refused = answer(robot_b, do="order", item="tea_box_2")
            assert refused["error"].startswith("ItemClaimed") and "'robot_1'" in refused["error"]
            assert answer(robot_b, do="order", item="tea_box_1") == {"ok": True}
            with pytest.raises(ItemClaimed, match="robot_2"):
                robot_a.post_goal("(on tea_box_1 counter_1)")
            # both sent for one item at the same moment: exactly one of them gets it
            robot_b.stdin.write(json.dumps({"do": "order", "item": "soda_can_1"}) + "\n")
            robot_b.stdin.flush()
            try:
                robot_a.post_goal("(on soda_can_1 counter_1)")
                a_got_it = True
            except ItemClaimed:
                a_got_it = False
            b_got_it = json.loads(robot_b.stdout.readline()) == {"ok": True}
            assert a_got_it != b_got_it
            assert {entry["source"]: entry["claims"] for entry in robot_a.store.robots()}[
                "robot_1" if a_got_it else "robot_2"].count("soda_can_1") == 1
            # the endpoint dies: A keeps its local KB, re-syncs when it is back, the report has the gap
            server.stop()
            robot_a.kb.perceive("mug_1", None, Pose.from_xyz_yaw(0.1, -0.2, 0.5), None, 1.0, 12.0)
            assert robot_a.kb.belief("mug_1")["time"] == 12.0 and robot_a.store.sync() == 0
            server.start()
            robot_a.store.sync()
            assert answer(robot_b, do="sync")["applied"] == 1
            assert answer(robot_b, do="belief", item="mug_1") == {"time": 12.0, "x": 0.1}
            robot_a.start_run("gap")
            gaps = robot_a.finish_run("SUCCESS").final_state["store"]["gaps"]
            assert gaps and gaps[0]["from_s"] == 12.0 and gaps[0]["until"] is not None and "does not answer" in gaps[0]["error"]
            robot_b.stdin.write(json.dumps({"do": "quit"}) + "\n")
            robot_b.stdin.flush()
            assert robot_b.wait(timeout=60) == 0
    finally:
        if robot_b is not None and robot_b.poll() is None:
            robot_b.kill()
            robot_b.wait()
        server.stop()


def test_a_killed_engine_is_resumed_from_the_store(tmp_path):
    store = str(tmp_path / "store")
    running = child("run", store, "coffee_can_1")
    stored = []
    try:
        for line in running.stdout:
            record = json.loads(line)
            if "type" in record:
                stored.append((record["type"], record["object"], record["time"]))
            if sum(kind == "VisualObjectPerception" for kind, _, _ in stored) >= 3:
                break  # mid-run: it has looked, it has not delivered
        running.send_signal(signal.SIGKILL)
        running.wait()
    finally:
        if running.poll() is None:
            running.kill()
            running.wait()
    assert len(stored) >= 4 and running.returncode == -signal.SIGKILL
    with Engine("grocery", seed=0, store=store) as resumed:
        events = [(e["type"], id, e["time"], json.dumps(e.get("pose"))) for id in resumed.kb.individuals()
                  for e in resumed.kb.events(id)]
        assert len(events) == len(set(events))  # none twice
        assert set(stored) <= {(kind, id, time) for kind, id, time, _ in events}  # every one before the kill
        assert resumed.store.count_events() == len(events)
        # the resumed robot looks at the display again: its clock ran on after the store's
        # latest event (the world was rebuilt at 0), so the new beliefs are the later ones
        latest = max(time for _, _, time, _ in events)
        info = resumed.kb.furniture_info("display_1")
        x, y, _ = info["pose"].position
        seen = [d for d in resumed.perception.perceive((x, y, info["levels"][0] + 0.05)) if d.cls != UNKNOWN_CLASS]
        for detection in seen:
            resumed.kb.perceive(detection.id, detection.cls, detection.pose, detection.size, detection.confidence,
                                detection.time)
        assert seen and min(detection.time for detection in seen) > latest
        assert all(resumed.kb.belief(detection.id)["time"] == detection.time for detection in seen)
        assert resumed.store.count_events() == len(events) + len(seen)
