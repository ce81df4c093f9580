"""The episode runner: JSON Lines streaming, --resume, crash retry-once then `crashed`,
bad input (a resume file of another run, an address that does not answer)."""

from __future__ import annotations

import json
import os
import socket
import sys
from pathlib import Path

import pytest
import ray.cloudpickle

from core.errors import RayUnavailable, RunnerError
from knowplan.episodes import run_episodes

# the episode functions below live in a test module the workers cannot import: send them by value
ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])


def square(task: dict) -> dict:
    return {"seed": task["seed"], "value": task["seed"] ** 2, "success": task["seed"] % 3 != 0}


def crash_on_seed_2(task: dict) -> dict:
    if task["seed"] == 2:
        os._exit(3)  # the worker process dies mid-episode, every time
    return square(task)


def crash_once(task: dict) -> dict:
    marker = Path(task["marker"])
    if task["seed"] == 1 and not marker.exists():
        marker.write_text("crashed once")
        os._exit(3)  # dies on the first try only: the retry finishes it
    return square(task)


def stop_after(task: dict) -> dict:
    if task["seed"] >= task["stop"]:
        raise KeyboardInterrupt  # an interrupted run: the episodes before it are in the file
    return square(task)


def test_serial_streams_every_episode(tmp_path):
    out = tmp_path / "run.jsonl"
    run = run_episodes(square, [{"seed": s} for s in range(4)], out=out, progress=False)
    assert [row["value"] for row in run.rows] == [0, 1, 4, 9]
    lines = [json.loads(line) for line in out.read_text().splitlines()]
    assert [line["key"] for line in lines] == [0, 1, 2, 3] and {line["status"] for line in lines} == {"done"}


def test_resume_runs_only_the_missing_seeds(tmp_path):
    out = tmp_path / "run.jsonl"
    tasks = [{"seed": s, "stop": 3} for s in range(5)]
    with pytest.raises(KeyboardInterrupt):
        run_episodes(stop_after, tasks, out=out, progress=False)
    assert len(out.read_text().splitlines()) == 3
    with out.open("a") as handle:
        handle.write('{"key": 3, "task": {"se')  # the cut last line of a killed run
    resumed_tasks = [{"seed": s, "stop": 99} for s in range(5)]
    with pytest.raises(RunnerError, match="another run"):  # the same seeds under other options
        run_episodes(stop_after, resumed_tasks, resume=out, progress=False)
    seen = []

    def counting(task):
        seen.append(task["seed"])
        return square(task)

    run = run_episodes(counting, tasks, resume=out, progress=False)
    assert seen == [3, 4] and run.resumed == 3
    assert [row["value"] for row in run.rows] == [0, 1, 4, 9, 16]
    fresh = run_episodes(square, tasks, progress=False)
    assert fresh.rows == run.rows
    assert [json.loads(line)["key"] for line in out.read_text().splitlines()] == [0, 1, 2, 3, 4]


def test_duplicate_keys_are_refused():
    with pytest.raises(RunnerError, match="appears twice"):
        run_episodes(square, [{"seed": 1}, {"seed": 1}], progress=False)


def test_a_crashed_worker_is_retried_once_then_recorded(local_ray, tmp_path):
    out = tmp_path / "run.jsonl"
    tasks = [{"seed": s, "marker": str(tmp_path / "marker")} for s in range(4)]
    run = run_episodes(crash_once, tasks, ray="auto", out=out, progress=False)
    assert [row["seed"] for row in run.rows] == [0, 1, 2, 3] and run.crashed == []  # seed 1 died once
    run = run_episodes(crash_on_seed_2, [{"seed": s} for s in range(4)], ray="auto", out=out, progress=False)
    assert [row["seed"] for row in run.rows] == [0, 1, 3]
    assert [entry["key"] for entry in run.crashed] == [2] and "WorkerCrashedError" in run.crashed[0]["error"]
    records = {json.loads(line)["key"]: json.loads(line) for line in out.read_text().splitlines()}
    assert records[2]["status"] == "crashed" and records[3]["status"] == "done"
    # on resume the crashed seed is run again (it is not a finished episode)
    again = run_episodes(square, [{"seed": s} for s in range(4)], resume=out, progress=False)
    assert again.resumed == 3 and [row["seed"] for row in again.rows] == [0, 1, 2, 3]


def test_an_address_that_does_not_answer():
    with socket.socket() as probe:  # a free port nobody listens on
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    with pytest.raises(RayUnavailable, match=f"127.0.0.1:{port}"):
        run_episodes(square, [{"seed": 0}], ray=f"127.0.0.1:{port}", progress=False)
    with pytest.raises(RayUnavailable, match="expected 'auto'"):
        run_episodes(square, [{"seed": 0}], ray="nowhere", progress=False)


KILLED_RUN = """
import sys, time
from knowplan.episodes import run_episodes

def slow_square(task):
    if task["seed"] >= 3:
        time.sleep(60)  # the run is killed while this episode runs
    return {"seed": task["seed"], "value": task["seed"] ** 2, "success": True}

run_episodes(slow_square, [{"seed": s} for s in range(6)], out=sys.argv[1], progress=False)
"""


def test_resume_after_a_killed_run(tmp_path):
    import signal
    import subprocess
    import time

    out = tmp_path / "run.jsonl"
    process = subprocess.Popen([sys.executable, "-c", KILLED_RUN, str(out)], env=dict(os.environ))
    try:
        deadline = time.monotonic() + 120  # a safety net on a loaded machine
        while (not out.exists() or len(out.read_text().splitlines()) < 3) and time.monotonic() < deadline:
            time.sleep(0.1)
        process.send_signal(signal.SIGKILL)
        process.wait()
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert [json.loads(line)["key"] for line in out.read_text().splitlines()] == [0, 1, 2]
    seen = []

    def counting(task):
        seen.append(task["seed"])
        return square(task)

    run = run_episodes(counting, [{"seed": s} for s in range(6)], resume=out, progress=False)
    assert seen == [3, 4, 5] and run.resumed == 3 and [row["value"] for row in run.rows] == [0, 1, 4, 9, 16, 25]
    assert len(out.read_text().splitlines()) == 6


def mark_warm() -> None:
    os.environ["KP_TEST_WARMED_PID"] = str(os.getpid())  # process state: what a warm-up loads stays


def warm_square(task: dict) -> dict:
    return {**square(task), "warm": os.environ.get("KP_TEST_WARMED_PID") == str(os.getpid()), "pid": os.getpid()}


def test_every_episode_runs_warm_serially_and_on_ray(local_ray, monkeypatch):
    monkeypatch.delenv("KP_TEST_WARMED_PID", raising=False)
    tasks = [{"seed": seed} for seed in range(6)]
    cold = run_episodes(warm_square, tasks, progress=False)
    assert not any(row["warm"] for row in cold.rows)
    serial = run_episodes(warm_square, tasks, progress=False, warm_up=mark_warm)
    assert all(row["warm"] for row in serial.rows) and serial.warm_s <= serial.wall_s
    on_ray = run_episodes(warm_square, tasks, ray="auto", progress=False, warm_up=mark_warm)
    assert all(row["warm"] for row in on_ray.rows), on_ray.rows  # each worker warmed before its first episode
    assert [row["value"] for row in on_ray.rows] == [row["value"] for row in cold.rows]


WARM_CALLS = []


def counted_warm() -> None:
    WARM_CALLS.append(os.getpid())
    mark_warm()


def test_a_worker_ray_did_not_warm_first_warms_before_its_first_episode_once(monkeypatch):
    # Ray may give an episode a worker process the up-front warm-up never reached (a busy
    # one replaced by a fresh one): the episode's task warms that process first, once
    from knowplan import episodes
    monkeypatch.setattr(episodes, "_WARMED", set())
    monkeypatch.delenv("KP_TEST_WARMED_PID", raising=False)
    WARM_CALLS.clear()
    rows = [episodes._warm_episode(warm_square, counted_warm, {"seed": seed}) for seed in (2, 3)]
    assert [row["warm"] for row in rows] == [True, True] and [row["value"] for row in rows] == [4, 9]
    assert WARM_CALLS == [os.getpid()]                       # warmed once, before the first
    assert episodes._warm_episode(warm_square, None, {"seed": 1})["value"] == 1   # no warm-up given
