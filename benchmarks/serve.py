"""The web front end under load: 20 orders from 4 concurrent clients.

Starts ``knowplan serve`` (a child process, speech on) on a free port with a fresh data
folder. One listener follows ``GET /events`` and fetches each announced sentence, as the
page does. Four clients each post their share of the orders (item classes drawn, seeded,
from the catalogue the server lists) and poll ``GET /state`` four times a second until
every order has finished. Prints the latency of ``POST /orders`` and ``GET /state``
(median, p95) while the robot works, the time from the first order to the first spoken
sentence, and orders served per minute. The server runs with ``--hand-over`` (a customer
takes each served item from the counter, as in a store); ``--no-hand-over`` lets the
counter fill up, and then orders fail once it has no free place.

    PYTHONPATH=$PWD .venv/bin/python benchmarks/serve.py [--orders 20] [--clients 4] [--seed 0] [--limit-s S]
                                                       [--no-hand-over] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import httpx
import numpy as np

REPO_ROOT = Path(__file__).resolve().parents[1]
FINAL = ("served", "failed", "cancelled")
SAFETY_NET_S = 3600.0  # default --limit-s: then the orders not finished are reported as unfinished


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def start_server(data_dir: Path, port: int, seed: int, hand_over: bool) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(REPO_ROOT)}
    return subprocess.Popen([sys.executable, "-m", "knowplan.cli", "serve", "grocery", "--port", str(port),
                             "--seed", str(seed), "--data", str(data_dir)] + (["--hand-over"] if hand_over else []),
                            env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def wait_ready(url: str, process: subprocess.Popen) -> dict:
    deadline = time.monotonic() + 600
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise SystemExit(f"the server exited with {process.returncode}")
        try:
            state = httpx.get(url + "/state", timeout=10).json()
            if state["status"] not in ("starting",):
                return state
        except httpx.TransportError:
            pass
        time.sleep(0.2)
    raise SystemExit("the server did not become ready")


class Listener(threading.Thread):
    """Follows the event stream like the page: fetches each announced sentence at once."""

    def __init__(self, url: str):
        super().__init__(daemon=True)
        self.url = url
        self.first_speech: float | None = None
        self.spoken = 0

    def run(self) -> None:
        try:
            self._follow()
        except httpx.HTTPError:  # the server stopped at the end of the run
            pass

    def _follow(self) -> None:
        with httpx.Client(base_url=self.url, timeout=None) as client:
            with client.stream("GET", "/events") as stream:
                for line in stream.iter_lines():
                    if not line.startswith("data: "):
                        continue
                    event = json.loads(line[6:])
                    if event["type"] == "speak" and event.get("audio"):
                        if self.first_speech is None:
                            self.first_speech = time.time()
                        client.get(event["audio"])
                        self.spoken += 1


def client_work(url: str, targets: list[str], done: threading.Event, out: dict, lock: threading.Lock) -> None:
    posts, states, ids = [], [], []
    with httpx.Client(base_url=url, timeout=60) as client:
        for target in targets:
            started = time.perf_counter()
            response = client.post("/orders", json={"item_class": target})
            posts.append(time.perf_counter() - started)
            if response.status_code == 201:
                ids.append(response.json()["id"])
            time.sleep(0.25)
        while not done.is_set():
            started = time.perf_counter()
            client.get("/state")
            states.append(time.perf_counter() - started)
            time.sleep(0.25)
    with lock:
        out["posts"] += posts
        out["states"] += states
        out["ids"] += ids


def run(orders: int, clients: int, seed: int, limit_s: float = SAFETY_NET_S, hand_over: bool = True) -> dict:
    with tempfile.TemporaryDirectory(prefix="knowplan-serve-bench-") as folder:
        port = free_port()
        url = f"http://127.0.0.1:{port}"
        process = start_server(Path(folder), port, seed, hand_over)
        try:
            state = wait_ready(url, process)
            listener = Listener(url)
            listener.start()
            time.sleep(0.5)  # the stream is open before the first order
            classes = [c["name"] for c in state["catalogue"]["classes"]]
            rng = np.random.default_rng(seed)
            targets = [classes[int(k)] for k in rng.integers(0, len(classes), orders)]
            out, lock, done = {"posts": [], "states": [], "ids": []}, threading.Lock(), threading.Event()
            first_post = time.time()
            threads = [threading.Thread(target=client_work, args=(url, targets[k::clients], done, out, lock))
                       for k in range(clients)]
            for thread in threads:
                thread.start()
            deadline = time.monotonic() + limit_s
            while time.monotonic() < deadline:
                time.sleep(1.0)
                rows = httpx.get(url + "/orders", timeout=60).json()
                if len(rows) >= orders and all(r["status"] in FINAL for r in rows):
                    break
            finished = time.time()
            done.set()
            for thread in threads:
                thread.join()
            rows = {r["id"]: r for r in httpx.get(url + "/orders", timeout=60).json()}
        finally:
            process.terminate()
            process.wait(120)
    served = sum(1 for r in rows.values() if r["status"] == "served")
    lost = len([i for i in out["ids"] if i not in rows]) + (orders - len(out["ids"]))
    ms = lambda values, q: round(float(np.percentile(values, q)) * 1000, 1)  # noqa: E731
    return {
        "post_p95_ms": ms(out["posts"], 95), "post_median_ms": ms(out["posts"], 50),
        "state_p95_ms": ms(out["states"], 95), "state_median_ms": ms(out["states"], 50),
        "first_speech_s": round(listener.first_speech - first_post, 2) if listener.first_speech else None,
        "served_per_min": round(served / ((finished - first_post) / 60.0), 2),
        "served": served, "failed": sum(1 for r in rows.values() if r["status"] == "failed"), "lost": lost,
        "unfinished": sum(1 for r in rows.values() if r["status"] not in FINAL),
        "orders": orders, "accepted": len(out["ids"]), "state_requests": len(out["states"]), "sentences_fetched": listener.spoken,
        "wall_s": round(finished - first_post, 1),
        "failures": sorted({r["cause"].split(":")[0] + ": " + r["target"] for r in rows.values() if r["status"] == "failed"}),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--orders", type=int, default=20)
    parser.add_argument("--clients", type=int, default=4)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--limit-s", type=float, default=SAFETY_NET_S,
                        help="stop waiting after this long (a safety net; unfinished orders are counted)")
    parser.add_argument("--no-hand-over", action="store_true",
                        help="customers never take served items (the counter fills up)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    arguments = parser.parse_args()
    figures = run(arguments.orders, arguments.clients, arguments.seed, arguments.limit_s,
                  hand_over=not arguments.no_hand_over)
    if arguments.json:
        print(json.dumps(figures))
        return
    print(f"orders {figures['orders']} from {arguments.clients} clients: served {figures['served']}, "
          f"failed {figures['failed']}, unfinished {figures['unfinished']}, lost {figures['lost']}, "
          f"in {figures['wall_s']} s")
    print(f"POST /orders: median {figures['post_median_ms']} ms, p95 {figures['post_p95_ms']} ms")
    print(f"GET /state while the robot works: median {figures['state_median_ms']} ms, p95 {figures['state_p95_ms']} ms "
          f"({figures['state_requests']} requests)")
    print(f"first spoken sentence {figures['first_speech_s']} s after the first order; "
          f"{figures['served_per_min']} orders served per minute")
    for failure in figures["failures"]:
        print(f"  failed: {failure}")


if __name__ == "__main__":
    main()
