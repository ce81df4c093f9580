"""``knowplan learn-skill``: learn a skill with a human in the loop (seed 001).

    knowplan learn-skill shake SCENE [--advisor scripted|console|web|none] [--port 8010] [--quality optimal|noisy|wrong|silent]
                                     [--episodes N] [--seed S] [--container ITEM] [--out FILE] [--plot curve.png]
    knowplan learn-skill grid [--learners 3] [--advisor ...] [--episodes N] [--plot curve.png]

``shake`` learns the bag-shaking policy in PyBullet (``skills.envs.shake``) with CQ(lambda)
(Q(lambda) with ``--advisor none``) and saves it next to the scene
(``SCENE.shake.policy.json``), where the Engine finds it: the tabletop domain's ShakeOut
then runs it. ``grid`` learns the seed's 11x11 grid; ``--learners K`` > 1 is the
multi-learner CQ(lambda), one learner gathering its K - 1 peers' best values. Prints one
line per episode (mode, return, advice asked and unanswered) and a summary; exit 0 when the
learned policy reaches the goal, 1 when it does not.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from core.errors import OptionError, SkillError, shown

ADVISORS = ("scripted", "console", "web", "none")


def add_learn_skill_parser(commands: Any) -> argparse.ArgumentParser:
    learn = commands.add_parser("learn-skill", help="learn a skill with Q(lambda) / CQ(lambda) and human advice")
    learn.add_argument("task", choices=["shake", "grid"], help="shake: the bag-shaking skill; grid: the 11x11 grid")
    learn.add_argument("scene", nargs="?", help="shake: the scene (a tabletop with the container item)")
    learn.add_argument("--advisor", default="scripted", help=f"one of {', '.join(ADVISORS)} (none: Q(lambda))")
    learn.add_argument("--quality", default="optimal", help="the scripted advisor: optimal, noisy, wrong or silent")
    learn.add_argument("--advice-limit-s", default="60", help="seconds a console or web advisor has to answer")
    learn.add_argument("--port", default="8010", help="web: the advice page's port on 127.0.0.1")
    learn.add_argument("--episodes", default="20", help="learning episodes (an integer >= 1)")
    learn.add_argument("--learners", default="1", help="grid: learners sharing knowledge (>= 1)")
    learn.add_argument("--seed", default="0", help="an integer in 0..2**32-1")
    learn.add_argument("--params", type=Path, help="a YAML file of LearnerParams overrides")
    learn.add_argument("--container", help="shake: the scene item that is the container (default: the only item)")
    learn.add_argument("--out", type=Path, help="shake: where to write the policy (default: next to the scene)")
    learn.add_argument("--plot", type=Path, help="draw the learning curve into this PNG")
    learn.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)
    learn.set_defaults(handler=run_learn_skill)
    return learn


def _count(text: str, name: str) -> int:
    if not str(text).isdigit() or int(text) < 1:
        raise OptionError(f"{name}: expected an integer >= 1, got {shown(text)}")
    return int(text)


def _advisor(arguments, expert, state_names, action_names):
    from skills import ConsoleAdvisor, LimitedAdvisor, ScriptedAdvisor
    if arguments.advisor not in ADVISORS:
        raise OptionError(f"--advisor: expected one of {', '.join(ADVISORS)}, got {shown(arguments.advisor)}")
    if arguments.advisor == "none":
        return None
    if arguments.advisor in ("console", "web"):
        try:
            limit = float(arguments.advice_limit_s)
        except ValueError:
            raise OptionError(f"--advice-limit-s: expected a number of seconds, got {shown(arguments.advice_limit_s)}") from None
        if not limit > 0:
            raise OptionError(f"--advice-limit-s: expected a positive number of seconds, got {shown(arguments.advice_limit_s)}")
        if arguments.advisor == "web":
            return _web_advisor(arguments, state_names, action_names, limit)
        return LimitedAdvisor(ConsoleAdvisor(state_names, action_names), limit)
    return ScriptedAdvisor(arguments.quality, expert, len(action_names), seed=arguments.seed_value)


def _web_advisor(arguments, state_names, action_names, limit: float):
    from knowplan.web.advice import AdviceServer, WebAdvisor
    if not str(arguments.port).isdigit() or not 0 < int(arguments.port) < 65536:
        raise OptionError(f"--port: expected a port in 1..65535, got {shown(arguments.port)}")
    advisor = WebAdvisor(state_names, action_names, limit_s=limit)
    arguments.advice_server = AdviceServer(advisor, port=int(arguments.port))
    arguments.advice_server.start()
    arguments.advice_server.wait_started()
    print(f"advice page: {arguments.advice_server.url} (a question expires after {limit:g} s)", flush=True)
    return advisor


def _learner(arguments, n_states: int, n_actions: int, advised: bool, seed: int):
    from skills import CQLambda, LearnerParams, QLambda
    params = LearnerParams.from_yaml(arguments.params) if arguments.params else LearnerParams()
    return (CQLambda if advised else QLambda)(n_states, n_actions, params, seed=seed)


def _print_episode(result, total: int) -> None:
    advice = f", asked {result.requests}, advised {result.advised}" if result.requests else ""
    silent = f", unanswered {result.unanswered} (stayed autonomous)" if result.unanswered else ""
    print(f"episode {result.episode + 1:3d}/{total}: {result.mode:15s} return {result.total_reward:8.3f}"
          f" {'rewarded' if result.rewarded else 'not rewarded'}{advice}{silent}", flush=True)


def _plot(curve, path: Path, title: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, axis = plt.subplots(figsize=(6, 4))
    axis.plot(range(1, len(curve) + 1), curve)
    axis.set_xlabel("episode")
    axis.set_ylabel("return")
    axis.set_title(title)
    figure.tight_layout()
    try:
        figure.savefig(path)
    except OSError as failure:
        raise OptionError(f"--plot: cannot write {path}: {failure.strerror or failure}") from None
    print(f"curve: {path}")


def run_learn_skill(arguments) -> int:
    from knowplan.cli.arguments import seed_argument
    arguments.seed_value = seed_argument(arguments.seed)
    episodes = _count(arguments.episodes, "--episodes")
    arguments.advice_server = None
    try:
        if arguments.task == "grid":
            return _learn_grid(arguments, episodes, _count(arguments.learners, "--learners"))
        if not arguments.scene:
            raise OptionError("learn-skill shake: expected a SCENE (e.g. tabletop_shake)")
        return _learn_shake(arguments, episodes)
    finally:
        if arguments.advice_server is not None:
            arguments.advice_server.stop()


def _learn_grid(arguments, episodes: int, learners: int) -> int:
    from skills import QLambda, run_episode, train_shared
    from skills.envs import GridWorldEnv
    from skills.envs.grid import ACTION_NAMES
    env = GridWorldEnv(max_steps=1000)
    advisor = _advisor(arguments, env.optimal_actions(), [str(s) for s in range(121)], ACTION_NAMES)
    seed = arguments.seed_value
    lead = _learner(arguments, 121, 4, advisor is not None, seed)
    if learners > 1:
        peers = [QLambda(121, 4, lead.params, seed=seed + i) for i in range(1, learners)]
        run = train_shared([lead, *peers], [env] + [GridWorldEnv(max_steps=1000) for _ in peers], episodes,
                           seed=seed, advisor=advisor, eval_steps=100)
        results = run.results
    else:
        results = [run_episode(lead, env, advisor=advisor, seed=seed + k, episode=k) for k in range(episodes)]
    for result in results:
        _print_episode(result, episodes)
    from skills import greedy_return
    value, best = greedy_return(lead, env, max_steps=100), env.optimal_return(lead.params.gamma)
    print(f"learned: greedy return {value:.3f} of the optimal {best:.3f}; advice requests "
          f"{sum(r.requests for r in results)}, unanswered {sum(r.unanswered for r in results)}")
    if arguments.plot:
        _plot([r.total_reward for r in results], arguments.plot, f"grid, {learners} learner(s)")
    return 0 if value >= 0.9 * best else 1


def _container(arguments, scene) -> str:
    ids = [item.id for item in scene.items]
    if arguments.container:
        if arguments.container not in ids:
            raise SkillError(f"--container: {shown(arguments.container)} is not an item of {scene.name}; "
                             f"items: {', '.join(ids) or 'none'}")
        return arguments.container
    if len(ids) != 1:
        raise SkillError(f"{scene.name}: expected one item (the container) or --container ITEM; "
                         f"items: {', '.join(ids) or 'none'}")
    return ids[0]


def _learn_shake(arguments, episodes: int) -> int:
    from dataclasses import asdict

    from knowplan.skills_wiring import scene_file
    from sim import load_scene
    from skills import run_episode
    from skills.envs.shake import ShakeEnv
    from skills.policy import policy_from_learner, policy_path, save_policy
    from skills.shake_params import STATE_NAMES, describe_action, expert_actions

    scene = load_scene(arguments.scene)
    container = _container(arguments, scene)
    names = [describe_action(a) for a in range(2 * len(STATE_NAMES))]
    advisor = _advisor(arguments, expert_actions(), STATE_NAMES, names)
    env = ShakeEnv(arguments.scene, container=container)
    try:
        learner = _learner(arguments, len(STATE_NAMES), len(names), advisor is not None, arguments.seed_value)
        results = []
        for k in range(episodes):
            if hasattr(advisor, "show_policy"):
                advisor.show_policy(learner.policy())       # the advice page shows what the robot would do
            results.append(run_episode(learner, env, advisor=advisor, seed=arguments.seed_value + k, episode=k))
            _print_episode(results[-1], episodes)
        state, _ = env.reset(seed=arguments.seed_value + episodes)
        info = {"success": False}
        for _ in range(env.params.max_moves):
            state, _, terminated, truncated, info = env.step(learner.best_action(int(state)))
            if terminated or truncated:
                break
        task = {"container": container, **asdict(env.params)}
    finally:
        env.close()
    path = arguments.out or policy_path(scene_file(arguments.scene, scene), "shake")
    save_policy(policy_from_learner(learner, skill="shake", scene=scene.name, states=STATE_NAMES, action_names=names,
                                    task=task, episodes=episodes), path)
    print(f"learned: the greedy policy {'empties' if info['success'] else 'does NOT empty'} {container} "
          f"({info.get('cubes_out', 0)} of {env.params.cubes} out in {info.get('sim_time_s', 0.0):.2f} s simulated); "
          f"advice requests {sum(r.requests for r in results)}, unanswered {sum(r.unanswered for r in results)}; "
          f"policy: {path}")
    if arguments.plot:
        _plot([r.total_reward for r in results], arguments.plot, f"shaking {container} in {scene.name}")
    return 0 if info["success"] else 1
