"""A second process with its own Engine on a shared store, for tests/scale (not a test).

    python engine_child.py run STORE ITEM     run the order (on ITEM counter_1), printing
                                              every event after the store took it
    python engine_child.py serve STORE ROBOT  an Engine whose robot is ROBOT; answers JSON
                                              commands on stdin (sync, belief, perceive, order)
"""

from __future__ import annotations

import json
import sys

from core.errors import KnowplanError
from core.geometry import Pose
from knowplan.engine import Engine
from sim import load_scene


def say(payload) -> None:
    print(json.dumps(payload), flush=True)


def run(store: str, item: str) -> None:
    engine = Engine("grocery", seed=0, store=store)
    # after the store's own listener: a line printed is an event the store has
    engine.kb._state.listeners.append(lambda individual, event: say(
        {"type": event.kind, "object": event.object, "time": event.time}))
    say({"started": True})
    engine.post_goal(f"(on {item} counter_1)")
    engine.run(until_idle=False)
    say({"finished": True})


def serve(store: str, robot: str) -> None:
    scene = load_scene("grocery")
    scene = scene.model_copy(update={"robot": scene.robot.model_copy(update={"id": robot, "hand": f"{robot}_hand"})})
    with Engine(scene, seed=1, store=store) as engine:
        say({"ready": True})
        for line in sys.stdin:
            command = json.loads(line)
            if command["do"] == "quit":
                break
            try:
                if command["do"] == "sync":
                    say({"applied": engine.store.sync()})
                elif command["do"] == "belief":
                    belief = engine.kb.belief(command["item"])
                    say(None if belief is None else {"time": belief["time"], "x": belief["pose"].position[0]})
                elif command["do"] == "perceive":
                    engine.kb.perceive(command["item"], None, Pose.from_xyz_yaw(*command["xyz"]), None, 1.0,
                                       command["time"])
                    say({"ok": True})
                elif command["do"] == "order":
                    engine.post_goal(f"(on {command['item']} counter_1)")
                    say({"ok": True})
            except KnowplanError as error:
                say({"error": f"{type(error).__name__}: {error}"})


if __name__ == "__main__":
    {"run": run, "serve": serve}[sys.argv[1]](*sys.argv[2:])
