"""Learning with a human in the loop (seed 001, issue 28): Q(lambda) vs CQ(lambda).

Grid (the seed's 11x11 world, ``skills.envs.GridWorldEnv``): episodes until the greedy
policy's return reaches 90 % of the optimal return, for Q(lambda), CQ(lambda) with a good
advisor, CQ(lambda) with a noisy one (a random action 30 % of the time) and the
multi-learner CQ(lambda) (one learner gathering the best Q-values of two Q(lambda) peers),
averaged over ``--seeds`` seeds with a 95 % interval (Student t). A run that never reaches
90 % within ``--episodes`` counts as episodes + 1 (and is counted in ``censored``).
``choices`` measures how advice enters (DESIGN.md, skills/ row): traces cut or kept
through advice, asking from the first episode or only once L_ave has N episodes, for the
good and the noisy advisor.

Shaking (``--shake``, PyBullet): the bag-shaking task (``skills.envs.shake``), Q vs CQ with
the scripted shaking advisor: episodes and simulated seconds until all five cubes are out,
the advice requests, and how often the learned policy empties the container over seeded
trials.

    python benchmarks/learning_advice.py                 # grid table
    python benchmarks/learning_advice.py --json          # one JSON object
    python benchmarks/learning_advice.py --shake --plot curves.png
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from skills import (CQLambda, LearnerParams, QLambda, ScriptedAdvisor, run_episode, train,  # noqa: E402
                    train_shared)
from skills.envs import GridWorldEnv  # noqa: E402

GRID_MAX_STEPS = 1000   # an episode's step limit (a truncated episode is not rewarded)
EVAL_STEPS = 100        # the greedy rollout's limit (the optimal path has 18 steps)
NOISE = 0.3


def interval(values: list[float]) -> tuple[float, float]:
    """Mean and the half-width of its 95 % Student-t interval."""
    mean = statistics.fmean(values)
    if len(values) < 2:
        return mean, float("nan")
    from scipy.stats import t  # scipy comes with scikit-learn
    return mean, float(t.ppf(0.975, len(values) - 1) * statistics.stdev(values) / math.sqrt(len(values)))


def grid_run(kind: str, seed: int, episodes: int, params: LearnerParams, quality: str | None = None):
    env = GridWorldEnv(max_steps=GRID_MAX_STEPS)
    if kind == "multi":
        learners = [CQLambda(121, 4, params, seed=10 * seed)] + [QLambda(121, 4, params, seed=10 * seed + i)
                                                                 for i in (1, 2)]
        return train_shared(learners, [GridWorldEnv(max_steps=GRID_MAX_STEPS) for _ in learners], episodes,
                            seed=seed, eval_steps=EVAL_STEPS)
    if kind == "q":
        return train(QLambda(121, 4, params, seed=seed), env, episodes, seed=seed, eval_steps=EVAL_STEPS)
    advisor = ScriptedAdvisor(quality, env.optimal_actions(), 4, noise=NOISE, seed=seed)
    return train(CQLambda(121, 4, params, seed=seed), env, episodes, advisor=advisor, seed=seed,
                 eval_steps=EVAL_STEPS)


def grid_figures(kind: str, seeds: int, episodes: int, params: LearnerParams, quality: str | None = None) -> dict:
    level = 0.9 * GridWorldEnv().optimal_return(params.gamma)
    runs = [grid_run(kind, seed, episodes, params, quality) for seed in range(seeds)]
    reached = [run.episodes_to(level) for run in runs]
    counts = [r if r is not None else episodes + 1 for r in reached]
    mean, half = interval(counts)
    curve = [statistics.fmean(run.curve[k] for run in runs) for k in range(episodes)]
    figures = {"episodes_to_90": round(mean, 2), "ci95": round(half, 2), "censored": reached.count(None),
               "seeds": seeds, "curve": [round(v, 4) for v in curve]}
    if kind == "cq":
        figures["advice_requests"] = round(statistics.fmean(run.advice_requests for run in runs), 1)
    return figures


def grid_part(seeds: int, episodes: int, *, choices: bool = True) -> dict:
    base = LearnerParams()
    out = {"q": grid_figures("q", seeds, episodes, base),
           "cq": grid_figures("cq", seeds, episodes, base, "optimal"),
           "cq_noisy": grid_figures("cq", seeds, episodes, base, "noisy"),
           "multi": grid_figures("multi", seeds, episodes, base)}
    if choices:
        table = {}
        for traces in ("cut", "keep"):
            for ask in (True, False):
                params = LearnerParams(advice_traces=traces, ask_without_history=ask)
                for quality in ("optimal", "noisy"):
                    figures = grid_figures("cq", seeds, episodes, params, quality)
                    key = f"{quality}/traces={traces}/ask_first={ask}"
                    table[key] = {k: figures[k] for k in ("episodes_to_90", "ci95", "censored", "advice_requests")}
        out["choices"] = table
    return out


def shake_learning(kind: str, env, seed: int, episodes: int, eval_every: int) -> dict:
    """One learner on the shaking task: the first episode after which its greedy policy
    empties the container, and the simulated seconds of learning until then."""
    from skills.shake_params import expert_actions
    params = LearnerParams()
    learner = (CQLambda if kind == "cq" else QLambda)(env.observation_space.n, env.action_space.n, params, seed=seed)
    advisor = ScriptedAdvisor("optimal", expert_actions(), env.action_space.n, seed=seed) if kind == "cq" else None
    curve, sim_s, reached, requests = [], 0.0, None, 0
    for k in range(episodes):
        result = run_episode(learner, env, advisor=advisor, seed=seed * 1000 + k, episode=k)
        requests += result.requests
        sim_s += float(result.info.get("sim_time_s", 0.0))
        curve.append(result.total_reward)
        if reached is None and (k + 1) % eval_every == 0 and greedy_empties(learner, env, seed=seed * 1000 + k):
            reached = {"episodes": k + 1, "sim_s": round(sim_s, 2)}
            break
    return {"reached": reached, "curve": curve, "advice_requests": requests, "learner": learner}


def greedy_empties(learner, env, *, seed: int) -> bool:
    """Whether the learner's greedy policy empties the container (one episode)."""
    state, _ = env.reset(seed=seed)
    for _ in range(env.params.max_moves):
        state, _, terminated, truncated, info = env.step(learner.best_action(int(state)))
        if terminated or truncated:
            return bool(info["success"])
    return False


def shake_part(seeds: int, episodes: int, trials: int, eval_every: int = 1) -> dict:
    from skills.envs.shake import ShakeEnv
    env = ShakeEnv()
    out = {}
    try:
        for kind in ("q", "cq"):
            runs = [shake_learning(kind, env, seed, episodes, eval_every) for seed in range(seeds)]
            counts = [r["reached"]["episodes"] if r["reached"] else episodes + 1 for r in runs]
            mean, half = interval(counts)
            length = max(len(r["curve"]) for r in runs)
            curve = [statistics.fmean(r["curve"][k] if k < len(r["curve"]) else r["curve"][-1] for r in runs)
                     for k in range(length)]
            sim = [r["reached"]["sim_s"] for r in runs if r["reached"]]
            out[kind] = {"episodes_to_empty": round(mean, 2), "ci95": round(half, 2),
                         "censored": sum(r["reached"] is None for r in runs), "seeds": seeds,
                         "sim_s_to_empty": round(statistics.fmean(sim), 2) if sim else None,
                         "advice_requests": round(statistics.fmean(r["advice_requests"] for r in runs), 1),
                         "curve": [round(v, 3) for v in curve]}
            if kind == "cq":
                learner = runs[0]["learner"]
        emptied, times = 0, []
        for trial in range(trials):                     # the learned CQ policy on unseen seeds
            state, _ = env.reset(seed=10_000 + trial)
            for _ in range(env.params.max_moves):
                state, _, terminated, truncated, info = env.step(learner.best_action(int(state)))
                if terminated or truncated:
                    break
            if info["success"]:
                emptied += 1
                times.append(info["sim_time_s"])
        out["trials"] = trials
        out["empty_rate"] = emptied / trials
        out["time_to_empty_s"] = round(statistics.fmean(times), 3) if times else None
    finally:
        env.close()
    return out


def engine_trials(trials: int, scene: str = "tabletop_shake") -> dict:
    """``(emptied bag_1)`` through the Engine (plan, ShakeOut with the policy file beside the
    scene) on ``trials`` seeds: how often it succeeds, and the skill's simulated seconds."""
    from knowplan.engine import Engine
    done, seconds, failed = 0, [], {}
    for seed in range(trials):
        with Engine(scene, seed=seed) as engine:
            engine.post_goal("(emptied bag_1)")
            report = engine.run()
            motions = [m for a in report.actions for m in a.motions if m.get("kind") == "skill"]
        done += int(report.success)
        if not report.success:
            failed[seed] = [a.message for a in report.actions] or [report.message]
        seconds += [m["time_s"] for m in motions if m["status"] == "SUCCEEDED"]
    return {"trials": trials, "success_rate": done / trials, "failed": failed,
            "shake_outs": sum(1 for _ in seconds), "skill_sim_s": round(statistics.fmean(seconds), 3) if seconds else None}


def print_shake(out: dict) -> None:
    print(f"shaking (PyBullet), {out['q']['seeds']} seeds: episodes until the greedy policy empties the container")
    for name in ("q", "cq"):
        f = out[name]
        print(f"  {name:3s} {f['episodes_to_empty']:6.2f} +- {f['ci95']:.2f} (not reached: {f['censored']}), "
              f"simulated s of learning {f['sim_s_to_empty']}, advice requests {f['advice_requests']}")
    print(f"  learned CQ policy: emptied {out['empty_rate']:.2f} of {out['trials']} seeded trials "
          f"(target >= 0.95), {out['time_to_empty_s']} simulated s to empty")


def print_grid(out: dict) -> None:
    print(f"grid 11x11, {out['q']['seeds']} seeds: episodes until 90 % of the optimal return (95 % interval)")
    for name in ("q", "cq", "cq_noisy", "multi"):
        f = out[name]
        extra = f", advice requests {f['advice_requests']}" if "advice_requests" in f else ""
        print(f"  {name:9s} {f['episodes_to_90']:7.2f} +- {f['ci95']:.2f}  (not reached: {f['censored']}){extra}")
    ratio = out["cq"]["episodes_to_90"] / out["q"]["episodes_to_90"]
    print(f"  CQ / Q = {ratio:.3f} (target <= 0.5: {'met' if ratio <= 0.5 else 'NOT met'})")
    for key, f in out.get("choices", {}).items():
        print(f"  {key:38s} {f['episodes_to_90']:7.2f} +- {f['ci95']:.2f}  requests {f['advice_requests']}"
              f"  (not reached: {f['censored']})")


def plot(out: dict, path: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    panels = [("grid", {k: out[k]["curve"] for k in ("q", "cq", "cq_noisy", "multi") if k in out})] if "q" in out else []
    if "shake" in out:
        panels.append(("shaking", {k: out["shake"][k]["curve"] for k in ("q", "cq")}))
    figure, axes = plt.subplots(1, len(panels), figsize=(6 * len(panels), 4), squeeze=False)
    for axis, (title, curves) in zip(axes[0], panels):
        for name, curve in curves.items():
            axis.plot(range(1, len(curve) + 1), curve, label=name)
        axis.set_title(title)
        axis.set_xlabel("episode")
        axis.set_ylabel("greedy return" if title == "grid" else "return")
        axis.legend()
    figure.tight_layout()
    figure.savefig(path)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20, help="grid seeds (0: skip the grid)")
    parser.add_argument("--episodes", type=int, default=150)
    parser.add_argument("--no-choices", action="store_true", help="skip the how-advice-enters table")
    parser.add_argument("--shake", action="store_true", help="also the PyBullet shaking part")
    parser.add_argument("--shake-seeds", type=int, default=3)
    parser.add_argument("--shake-episodes", type=int, default=20)
    parser.add_argument("--trials", type=int, default=20, help="seeded trials of the learned shaking policy")
    parser.add_argument("--engine-trials", type=int, default=0,
                        help="also (emptied bag_1) through the Engine on this many seeds (uses the policy file)")
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--plot", metavar="PNG")
    args = parser.parse_args(argv)
    out = grid_part(args.seeds, args.episodes, choices=not args.no_choices) if args.seeds > 0 else {}
    if args.shake:
        out["shake"] = shake_part(args.shake_seeds, args.shake_episodes, args.trials)
    if args.engine_trials:
        out.setdefault("shake", {})["engine"] = engine_trials(args.engine_trials)
    if args.json:
        print(json.dumps(out))
    else:
        if "q" in out:
            print_grid(out)
        if "q" in out.get("shake", {}):
            print_shake(out["shake"])
        if "engine" in out.get("shake", {}):
            e = out["shake"]["engine"]
            print(f"engine: (emptied bag_1) achieved in {e['success_rate']:.2f} of {e['trials']} seeds, "
                  f"the skill {e['skill_sim_s']} simulated s")
    if args.plot:
        plot(out, args.plot)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
