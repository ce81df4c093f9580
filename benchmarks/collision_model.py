"""Validity-check cost of the sphere model against the exact PyBullet checker.

grocery.yaml, the mobile Panda parked in front of display_1 (as benchmarks/arm_motion.py parks
it), the whole scene as obstacles. Configurations: half uniform in the joint limits, half
around side pregrasps of the display's front items (seeded). Printed per model: the median
and mean microseconds of one ``is_valid`` call (the sphere model's includes its PyBullet
fallbacks; the calls of both models interleaved, so both see the same machine load), the
sphere test alone per call (``alarm_count``: one compiled call, as ``is_valid`` makes it) and
per configuration when given 10, 30, 100 or all samples at once (``alarms``), the mean
CPU time of each call (the thread's own: a loaded machine's waits for a core left out), the
false-alarm rate (spheres say "may collide", PyBullet says free) and how many colliding
configurations the spheres missed (must be 0).

    python benchmarks/collision_model.py [--samples 10000] [--calls 2000] [--json]
"""

from __future__ import annotations

import argparse
import functools
import json
import statistics
import time

import numpy as np

from evaluation.motion.world import World, front_items, ready_in_front, side_grasp
from motion import CollisionChecker, InverseKinematics
from motion.spheres.checker import SphereChecker


def samples(world: World, exact: CollisionChecker, count: int, seed: int = 13) -> np.ndarray:
    robot = world.robot
    lower, upper = robot.arm_limits()
    rng = np.random.default_rng(seed)
    ik = InverseKinematics(robot.client, robot.body, robot.arm_joints, robot.ee_link, (lower, upper),
                           ready_q=robot.ready_configuration)
    anchors = []
    with exact.preserved_state():
        for item in front_items(world.scene):
            pre, grasp = side_grasp(world.scene, item, world.true_pose(item.id))
            for pose in (pre, grasp):
                q = ik.solve(pose, seeds=[robot.ready_configuration, *rng.uniform(lower, upper, (6, len(lower)))])
                if q is not None:
                    anchors.append(q)
    uniform = rng.uniform(lower, upper, (count // 2, len(lower)))
    near = np.asarray(anchors)[rng.integers(len(anchors), size=count - len(uniform))]
    return np.vstack([uniform, np.clip(near + rng.normal(0.0, 0.25, near.shape), lower, upper)])


def per_call_us(checks, configurations) -> list[list[float]]:
    """Microseconds of each call of each check, interleaved per configuration (the same load for all)."""
    times = [[] for _ in checks]
    for q in configurations:
        for check, out in zip(checks, times):
            began = time.perf_counter()
            check(q)
            out.append((time.perf_counter() - began) * 1e6)
    return times


def cpu_us(check, configurations) -> float:
    """Mean CPU microseconds (this thread's, so not the time waited for a core on a loaded
    machine) of ``check`` per configuration."""
    began = time.thread_time()
    for q in configurations:
        check(q)
    return (time.thread_time() - began) / len(configurations) * 1e6


def chunked_us(spheres, configurations, size: int) -> float:
    """Microseconds per configuration of the vectorised sphere test on chunks of ``size``
    (a motion of OMPL's is ~10-60 states)."""
    chunks = [configurations[k:k + size] for k in range(0, len(configurations) - size + 1, size)]
    began = time.perf_counter()
    for chunk in chunks:
        spheres.alarms(chunk)
    return (time.perf_counter() - began) / (len(chunks) * size) * 1e6


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=10_000)
    parser.add_argument("--calls", type=int, default=2000, help="timed is_valid calls per model")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    world = World()
    try:
        robot = world.robot
        ready_in_front(world)
        exact = CollisionChecker(robot.client, robot.body, robot.arm_joints, obstacles=list(world.bodies.values()))
        began = time.perf_counter()
        spheres = SphereChecker(exact)
        setup_s = time.perf_counter() - began
        qs = samples(world, exact, args.samples)
        with exact.preserved_state():  # the compiled code of each entry point: loaded from numba's cache (or compiled)
            spheres.spheres_collide(qs[:10]), spheres.alarm_count(qs[0]), spheres.is_valid(qs[0])
        began = time.perf_counter()
        alarm = spheres.spheres_collide(qs)
        batch_us = (time.perf_counter() - began) / len(qs) * 1e6
        with exact.preserved_state():
            collides = np.array([not exact.is_valid(q) for q in qs])
            timed = qs[: args.calls]
            fallbacks = spheres.fallbacks
            first_alarm = functools.partial(spheres.alarm_count, first_only=True)  # as is_valid asks it
            exact_us, sphere_us, alarm_us, first_us = per_call_us(
                [exact.is_valid, spheres.is_valid, spheres.alarm_count, first_alarm], timed)
            fallback_share = (spheres.fallbacks - fallbacks) / len(timed)
            chunk_us = {size: chunked_us(spheres, qs, size) for size in (10, 30, 100)}
            cpu = {name: cpu_us(check, timed) for name, check in
                   (("exact", exact.is_valid), ("spheres", spheres.is_valid), ("sphere_test", spheres.alarm_count),
                    ("sphere_test_first_alarm", first_alarm))}
    finally:
        world.close()
    free = ~collides
    result = {
        "samples": len(qs),
        "colliding": float(collides.mean()),
        "missed": int((collides & ~alarm).sum()),
        "false_alarm_rate": float((alarm & free).sum() / max(1, free.sum())),
        "exact_median_us": statistics.median(exact_us),
        "exact_mean_us": statistics.fmean(exact_us),
        "spheres_median_us": statistics.median(sphere_us),
        "spheres_mean_us": statistics.fmean(sphere_us),
        "spheres_fallback_share": fallback_share,
        "sphere_test_median_us": statistics.median(alarm_us),
        "sphere_test_mean_us": statistics.fmean(alarm_us),
        "sphere_test_first_alarm_median_us": statistics.median(first_us),
        "spheres_chunk_us_per_config": chunk_us,
        "cpu_mean_us": cpu,
        "spheres_batch_us_per_config": batch_us,
        "spheres_setup_s": setup_s,
        "spheres": int(sum(len(e["spheres"]) for e in spheres.data["links"].values())),
    }
    if args.json:
        print(json.dumps(result))
        return 0
    print(f"{result['samples']} configurations ({result['colliding']:.1%} colliding), {args.calls} timed calls each")
    print(f"exact   is_valid: median {result['exact_median_us']:.1f} us, mean {result['exact_mean_us']:.1f} us")
    print(f"spheres is_valid: median {result['spheres_median_us']:.1f} us, mean {result['spheres_mean_us']:.1f} us "
          f"({result['spheres_fallback_share']:.1%} asked PyBullet)")
    print(f"sphere test alone (no PyBullet): median {result['sphere_test_median_us']:.1f} us per call "
          f"({result['sphere_test_first_alarm_median_us']:.1f} us stopping at the first alarm); "
          + ", ".join(f"{size} at once {us:.1f} us" for size, us in chunk_us.items()) + " per configuration")
    print("mean CPU time per call: " + ", ".join(f"{name} {us:.1f} us" for name, us in cpu.items()))
    print(f"spheres vectorised over all samples: {result['spheres_batch_us_per_config']:.2f} us per configuration")
    print(f"false alarms {result['false_alarm_rate']:.1%} of free configurations; missed collisions {result['missed']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
