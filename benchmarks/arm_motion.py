"""Side-by-side arm motion benchmark on grocery.yaml (the paper's footnote 4).

The mobile Panda stands parked in front of the scene's display shelf. Three query sets
(``evaluation/motion/queries.py``): *front* (ready -> pregrasp -> grasp of each front-row
item), *deep* (the same for each back-row item, its front item taken away) and *cross*
(pregrasp -> pregrasp between boards). Start and goal configurations are solved once
(seeded) and given to every planner: each registered knowplan planner (``planner_names()``,
through ``ArmMotionPlanner``) and the peer, pybullet-planning's ``plan_joint_motion``
(birrt + smoothing, ``evaluation/motion/peer.py``) on the same PyBullet bodies, obstacles
and seeds. Every returned path, of every planner, is re-checked by one judge
(``evaluation/motion/judge.py``: 0.005 rad steps, whole body and self-collision pairs,
``getClosestPoints`` at distance 0).

Limits: our planners stop on a budget of validity checks per planner call
(``--max-checks``); the peer's only limit is wall-clock seconds per call
(``--peer-max-time-s``, pybullet-planning's ``max_time``), the only wall-clock limit here.

Per planner and query set: ``success_claimed`` (every segment returned a path),
``success_validated`` (and the judge passed every one), ``median_s`` / ``p95_s`` (planning
seconds of a query, all segments, failures included), ``path_rad`` (median joint-space
length of the validated queries' paths), ``checks_per_s`` (validity checks per planning
second; the peer's counted by wrapping its collision function); besides them
``path_ratio_to_peer`` (median of our length over the peer's, on the query seeds both got
validated), check counts and the ``not_validated`` queries.

By default each of our queries first checks the straight joint-space segment
(``try_direct``); ``--no-direct`` sends every query through OMPL, as MoveIt would.
``--collision-model spheres`` makes OMPL's validity checks through the sphere model
(certification stays exact). Without the ``peers`` extra installed the peer's rows are left
out and the output says so.

    python benchmarks/arm_motion.py [--reps 3] [--json] [--plot FILE] [--no-direct] [--max-checks N]
        [--collision-model spheres|exact] [--planners RRTConnect,PRM] [--sets front,deep,cross]
        [--cross N] [--peer-max-time-s S] [--no-peer]

(Not named ``motion.py``: a script's own folder comes first on ``sys.path``, so that name
would hide the ``motion`` package from every script in ``benchmarks/``.)
"""

from __future__ import annotations

import argparse
import json
import sys


from evaluation.motion.judge import PathJudge, path_length_rad
from evaluation.motion.outcomes import Outcome, path_ratio, query_seed, summary
from evaluation.motion.peer import DEFAULT_PEER_MAX_TIME_S, PEER_NAME, PeerPlanner, peer_status, peer_version
from evaluation.motion.queries import QUERY_SETS, build_queries
from evaluation.motion.world import World, display_shelf, front_items, ready_in_front
from motion import DEFAULT_MAX_CHECKS, ArmMotionPlanner, CollisionChecker, planner_names
from motion.arm.planner import COLLISION_MODELS, DEFAULT_COLLISION_MODEL


def run_query(plan_segment, query, rep: int, judge: PathJudge) -> Outcome:
    """Plan ``query``'s segments in turn (stop at the first without a path), judge each path."""
    seconds, checks, length, claimed, validated = 0.0, 0, 0.0, True, True
    seed = query_seed(query.name, rep)
    for segment in query.segments:
        path, spent_s, spent_checks = plan_segment(segment, seed)
        seconds, checks = seconds + spent_s, checks + spent_checks
        if path is None:
            claimed = validated = False
            break
        length += path_length_rad(path)
        validated = validated and judge.valid(path, segment.obstacles, start=segment.start, goal=segment.goal)
    return Outcome(f"{query.name} #{rep}", claimed, validated, seconds, checks, length)


class OurPlanner:
    """One registered planner through ``ArmMotionPlanner``, one ``CollisionChecker`` per obstacle set."""

    def __init__(self, robot, name: str, *, direct: bool, max_checks: int, collision_model: str):
        self.robot, self.name = robot, name
        self.options = dict(planner=name, try_direct=direct, max_checks=max_checks, collision_model=collision_model)
        self._checkers: dict[tuple[int, ...], CollisionChecker] = {}

    def _checker(self, obstacles):
        if obstacles not in self._checkers:
            robot = self.robot
            checker = CollisionChecker(robot.client, robot.body, robot.arm_joints, obstacles=list(obstacles))
            self._checkers[obstacles] = checker
        return self._checkers[obstacles]

    def __call__(self, segment, seed: int):
        result = ArmMotionPlanner(self._checker(segment.obstacles), seed=seed, **self.options).plan(
            segment.start, segment.goal)
        return (result.path if result.solved else None), result.planning_time_s, result.validity_checks


def peer_segment_planner(peer: PeerPlanner):
    def plan(segment, seed: int):
        result = peer.plan(segment.start, segment.goal, segment.obstacles, seed)
        return result.path, result.planning_time_s, result.validity_checks
    return plan


def run_all(planners: dict, queries: dict, reps: int, judge: PathJudge, progress) -> tuple[dict, dict]:
    """{planner: {set: summary}} (with ``path_ratio_to_peer`` when the peer ran) and the raw times (for --plot)."""
    outcomes = {}
    for label, plan_segment in planners.items():
        for kind, kind_queries in queries.items():
            outcomes[(label, kind)] = []
            for query in kind_queries:
                for rep in range(reps):
                    outcomes[(label, kind)].append(run_query(plan_segment, query, rep, judge))
                    progress.update(1)
    results = {label: {} for label in planners}
    for (label, kind), done in outcomes.items():
        results[label][kind] = summary(done)
        if PEER_NAME in planners and label != PEER_NAME:
            results[label][kind]["path_ratio_to_peer"] = path_ratio(done, outcomes[(PEER_NAME, kind)])
    return results, {key: [o.seconds for o in done] for key, done in outcomes.items()}


def plot(times: dict, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = [key for key, values in times.items() if values]
    figure, axis = plt.subplots(figsize=(max(6, 1.2 * len(keys)), 4))
    axis.boxplot([times[key] for key in keys])
    axis.set_xticks(range(1, len(keys) + 1), [f"{label}\n{kind}" for label, kind in keys], fontsize=7)
    axis.set_yscale("log")
    axis.set_ylabel("planning time of a query (s)")
    axis.set_title("grocery.yaml: front, deep and cross queries")
    figure.tight_layout()
    figure.savefig(path)


def _names(text: str | None, known: list[str], what: str) -> list[str]:
    if text is None:
        return list(known)
    names = [n.strip() for n in text.split(",") if n.strip()]
    unknown = [n for n in names if n not in known]
    if unknown or not names:
        raise SystemExit(f"--{what}: unknown {', '.join(unknown) or 'empty list'}; known: {', '.join(known)}")
    return names


def arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reps", type=int, default=3, help="seeds per query (default 3)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--plot", metavar="FILE", help="save a box plot of the planning times")
    parser.add_argument("--no-direct", action="store_true",
                        help="skip the straight-segment check: every query goes through the OMPL planner")
    parser.add_argument("--max-checks", type=int, default=DEFAULT_MAX_CHECKS,
                        help=f"validity-check budget of each of our planner calls (default {DEFAULT_MAX_CHECKS})")
    parser.add_argument("--collision-model", choices=COLLISION_MODELS, default=DEFAULT_COLLISION_MODEL,
                        help=f"validity checks while planning (default {DEFAULT_COLLISION_MODEL}); certification is exact")
    parser.add_argument("--planners", help="comma-separated knowplan planners (default: every registered one)")
    parser.add_argument("--sets", help=f"comma-separated query sets (default: {','.join(QUERY_SETS)})")
    parser.add_argument("--cross", type=int, default=None, help="cross queries (default: as many as front items)")
    parser.add_argument("--peer-max-time-s", type=float, default=DEFAULT_PEER_MAX_TIME_S,
                        help=f"the peer's wall-clock limit per call, seconds (default {DEFAULT_PEER_MAX_TIME_S})")
    parser.add_argument("--no-peer", action="store_true", help=f"leave out {PEER_NAME}")
    return parser.parse_args(argv)


def main(argv=None) -> int:
    args = arguments(argv)
    names = _names(args.planners, planner_names(), "planners")
    sets = _names(args.sets, list(QUERY_SETS), "sets")
    peer_note = "left out (--no-peer)" if args.no_peer else peer_status()
    from tqdm import tqdm

    world = World()
    try:
        robot = world.robot
        ready = ready_in_front(world)
        cross = args.cross if args.cross is not None else len(front_items(world.scene))
        queries, missing = build_queries(world, ready, cross_count=cross)
        queries = {kind: queries[kind] for kind in sets}
        judge = PathJudge(robot.client, robot.body, robot.arm_joints)
        planners = {name: OurPlanner(robot, name, direct=not args.no_direct, max_checks=args.max_checks,
                                     collision_model=args.collision_model) for name in names}
        if peer_note is None:
            peer = PeerPlanner(robot, judge.self_pairs, max_time_s=args.peer_max_time_s)
            planners[PEER_NAME] = peer_segment_planner(peer)
        total = len(planners) * sum(len(q) for q in queries.values()) * args.reps
        with tqdm(total=total, file=sys.stderr, desc="motion") as progress:
            results, times = run_all(planners, queries, args.reps, judge, progress)
    finally:
        world.close()
    if args.plot:
        plot(times, args.plot)
    report = {
        "results": results,
        "peer": f"{PEER_NAME} {peer_version()}" if peer_note is None else peer_note,
        "queries": {kind: len(q) for kind, q in queries.items()}, "reps": args.reps,
        "no_ik": {kind: missing[kind] for kind in sets if missing[kind]},
        "limits": {"max_checks_per_call": args.max_checks, "peer_max_time_s_per_call": args.peer_max_time_s},
        "shelf": display_shelf(world.scene).id, "collision_model": args.collision_model,
        "try_direct": not args.no_direct, "judge_step_rad": judge.step_rad,
    }
    if args.json:
        print(json.dumps(report))
        return 0
    print_table(report)
    return 0


def _cell(value, fmt: str) -> str:
    return "-" if value is None else format(value, fmt)


def print_table(report: dict) -> None:
    print(f"grocery.yaml, base parked at {report['shelf']}; queries {report['queries']} x {report['reps']} seeds; "
          f"ours stop after {report['limits']['max_checks_per_call']} validity checks per call, the peer after "
          f"{report['limits']['peer_max_time_s_per_call']} s (wall clock)")
    print(f"peer: {report['peer']}")
    for kind, items in report["no_ik"].items():
        print(f"{kind}: no collision-free IK for {', '.join(items)}")
    print(f"{'planner':20s} {'set':6s} {'validated':>9s} {'claimed':>8s} {'median s':>9s} {'p95 s':>8s} "
          f"{'path rad':>8s} {'/ peer':>6s} {'checks/s':>9s} {'med checks':>10s}")
    for label, by_set in report["results"].items():
        for kind, r in by_set.items():
            print(f"{label:20s} {kind:6s} {_cell(r['success_validated'], '.3f'):>9s} {_cell(r['success_claimed'], '.3f'):>8s} "
                  f"{_cell(r['median_s'], '.4f'):>9s} {_cell(r['p95_s'], '.3f'):>8s} {_cell(r['path_rad'], '.2f'):>8s} "
                  f"{_cell(r.get('path_ratio_to_peer'), '.2f'):>6s} "
                  f"{_cell(r['checks_per_s'], '.0f'):>9s} {_cell(r.get('median_checks'), '.0f'):>10s}")
    for label, by_set in report["results"].items():
        for kind, r in by_set.items():
            if r.get("not_validated"):
                print(f"{label} {kind} not validated: {', '.join(r['not_validated'])}")


if __name__ == "__main__":
    raise SystemExit(main())
