"""``knowplan say SCENE "please give me a hamburger"``: a spoken command, served.

Prints what the command became, step by step (classification, the task path and test
actions the Test Action Bank retrieved, the grounded candidates, each test action shown to
the simulated user and the user's answer), then the run's summary. Exit 0 when the command's
goal was achieved, 1 when it was not (or never became a goal: status UNRESOLVED).
"""

from __future__ import annotations

import argparse
from typing import Any, Callable


def add_say_parser(commands: Any, add_run_options: Callable, engine_of: Callable) -> argparse.ArgumentParser:
    say = commands.add_parser("say", help='serve a spoken command, e.g. "please bring me a coffee can"')
    say.add_argument("scene")
    say.add_argument("text", help="the command, in English")
    say.add_argument("--wants", help="a simulated user who wants this item class or instance answers the robot's "
                                     "test actions when the command is ambiguous")
    say.add_argument("--user-seed", default="0", help="seed of the simulated user's answers")
    say.add_argument("--answer", action="append", default=[], metavar="TEXT",
                     help="the answer to the robot's question when it asks back (repeat for a re-ask)")
    say.add_argument("--answer-style", choices=("name", "ordinal", "colour", "mixed"), default="name",
                     help="how the --wants user names what it wants when asked (default: name)")
    say.add_argument("--test-actions", action="store_true",
                     help="with --wants: resolve an ambiguous command by test actions shown to the user "
                          "(the thesis's chapter 5) instead of asking back")
    say.add_argument("--db", help="the Test Action Bank database, a file or SQLAlchemy URL (default: as `knowplan tab`)")
    add_run_options(say)
    say.set_defaults(handler=lambda arguments: _run_say(arguments, engine_of))
    return say


def _run_say(arguments, engine_of: Callable) -> int:
    from knowplan.cli.arguments import seed_argument
    from knowplan.tab_database import open_default_bank
    from tab.simulated_user import SimulatedUser

    from tab.dialogue import GivenAnswers, ScriptedUser

    bank = open_default_bank(arguments.db)
    seed = seed_argument(arguments.user_seed, "--user-seed")
    user = None
    with engine_of(arguments, arguments.scene) as engine:
        if arguments.answer:
            user = GivenAnswers(arguments.answer)
        elif arguments.wants and arguments.test_actions:
            user = SimulatedUser(arguments.wants, seed=seed)
        elif arguments.wants:
            user = ScriptedUser(arguments.wants, seed=seed, style=arguments.answer_style,
                                classes_of=engine.kb.ontology.ancestors)
        # the steps print as they happen, between the engine's progress lines of the actions
        result = engine.command(arguments.text, user=user, bank=bank,
                                on_step=lambda step: print(describe_step(step), flush=True))
    print(result.report.summary_text())
    return 0 if result.success else 1


def describe_step(step: dict[str, Any]) -> str:
    """One line for one ``command`` record of the report."""
    kind = step["step"]
    if kind == "heard":
        return f"heard:       {step['text']!r}"
    if kind == "classified":
        similarity = ", ".join(f"{c} {v:.2f}" for c, v in sorted(step["similarity"].items(), key=lambda kv: -kv[1]))
        clues = step["clues"]
        mapped = f" (mapped from {step['mapped_from']!r})" if step.get("mapped_from") else ""
        return (f"classified:  {step['category']} by the verb {step['verb']!r}{mapped}; nouns {clues['nouns']}, "
                f"adjectives {clues['adjectives']}, adverbs {clues['adverbs']}; similarity {similarity or '-'}"
                + (f"; {step['reason']}" if step.get("reason") else ""))
    if kind == "retrieved":
        return f"task path:   {' > '.join(step['path'])}; test actions: {', '.join(step['test_actions']) or 'none'}"
    if kind == "grounded":
        return f"grounded:    {', '.join(step['candidates']) or 'nothing'} (classes {', '.join(step['classes']) or '-'}) -> {step['target']}"
    if kind == "test_action":
        return f"test action: {step['action']} {step['candidate']}: {step['status']}" + (f" ({step['reason']})" if step.get("reason") else "")
    if kind == "response":
        return f"user:        {step['candidate']}: {step['said']}"
    if kind == "question":
        return f"question:    {step['text']}"
    if kind == "answer":
        return f"answer:      {step['text']!r} -> {step.get('chosen') or 'fits none'} ({step['reason']})"
    if kind == "say":
        return f"says:        {step['text']}"
    if kind == "goal":
        return f"goal:        {step['goal']}: {step['status']}" + (f" ({step['reason']})" if step.get("reason") else "")
    return f"unresolved:  {step.get('reason', '')}"
