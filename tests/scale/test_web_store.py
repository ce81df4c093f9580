"""The web front end pointed at a shared store (`knowplan serve --store URL`): GET /robots
shows its own robot and another robot writing into the same endpoint."""

from __future__ import annotations

import time

import httpx

from core.geometry import Pose
from evaluation.oxigraph_server import OxigraphServer, free_port
from kb.knowledge_base import KnowledgeBase
from kb.store import open_store
from knowplan.web.config import check_serve_options
from knowplan.web.server import ServerThread

SAFETY_NET_S = 600.0  # a loaded 2-core machine builds the worker's Engine in ~10-60 s


def test_the_page_shows_every_robot_of_the_store(tmp_path):
    with OxigraphServer(tmp_path / "served") as endpoint:
        other = KnowledgeBase(loader="rdflib")
        other.add_robot("robot_9", hand="hand_9", base_pose=Pose.from_xyz_yaw(2.0, -1.0, 0.0, 0.5), time=3.0)
        # the other robot's KB holds only its own individuals (same ontology as the grocery scene's)
        port = free_port()
        config = check_serve_options(port=port, data_dir=tmp_path / "web", mute=True, store=endpoint.url)
        thread = ServerThread(config)
        thread.start()
        try:
            thread.wait_started()
            with httpx.Client(base_url=f"http://127.0.0.1:{port}", timeout=30.0) as client:
                deadline = time.monotonic() + SAFETY_NET_S
                while client.get("/state").json().get("status") not in ("idle", "error") and time.monotonic() < deadline:
                    time.sleep(0.5)
                assert client.get("/state").json()["status"] == "idle"
                sources = {robot["source"] for robot in client.get("/robots").json()["robots"]}
                assert sources == {"robot_1"}
                store = open_store(endpoint.url)
                store.attach(other, source="robot_9")
                robots = {robot["source"]: robot for robot in client.get("/robots").json()["robots"]}
                assert set(robots) == {"robot_1", "robot_9"}
                assert (robots["robot_9"]["x"], robots["robot_9"]["y"], robots["robot_9"]["time"]) == (2.0, -1.0, 3.0)
                store.close()
        finally:
            thread.stop()
            other.close()
