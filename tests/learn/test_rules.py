"""Task rules learned from simulated demonstrations (evaluation.demos, a scripted teacher):
the stacking rules and the paper's Table 3, the rule count falling and converging
(Figure 8), Table 4's ablations, the min-support tolerance and bad demonstrations."""

import numpy as np
import pytest

from core.errors import DemonstrationError, PerceptionError
from evaluation.demos import cached_demonstration
from learn import Demonstration, Rule, learn_task, merge, observe
from learn.task import Hypothesis
from perception import Recognisers

#: the recognisers of the paper's hanging experiment (section 4.1)
HANGING = Recognisers.named(["hole", "peg", "mass_center", "below", "inside"])
TABLE_3 = [Rule("object_0", "peg", "inside", "object_1", "hole"),          # the paper's object_1 peg inside object_0 hole
           Rule("object_1", "hole", "below", "object_0", "peg"),
           Rule("object_1", "mass_center", "below", "object_0", "peg")]
STACKING = [Rule("object_1", "base", "touching", "object_0", "surface"),
            Rule("object_1", "mass_center", "above", "object_0", "surface")]


@pytest.fixture(scope="module")
def stacks():
    """A mug, then a small box put on a box (the teacher's seeded choice)."""
    return [cached_demonstration("stack", seed) for seed in range(2)]


@pytest.fixture(scope="module")
def hangs():
    """A ring and a hanger frame hung on a peg of a rail."""
    return [cached_demonstration("hang", seed) for seed in range(2)]


def test_stacking_rules_with_every_recogniser_on_converge_by_two_demonstrations(stacks):
    task = learn_task("stack", stacks)
    assert task.rules == sorted(STACKING)
    counts = [len(rules) for rules in task.history]
    assert counts[0] > counts[1] == 2                      # Figure 8 (right): falls to the two rules
    assert task.explain()[0] == "object_1's base must touch object_0's surface"


def test_the_moved_object_is_object_1_and_the_box_object_0(stacks):
    obs = observe(stacks[0])
    assert len(obs.moved) == 1
    moved = obs.after.entity(obs.moved[0])
    other = next(o for o in obs.after.objects if o.id != moved.id)
    assert moved.center[2] > other.center[2]               # the top object moved onto the box
    graph = obs.after.to_json()                            # what the notebook and the web view read
    kinds = {node["type"] for node in graph["nodes"]}
    assert {"object", "base", "surface", "mass_center"} <= kinds
    assert {"has", "touching"} <= {link["relation"] for link in graph["links"]}


def test_hanging_rules_are_table_3(hangs):
    task = learn_task("hang", hangs, recognisers=HANGING)
    assert task.rules == sorted(TABLE_3)
    assert all(len(rules) >= 3 for rules in task.history)


def test_table_4_ablations(hangs):
    def rules_without(name):
        return learn_task("hang", hangs, recognisers=HANGING.without(name)).rules

    assert all(r.relation != "below" for r in rules_without("below")) and rules_without("below")
    assert rules_without("inside") == sorted(r for r in TABLE_3 if r.relation != "inside")
    assert rules_without("hole") == [Rule("object_1", "mass_center", "below", "object_0", "peg")]
    no_peg = learn_task("hang", hangs, recognisers=HANGING.without("peg"))
    assert no_peg.rules == [] and "no new relation" in no_peg.why
    assert "no rule" in no_peg.explain()[0]


def test_min_support_keeps_a_rule_one_demonstration_missed(stacks):
    hypotheses = [observe(t).hypothesis for t in stacks]
    touching = STACKING[0]
    missed = [Hypothesis(hypotheses[0].rules - {touching}, heights=hypotheses[0].heights)] + hypotheses[1:]
    assert touching not in merge(missed)[0]
    assert touching in merge(missed, min_support=len(missed) - 1)[0]   # "in at least n - 1 of n"


def table_with(*placed):
    """A purpose-built cloud: a table top at z 0.72 and boxes (size, position) standing on it."""
    from evaluation import clouds as C
    parts = [C.plane_cloud(size=(0.6, 0.8), z=0.72)]
    parts += [C.shape_cloud(C.solid_box(*size), position=(x, y, 0.72), seed=n) for n, (size, (x, y)) in enumerate(placed)]
    return np.concatenate(parts)


def test_nothing_changed_and_two_changes_are_named_errors():
    a, b, c = ((0.1, 0.1, 0.1), (0.0, -0.2)), ((0.06, 0.06, 0.1), (0.0, 0.2)), ((0.05, 0.08, 0.06), (0.15, 0.0))
    still = table_with(a, b, c)
    with pytest.raises(DemonstrationError, match="nothing changed"):
        learn_task("stack", [Demonstration(still, table_with(a, b, c), name="still")])
    moved_b, moved_c = (b[0], (-0.15, 0.1)), (c[0], (0.2, 0.25))
    with pytest.raises(DemonstrationError, match="busy: 2 objects moved"):
        learn_task("stack", [Demonstration(still, table_with(a, moved_b, moved_c), name="busy")])
    with pytest.raises(DemonstrationError, match="appeared"):
        learn_task("stack", [Demonstration(table_with(a), table_with(a, b), name="new")])


def test_empty_and_all_plane_clouds_name_the_scene():
    table = np.column_stack([np.random.default_rng(0).uniform(0, 0.4, (4000, 2)), np.full(4000, 0.72)])
    with pytest.raises(PerceptionError, match="before: point cloud: empty"):
        learn_task("stack", [Demonstration(np.zeros((0, 3)), table)])
    with pytest.raises(PerceptionError, match="after: point cloud: all support plane"):
        box = np.random.default_rng(1).uniform([0.1, 0.1, 0.72], [0.2, 0.2, 0.8], (3000, 3))
        learn_task("stack", [Demonstration(np.concatenate([table, box]), table)])
