"""One runner for every episode benchmark: serially in-process, or as Ray tasks.

An episode is a call ``function(task) -> dict`` of a top-level function on a JSON-able
task (a dict with a key field, ``seed`` by default). The runner

- runs the tasks serially in this process (no ``--ray``), on a local Ray it starts with
  every core (``--ray auto``) or on an existing cluster (``--ray HOST:PORT``); each Ray
  task runs in a worker process of its own, and Ray reuses that process for later tasks,
  so what a worker loaded (PyBullet, SWI-Prolog, the ontology's caches) stays loaded;
- streams each finished episode as one line of a JSON Lines file, so an interrupted run
  keeps every finished episode, and ``--resume FILE`` runs only the tasks not in it;
- retries a task whose worker process died once (Ray's own ``max_retries``), then records
  it as ``crashed`` with its key: the run completes and says so;
- shows a tqdm bar with the running success rate.

Rows come back in task order whatever ran where, and every row goes through JSON (as
the file holds it), so a resumed run and a fresh one give the same summary.

    >>> from knowplan.episodes import run_episodes
    >>> run = run_episodes(abs_row, [{"seed": -1}], progress=False)   # doctest: +SKIP
"""

from __future__ import annotations

import argparse
import json
import os
import socket
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterator, Sequence

from core.errors import KnowplanError, RayUnavailable, RunnerError, shown

#: memory of the object store of a local Ray this runner starts: episode rows are small,
#: and the default (30 % of RAM) would take /dev/shm from everyone on a shared machine
LOCAL_OBJECT_STORE_BYTES = 128 * 1024 * 1024
#: a Ray address must accept a TCP connection within this (a safety net, not a work limit)
CONNECT_TIMEOUT_S = 5.0
#: what a Ray worker dying looks like (the task was retried once already)
_CRASH_ERRORS = ("WorkerCrashedError", "NodeDiedError", "OutOfMemoryError", "ObjectLostError",
                 "LocalRayletDiedError", "TaskUnschedulableError")


@dataclass
class EpisodeRun:
    """What a run gave: ``rows`` in task order (finished episodes only), ``crashed``
    (``{"key", "task", "error"}`` of each task whose worker died twice), how many rows came
    from the resumed file, where it ran, and its wall time."""

    rows: list[dict[str, Any]] = field(default_factory=list)
    crashed: list[dict[str, Any]] = field(default_factory=list)
    resumed: int = 0
    where: str = "serial"
    wall_s: float = 0.0
    warm_s: float = 0.0  # of wall_s: before the first episode could start (Ray start-up, warm_up)


def key_text(key: Any) -> str:
    """A task key as text (the file's index): JSON of the key, so 3 and "3" differ."""
    return json.dumps(key, sort_keys=True)


def _through_json(value: Any, what: str) -> Any:
    try:
        return json.loads(json.dumps(value))
    except (TypeError, ValueError) as error:
        raise RunnerError(f"{what}: expected JSON-able data, got {shown(value)} ({error})") from None


def read_finished(path: Path, tasks_by_key: dict[str, dict], key: str) -> dict[str, dict]:
    """key text -> record of each finished (not crashed) episode in a JSON Lines file;
    RunnerError when a line is not JSON or names a task this run does not have as written."""
    finished: dict[str, dict] = {}
    if not path.exists():
        return finished
    with path.open(encoding="utf-8") as handle:
        for number, line in enumerate(handle, 1):
            if not line.strip():
                continue
            try:
                record = json.loads(line)
                index = key_text(record["key"])
            except (ValueError, KeyError, TypeError):
                if not line.endswith("\n"):
                    break  # the last line of a killed run may be cut short: that episode reruns
                raise RunnerError(f"{path}:{number}: expected a JSON object with 'key', 'task', 'status'; "
                                  f"got {shown(line.strip())}") from None
            expected = tasks_by_key.get(index)
            if expected is None or record.get("task") != expected:
                raise RunnerError(f"{path}:{number}: episode {key}={record['key']!r} was written by another run "
                                  f"(task {shown(record.get('task'))}, this run has {shown(expected)}); "
                                  "resume with the same options or give a new file")
            if record.get("status") == "done":
                finished[index] = record
    return finished


def _drop_cut_line(path: Path) -> None:
    """Cut a file back to its last whole line: a run killed mid-write leaves half a record,
    and the records appended after it must start on a line of their own."""
    if not path.exists():
        return
    data = path.read_bytes()
    if data and not data.endswith(b"\n"):
        path.write_bytes(data[:data.rfind(b"\n") + 1])


def _serial(function: Callable, tasks: Sequence[dict]) -> Iterator[tuple[int, dict | None, str | None]]:
    for index, task in enumerate(tasks):
        yield index, function(task), None


def _check_address(address: str) -> None:
    """RayUnavailable unless ``address`` (``host:port`` or ``ray://host:port``) accepts a connection."""
    hostport = address.split("://", 1)[-1]
    host, _, port = hostport.rpartition(":")
    if not host or not port.isdigit():
        raise RayUnavailable(f"--ray {address!r}: expected 'auto', HOST:PORT or ray://HOST:PORT")
    try:
        socket.create_connection((host, int(port)), timeout=CONNECT_TIMEOUT_S).close()
    except OSError as error:
        raise RayUnavailable(f"Ray cluster at {address!r} does not answer: {error}") from None


def start_ray(address: str, num_cpus: int | None = None) -> bool:
    """Start a local Ray (``auto``, ``num_cpus`` or every core) or join the cluster at
    ``address``; False when Ray was already running in this process (then it is kept)."""
    import ray

    if address != "auto":
        _check_address(address)  # even when Ray runs already: a wrong address is an error, not ignored
    if ray.is_initialized():
        return False
    options: dict[str, Any] = {"log_to_driver": False, "configure_logging": False}
    path = os.environ.get("PYTHONPATH")
    if address == "auto":
        # a local Ray's workers are children of this process and inherit its environment;
        # PYTHONPATH is named too so a source checkout (not pip-installed) is importable
        # Ray's raylet starts workers at niceness 15 unless told: on a shared machine they
        # would then yield to everything else, and a Ray run would not be compared fairly
        # with a serial one (niceness 0)
        os.environ.setdefault("RAY_worker_niceness", "0")
        options.update(num_cpus=num_cpus or os.cpu_count(), include_dashboard=False,
                       object_store_memory=LOCAL_OBJECT_STORE_BYTES)
        if path:
            options["runtime_env"] = {"env_vars": {"PYTHONPATH": path}}
        ray.init(**options)
    else:
        try:
            ray.init(address=address, **options)
        except ConnectionError as error:
            raise RayUnavailable(f"Ray cluster at {address!r} does not answer: {error}") from None
    return True


def warm_workers(warm_up: Callable[[], Any]) -> int:
    """Run ``warm_up`` once in each worker process of the running Ray: one task a CPU of the
    cluster, submitted together while every CPU is free, so Ray leases a worker to each; it
    reuses those processes for the episodes, which find the stack loaded. How many distinct
    worker processes warmed."""
    import ray

    count = max(1, int(ray.cluster_resources().get("CPU", 1)))
    return len(set(ray.get([ray.remote(num_cpus=1)(_warm).remote(warm_up) for _ in range(count)])))


#: the warm-ups this process has run (a Ray worker keeps it from one task to the next)
_WARMED: set[str] = set()


def _warm(warm_up: Callable[[], Any]) -> int:
    """Run ``warm_up`` in this process unless it ran here already; this process's id."""
    name = f"{warm_up.__module__}.{warm_up.__qualname__}"
    if name not in _WARMED:
        warm_up()
        _WARMED.add(name)
    return os.getpid()


def _warm_episode(function: Callable[[dict], dict], warm_up: Callable[[], Any] | None, task: dict) -> dict:
    """A Ray task: the episode, in a worker warmed first. ``warm_workers`` warms the workers
    Ray leased for its tasks, but Ray does not promise the episodes the same processes (a
    busy or restarted worker is replaced by a fresh one): such a one warms before its first
    episode here (seen: the fifth of six episodes ran cold on a loaded machine)."""
    if warm_up is not None:
        _warm(warm_up)
    return function(task)


def _on_ray(function: Callable, tasks: Sequence[dict], address: str,
            num_cpus: int | None, warm_up: Callable[[], Any] | None,
            ready: Callable[[], None]) -> Iterator[tuple[int, dict | None, str | None]]:
    import ray

    started = start_ray(address, num_cpus)
    try:
        if warm_up is not None:
            warm_workers(warm_up)
        ready()
        # max_retries counts re-runs after the worker process died (not Python exceptions)
        remote = ray.remote(num_cpus=1, max_retries=1)(_warm_episode)
        pending = {remote.remote(function, warm_up, task): index for index, task in enumerate(tasks)}
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            for reference in done:
                index = pending.pop(reference)
                try:
                    yield index, ray.get(reference), None
                except ray.exceptions.RayTaskError as error:
                    # the episode function raised: the same error a serial run shows
                    raise error.as_instanceof_cause() from None
                except ray.exceptions.RayError as error:
                    if type(error).__name__ not in _CRASH_ERRORS:
                        raise
                    yield index, None, f"{type(error).__name__}: {str(error).splitlines()[0]}"
    finally:
        if started:
            ray.shutdown()


def run_episodes(function: Callable[[dict], dict], tasks: Sequence[dict], *, key: str = "seed",
                 ray: str | None = None, num_cpus: int | None = None, out: str | Path | None = None,
                 resume: str | Path | None = None, success: Callable[[dict], bool] | None = None,
                 desc: str = "episodes", progress: bool = True,
                 warm_up: Callable[[], Any] | None = None) -> EpisodeRun:
    """Run ``function`` on every task; see the module docstring.

    Parameters
    ----------
    function:
        A top-level (importable or picklable) function, task dict -> JSON-able row dict.
    key:
        The task field that names an episode (unique within the run).
    ray:
        None: serially in this process; ``"auto"``: a local Ray with ``num_cpus`` (default
        every core); ``HOST:PORT`` / ``ray://HOST:PORT``: an existing cluster.
    out, resume:
        JSON Lines file to stream records into; ``resume`` also skips the tasks it holds
        as finished (and is the file written to).
    success:
        row -> bool for the progress bar's running rate (default ``row["success"]``).
    warm_up:
        A top-level function run before the first episode in this process (serially) or
        once in each Ray worker (``warm_workers``): what it loads stays loaded, so the
        first episodes do not pay for it. ``EpisodeRun.warm_s``: the seconds before the
        first episode could start (Ray's start-up, the warm-up).

    Raises
    ------
    RunnerError: duplicate keys, a resume file of another run, rows that are not JSON.
    RayUnavailable: the Ray address does not answer.
    """
    started = time.perf_counter()
    if ray is not None and ray != "auto":
        _check_address(ray)  # before any file is touched or bar drawn
    tasks = [_through_json(task, f"task {index}") for index, task in enumerate(tasks)]
    by_key = _tasks_by_key(tasks, key)
    path, finished = _run_file(out, resume, by_key, key)
    todo = [task for task in tasks if key_text(task[key]) not in finished]
    rows: dict[str, dict] = {index: record["row"] for index, record in finished.items()}
    crashed: dict[str, dict] = {}
    judge = success or (lambda row: bool(row.get("success")))
    warm = {"s": 0.0}

    def ready() -> None:  # the first episode can start: what came before is warm_s
        warm["s"] = time.perf_counter() - started

    if ray is None:
        if warm_up is not None:
            warm_up()
        ready()
    results = _serial(function, todo) if ray is None else _on_ray(function, todo, ray, num_cpus, warm_up, ready)
    bar = _progress(len(tasks), len(finished), desc, progress)
    wins = sum(judge(row) for row in rows.values())
    handle = path.open("a", encoding="utf-8") if path is not None else None
    try:
        for position, row, error in results:
            task = todo[position]
            index = key_text(task[key])
            record = _record(task, key, row, error)
            if error is None:
                rows[index] = record["row"]
                wins += judge(record["row"])
            else:
                crashed[index] = {"key": task[key], "task": task, "error": error}
            if handle is not None:
                handle.write(json.dumps(record) + "\n")
                handle.flush()  # a killed run keeps every line written so far
            if bar is not None:
                bar.update(1)
                bar.set_postfix(success=f"{wins / max(1, len(rows)):.2f}", crashed=len(crashed))
    finally:
        if handle is not None:
            handle.close()
        if bar is not None:
            bar.close()
    order = [key_text(task[key]) for task in tasks]
    return EpisodeRun(rows=[rows[i] for i in order if i in rows], crashed=[crashed[i] for i in order if i in crashed],
                      resumed=len(finished), where="serial" if ray is None else f"ray:{ray}",
                      wall_s=time.perf_counter() - started, warm_s=warm["s"])


def _run_file(out: str | Path | None, resume: str | Path | None, by_key: dict[str, dict],
              key: str) -> tuple[Path | None, dict[str, dict]]:
    """The JSON Lines file of the run and the records it already holds as finished (resumed)."""
    if resume is not None and out is not None and Path(out) != Path(resume):
        raise RunnerError(f"--resume {resume} and --out {out}: a resumed run appends to the file it resumes")
    path = Path(resume if resume is not None else out) if (resume or out) else None
    finished = read_finished(path, by_key, key) if resume is not None else {}
    if resume is not None:
        _drop_cut_line(path)
    if path is not None and resume is None:
        path.write_text("")  # a new run starts a new file; --resume appends
    return path, finished


def _record(task: dict, key: str, row: dict | None, error: str | None) -> dict:
    """The JSON Lines record of one finished episode: its row (checked JSON-able), or its crash."""
    if error is not None:
        return {"key": task[key], "task": task, "status": "crashed", "error": error}
    row = _through_json(row, f"episode {key}={task[key]!r}: its row")
    return {"key": task[key], "task": task, "status": "done", "row": row}


def _tasks_by_key(tasks: list[dict], key: str) -> dict[str, dict]:
    """Each task under the text of its ``key`` field; ``RunnerError`` for a missing or repeated one."""
    by_key: dict[str, dict] = {}
    for task in tasks:
        if key not in task:
            raise RunnerError(f"task {shown(task)}: expected a {key!r} field naming the episode")
        index = key_text(task[key])
        if index in by_key:
            raise RunnerError(f"tasks: {key}={task[key]!r} appears twice; expected one task per {key}")
        by_key[index] = task
    return by_key


def _progress(total: int, initial: int, desc: str, enabled: bool):
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, desc=desc, file=sys.stderr)


# ------------------------------------------------------------------ command line
def add_runner_arguments(parser: argparse.ArgumentParser) -> None:
    """``--ray``, ``--cpus``, ``--out`` and ``--resume`` for an episode benchmark."""
    group = parser.add_argument_group("episode runner (knowplan.episodes)")
    group.add_argument("--ray", metavar="ADDRESS",
                       help="run episodes as Ray tasks: 'auto' starts a local Ray with every core, "
                            "HOST:PORT joins a cluster (default: serially in this process)")
    group.add_argument("--cpus", type=int, help="CPUs of a local Ray (--ray auto; default every core)")
    group.add_argument("--out", metavar="FILE", help="stream every finished episode into this JSON Lines file")
    group.add_argument("--resume", metavar="FILE", help="run only the episodes this JSON Lines file lacks, appending to it")


def runner_options(arguments: argparse.Namespace) -> dict[str, Any]:
    """The keyword arguments of ``run_episodes`` from ``add_runner_arguments``' options."""
    return {"ray": arguments.ray, "num_cpus": arguments.cpus, "out": arguments.out, "resume": arguments.resume}


def report_crashed(run: EpisodeRun, key: str = "seed") -> None:
    """One stderr line per crashed episode, and a closing count (the run completed)."""
    for entry in run.crashed:
        print(f"crashed: {key} {entry['key']}: {entry['error']}", file=sys.stderr)
    if run.crashed:
        print(f"{len(run.crashed)} episode(s) crashed twice and were recorded as crashed", file=sys.stderr)


def main_of(main: Callable[[], int]) -> int:
    """Run a benchmark's ``main``; a ``KnowplanError`` (a Ray address that does not answer,
    a resume file of another run, a store that does not answer) is one line on stderr, exit 2."""
    try:
        return main()
    except KnowplanError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
