"""Spoken commands to task categories and grounded items.

Over the labelled commands of ``benchmarks/data/commands.yaml`` (the thesis's examples and
written phrasings, synonyms, polite forms, commands without a verb, distractors): the
classifier's accuracy per category and overall, the grounding accuracy on a KB built from
``domains/scenes/grocery.yaml`` (the class of the best candidates, or "ambiguous" / "unknown"),
and the classification latency (median / p95 over every command, after one warm-up call that
loads the parser's dictionary and WordNet). ``retrieval_ms`` is the Test Action Bank's
backward retrieval, measured as ``benchmarks/tab_retrieval.py`` measures it
(``evaluation/tab_retrieval.py``).

``dialogue``: on the ambiguous commands, a seeded scripted user who wants each class offered
answers the robot's question (by name, ordinal, colour, mixed): the share resolved to the
class wanted and the mean number of questions.

The frozen second set (``data/commands_frozen_2026-12-25.yaml``, written blind to the classifier)
is classified in every run too (``frozen`` in the JSON; never edited after results were seen);
only its figures are printed, never a command of it, so nobody tunes the classifier to it.
The development set (``data/commands_dev_2026-12-25.yaml``, written blind to the classifier
as well, by another hand) is reported as ``dev``, with its misses: it is the one to work on.

    python benchmarks/commands.py            # table, and every miss
    python benchmarks/commands.py --json     # one JSON object
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections import Counter
from pathlib import Path

import yaml

from evaluation.tab_retrieval import retrieval_ms
from tab import CommandError, classify, ground

HERE = Path(__file__).resolve().parent
COMMANDS = HERE / "data" / "commands.yaml"
# The second labelled set, written blind to the classifier and to commands.yaml, frozen on its
# date: reported in every run, never edited after results were seen (issue 31).
FROZEN = HERE / "data" / "commands_frozen_2026-12-25.yaml"
DEV = HERE / "data" / "commands_dev_2026-12-25.yaml"
REPEATS = 5  # each command is classified this many times for the latency figures


def load_commands(path: Path = COMMANDS) -> list[dict]:
    return yaml.safe_load(path.read_text(encoding="utf-8"))["commands"]


def grocery_kb():
    """The grocery KB as the Engine builds it (a-priori knowledge only)."""
    from knowplan.assembly import knowledge_from_scene
    from sim import SimWorld, load_scene

    scene = load_scene("grocery")
    world = SimWorld(scene, seed=0)
    try:
        return knowledge_from_scene(scene, world.robot, loader="rdflib", required_roles=("home",))
    finally:
        world.close()


def grounded_as(grounding) -> str:
    """The class all best candidates share, else "ambiguous"; "unknown" when there is none."""
    if not grounding.candidates:
        return "unknown"
    top = [c for c in grounding.candidates if c.score == grounding.candidates[0].score]
    classes = {c.cls for c in top}
    return classes.pop() if len(classes) == 1 else "ambiguous"


def p95(values: list[float]) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(round(0.95 * (len(ordered) - 1))))]


def by_kind(commands: list[dict], misses: list[tuple]) -> dict[str, float]:
    """Accuracy per ``kind`` (the phrasing style an entry exercises), where the set gives kinds."""
    missed = Counter(text for text, *_ in misses)
    total, right = Counter(), Counter()
    for command in commands:
        kind = command.get("kind")
        if kind:
            total[kind] += 1
            right[kind] += 0 if missed[command["text"]] else 1
    return {k: round(right[k] / n, 4) for k, n in sorted(total.items())}


def run(commands: list[dict], kb) -> dict:
    classify("please give me a glass of water")  # warm-up: parser dictionary, WordNet index
    per_category: Counter = Counter()
    correct: Counter = Counter()
    misses, grounding_misses, times_ms = [], [], []
    grounded_total = grounded_right = 0
    for command in commands:
        expected = command["category"]
        per_category[expected] += 1
        try:
            for _ in range(REPEATS):
                start = time.perf_counter()
                result = classify(command["text"])
                times_ms.append((time.perf_counter() - start) * 1000.0)
            got = result.category
        except CommandError as exc:
            result, got = None, f"CommandError: {exc}"
        if got == expected:
            correct[expected] += 1
        else:
            misses.append((command["text"], expected, got, result.reason if result else ""))
        if kb is not None and "grounded" in command and result is not None:
            grounded_total += 1
            found = grounded_as(ground(result, kb))
            if found == command["grounded"]:
                grounded_right += 1
            else:
                grounding_misses.append((command["text"], command["grounded"], found))
    return {
        "commands": len(commands),
        "accuracy": round(sum(correct.values()) / len(commands), 4),
        "per_category": {c: round(correct[c] / n, 4) for c, n in sorted(per_category.items())},
        "grounding_accuracy": round(grounded_right / grounded_total, 4) if grounded_total else None,
        "grounded_commands": grounded_total,
        "classify_ms": {"median": round(statistics.median(times_ms), 3), "p95": round(p95(times_ms), 3)},
        "misses": misses,
        "grounding_misses": grounding_misses,
    }


def dialogue(commands: list[dict], kb, scene) -> dict:
    """The ask-back dialogue on the ambiguous commands (``grounded: ambiguous``): for each, a
    scripted user wanting each class offered in turn, answering in each style (name, ordinal,
    colour, mixed; seeded), is asked until an answer resolves or the re-asks run out. Resolved:
    the class chosen is the one wanted. Read on the KB (grounding, question, answer): the
    delivery itself is the engine's (tests/e2e/test_command_dialogue.py)."""
    from tab.dialogue import Option, ScriptedUser, colour_name, dialogue_params, question, resolve
    from tab.ground import words_of

    colours = {item.id: item.colour for item in scene.items}
    runs = resolved = asked = 0
    for command in commands:
        if command.get("grounded") != "ambiguous":
            continue
        grounding = ground(classify(command["text"]), kb)
        classes = list(dict.fromkeys(kb.class_of(c.instance) for c in grounding.candidates))
        first = {cls: sorted(kb.individuals(cls=cls))[0] for cls in classes}
        options = [Option(cls, words_of(cls), colour_name(colours.get(first[cls]))) for cls in classes]
        for wanted in classes:
            for seed, style in enumerate(ScriptedUser.STYLES):
                user = ScriptedUser(wanted, seed=seed, style=style)
                chosen, text = None, question(options)
                for _ in range(1 + dialogue_params().max_reasks):
                    asked += 1
                    chosen, why = resolve(user.answer(text, options), options)
                    if chosen is not None:
                        break
                    text = f"Sorry, {why}. {question(options)}"
                runs += 1
                resolved += chosen is not None and options[chosen].cls == wanted
    return {"resolved": round(resolved / runs, 4) if runs else None,
            "questions_mean": round(asked / runs, 3) if runs else None, "dialogues": runs}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--commands", type=Path, default=COMMANDS, help="labelled commands (YAML)")
    parser.add_argument("--frozen", type=Path, default=FROZEN, help="the frozen second set (YAML), reported too")
    parser.add_argument("--dev", type=Path, default=DEV, help="the development set (YAML), reported too")
    args = parser.parse_args()
    from sim import load_scene

    kb = grocery_kb()
    try:
        figures = run(load_commands(args.commands), kb)
        figures["dialogue"] = dialogue(load_commands(args.commands), kb, load_scene("grocery"))
    finally:
        kb.close()
    figures["retrieval_ms"] = retrieval_ms()
    dev = second_set(args.dev)
    figures["dev"] = {k: v for k, v in dev.items() if k != "misses"}
    frozen = second_set(args.frozen)
    figures["frozen"] = {k: v for k, v in frozen.items() if k != "misses"}  # its misses are never shown
    if args.json:
        print(json.dumps({k: figures[k] for k in ("accuracy", "per_category", "grounding_accuracy", "classify_ms",
                                                  "retrieval_ms", "commands", "grounded_commands", "dev", "frozen",
                                                  "dialogue")}))
        return
    print(f"{figures['commands']} labelled commands ({args.commands})")
    for category, accuracy in figures["per_category"].items():
        print(f"  {category:<13} accuracy {accuracy:.3f}")
    print(f"  overall       accuracy {figures['accuracy']:.3f}   (target >= 0.95)")
    print(f"grounding accuracy {figures['grounding_accuracy']} over {figures['grounded_commands']} commands")
    print(f"classify ms: median {figures['classify_ms']['median']}, p95 {figures['classify_ms']['p95']}  "
          f"(target median <= 5)")
    print(f"retrieval ms: {figures['retrieval_ms']}")
    for text, expected, got, reason in figures["misses"]:
        print(f"  miss: {text!r}: expected {expected}, got {got} ({reason})")
    for text, expected, got in figures["grounding_misses"]:
        print(f"  grounding miss: {text!r}: expected {expected}, got {got}")
    talk = figures["dialogue"]
    print(f"dialogue: {talk['dialogues']} ambiguous dialogues with a scripted user, resolved {talk['resolved']}, "
          f"questions mean {talk['questions_mean']}  (targets >= 0.95, <= 1.5)")
    for name, figures_of in (("dev", dev), ("frozen", frozen)):
        print(f"{name} set ({figures_of['file']}): {figures_of['commands']} commands, "
              f"accuracy {figures_of['accuracy']:.3f}")
        for category, accuracy in figures_of["per_category"].items():
            print(f"  {category:<13} accuracy {accuracy:.3f}")
        for kind, accuracy in figures_of["per_kind"].items():
            print(f"  kind {kind:<18} accuracy {accuracy:.3f}")
    for text, expected, got, reason in dev["misses"]:
        print(f"  dev miss: {text!r}: expected {expected}, got {got} ({reason})")


def second_set(path: Path) -> dict:
    """A set classified without grounding: its figures, per category and kind, and its misses."""
    commands = load_commands(path)
    figures = run(commands, None)
    return {"commands": figures["commands"], "accuracy": figures["accuracy"], "per_category": figures["per_category"],
            "per_kind": by_kind(commands, figures["misses"]), "file": path.name, "misses": figures["misses"]}


if __name__ == "__main__":
    main()
