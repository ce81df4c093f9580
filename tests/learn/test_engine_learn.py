"""Engine.learn through the API: two stacking demonstrations from scene files -> the rules, told to
the engine's KB (listed by a KB query) and saved where Engine.do and ``knowplan do`` find them."""

from core.paths import REPO_ROOT
from knowplan import Engine
from knowplan.learning import find_task, task_file
from learn import Rule, learned_tasks, load
from perception import Recognisers
from sim import load_scene

DEMOS = REPO_ROOT / "domains" / "scenes" / "demos"
STACKING = Recognisers.named(["surface", "base", "mass_center", "touching", "above", "below"])


def test_engine_learn_tells_the_kb_and_saves_the_task(tmp_path, monkeypatch):
    monkeypatch.setenv("KNOWPLAN_LEARNED_DIR", str(tmp_path))
    pairs = [(DEMOS / f"stack_demo_{n}_before.yaml", DEMOS / f"stack_demo_{n}_after.yaml") for n in (1, 2)]
    printed = []
    with Engine(load_scene(DEMOS / "stack_new_table.yaml"), seed=0) as engine:
        task = engine.learn("stack", pairs, recognisers=STACKING, on_demo=lambda n, so_far, seen: printed.append(len(so_far.rules)))
        assert learned_tasks(engine.kb) == ["stack"]
        assert find_task("stack", engine.kb).rules == task.rules         # from the KB
    expected = sorted([Rule("object_1", "base", "touching", "object_0", "surface"),
                       Rule("object_1", "mass_center", "above", "object_0", "surface")])
    assert task.rules == expected and task.demonstrations == 2 and printed == [2, 2]
    assert load(task_file("stack")).rules == expected                    # and from its file
