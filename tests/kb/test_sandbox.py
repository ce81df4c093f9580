"""ask_raw runs only safe goals (library(sandbox) + the KB's own predicates); declare_told cannot widen it."""

import os
import re

import pytest

from kb import QueryError
from core.geometry import Pose

from .conftest import answers, put, shelf


def scene(kb):
    """A shelf with a can behind a box on its middle level, and a robot facing it."""
    shelf(kb)
    kb.add_robot("robot_1", hand="hand_1", base_pose=Pose.from_xyz_yaw(2.8, 0, 0, 3.14159))
    put(kb, "coffee_can_1", 2.0, 0.0, 0.85)
    put(kb, "cookie_box_1", 2.12, 0.0, 0.85, cls="CookieBox", size=(0.05, 0.15, 0.2))


def assert_intact(kb):
    """The world model still answers (facts not retracted) and the process is alive."""
    assert kb.ask("located", "coffee_can_1") == [{}]
    assert answers(kb.ask("on_physical", "X", "display_1"), "X") == ["coffee_can_1", "cookie_box_1"]
    assert kb.ask("in_front_of", "cookie_box_1", "coffee_can_1") == [{}]


def unsafe_goals(path):
    """(goal text, predicate the error must name) for goals that touch the file system,
    the process or the world model; ``path`` must not be created by any of them."""
    p = str(path)
    return [
        (f"shell('touch {p}')", "shell/1"),
        (f"shell('touch {p}', S)", "shell/2"),
        (f"open('{p}', write, S), close(S)", "open/3"),
        (f"open('{p}', write, S, [])", "open/4"),
        (f"tell('{p}'), format('x~n', [])", "tell/1"),
        (f"atom_length(A, 1), open('{p}', append, S), format(S, 'x', []), close(S)", "open/3"),
        (f"call(shell('touch {p}'))", "shell/1"),
        (f"findall(X, shell('touch {p}'), _)", "shell/1"),
        (f"system:shell('touch {p}')", "system:shell/1"),
        (f"user:shell('touch {p}')", "user:shell/1"),
        ("assertz(pose(x, 0, 0, 0, 0, 1, 1, 1, 1, 1))", "assertz/1"),
        ("assert(located(x))", "assert/1"),
        ("asserta(not_found(coffee_can_1, display_1))", "asserta/1"),
        ("retract(pose(coffee_can_1, _, _, _, _, _, _, _, _, _))", "retract/1"),
        ("retractall(pose(_, _, _, _, _, _, _, _, _, _))", "retractall/1"),
        ("maplist(retract, [pose(coffee_can_1, _, _, _, _, _, _, _, _, _)])", "retract/0"),
        ("halt", "halt/0"),
        ("halt(0)", "halt/1"),
        ("set_prolog_flag(unknown, fail)", "set_prolog_flag/2"),
        ("set_prolog_flag(double_quotes, codes)", "set_prolog_flag/2"),
        ("nb_setval(kp_secret, 1)", "nb_setval/2"),
        (f"consult('{p}')", "consult/1"),
        (f"see('{p}')", "see/1"),
        (f"delete_file('{p}')", "delete_file/1"),
        ("G = halt, call(G)", "a goal is a variable"),
    ]


def test_unsafe_goals_are_refused_naming_the_predicate(kb, tmp_path):
    scene(kb)
    target = tmp_path / "created_by_ask_raw"
    for goal, predicate in unsafe_goals(target):
        with pytest.raises(QueryError, match=r"ask_raw: .*" + re.escape(predicate)) as info:
            kb.ask_raw(goal)
        assert "not allowed" in str(info.value), goal
        assert not target.exists(), f"{goal} created the file"
        assert_intact(kb)
    assert os.getpid() > 0 and kb.ask_raw("X is 1 + 1") == [{"X": 2}]


def test_output_of_a_safe_goal_is_dropped(kb, capfd):
    assert kb.ask_raw("format('leak~n', []), format('~w~n', [leak])") == [{}]
    assert "leak" not in capfd.readouterr().out


@pytest.mark.parametrize("name, arity", [("call", 1), ("retract", 1), ("halt", 0), ("shell", 1), ("assertz", 1),
                                         ("member", 2), ("open", 3), ("support", 3), ("kp_ask", 5)])
def test_declare_told_refuses_builtin_library_and_project_names(kb, tmp_path, name, arity):
    scene(kb)
    with pytest.raises(QueryError, match=rf"declare_told: {name}/{arity} is a"):
        kb.declare_told(name, arity)
    assert name not in kb.known_predicates()
    target = tmp_path / "created"
    with pytest.raises(QueryError, match="not allowed"):
        kb.ask_raw(f"call(shell('touch {target}'))")
    with pytest.raises(QueryError, match="Unknown predicate"):
        kb.tell(name, *["a"] * arity)
    assert not target.exists()
    assert_intact(kb)


def test_declare_told_refuses_names_of_world_model_facts(kb):
    for name, arity in [("pose", 10), ("told", 1), ("individual", 2), ("grasped", 2)]:
        with pytest.raises(QueryError, match="declare_told"):
            kb.declare_told(name, arity)
        assert name not in kb.known_predicates()


def test_halt_never_reaches_prolog_after_a_refused_declaration(kb):
    scene(kb)
    with pytest.raises(QueryError):
        kb.declare_told("halt", 0)
    with pytest.raises(QueryError, match="Unknown predicate 'halt'"):
        kb.ask("halt")
    assert_intact(kb)   # the process is alive (ask('halt') used to exit with status 0)


def test_the_kb_predicates_and_pure_builtins_are_allowed(make_kb):
    kb = make_kb()
    scene(kb)
    kb.declare_told("unreachable_from", 2)
    kb.tell("unreachable_from", "coffee_can_1", "robot_1")
    assert kb.ask_raw("on_physical(X, display_1), instance_of(X, 'CoffeeCan')") == [{"X": "coffee_can_1"}]
    assert kb.ask_raw("in_front_of(A, B)") == [{"A": "cookie_box_1", "B": "coffee_can_1"}]
    assert kb.ask_raw("unreachable_from(O, robot_1)") == [{"O": "coffee_can_1"}]
    assert kb.ask_raw("findall(_X, on_physical(_X, display_1), L), msort(L, S), length(S, N)") == \
        [{"L": ["coffee_can_1", "cookie_box_1"], "S": ["coffee_can_1", "cookie_box_1"], "N": 2}]
    assert kb.ask_raw("setof(_X, _Y^on_physical(_X, _Y), L)") == [{"L": ["coffee_can_1", "cookie_box_1"]}]
    assert kb.ask_raw("aggregate_all(count, instance_of(_, 'Item'), N)") == [{"N": 2}]
    assert kb.ask_raw("between(1, 4, X), X mod 2 =:= 0, Y is X * 1.5") == [{"X": 2, "Y": 3.0}, {"X": 4, "Y": 6.0}]
    assert kb.ask_raw("sum_list([1, 2, 3], S), max_list([4, 2], M), sort(0, @>=, [1, 3, 2], D)") == \
        [{"S": 6, "M": 4, "D": [3, 2, 1]}]
    assert kb.ask_raw("member(X, [a, b]), \\+ X == b") == [{"X": "a"}]
    assert kb.ask_raw("forall(on_physical(_X, display_1), instance_of(_X, 'Item'))") == [{}]
    assert kb.ask_raw("once(on_physical(X, display_1)), (X == coffee_can_1 -> R = first ; R = other)") == \
        [{"X": "coffee_can_1", "R": "first"}]
    assert kb.ask_raw("atom_concat(coffee, '_can', A), atom_length(A, N)") == [{"A": "coffee_can", "N": 10}]


def test_internal_helpers_and_unknown_predicates_are_unknown(kb):
    scene(kb)
    with pytest.raises(QueryError, match=r"Unknown predicate support/3; known: .*on_physical/2"):
        kb.ask_raw("support(O, F, L)")
    with pytest.raises(QueryError, match=r"Unknown predicate no_such/1"):
        kb.ask_raw("no_such(X)")


def test_text_after_the_first_full_stop_is_refused(kb):
    scene(kb)
    with pytest.raises(QueryError, match="text after the first full stop"):
        kb.ask_raw("on_physical(X, display_1). halt.")
    with pytest.raises(QueryError, match="text after the first full stop"):
        kb.ask_raw("on_physical(X, display_1). this is ( not prolog")
    assert answers(kb.ask_raw("on_physical(X, display_1)."), "X") == ["coffee_can_1", "cookie_box_1"]
    assert answers(kb.ask_raw("  on_physical(X, display_1) . \n"), "X") == ["coffee_can_1", "cookie_box_1"]
    with pytest.raises(QueryError, match="[Ss]yntax"):
        kb.ask_raw(".")
    assert_intact(kb)


def test_a_huge_output_is_not_kept(kb):
    # the wall-clock safety net is far away: this checks memory, and a loaded machine is slow
    assert kb.ask_raw("format('~*c', [5000000, 0'x]), not(fail)", time_limit_s=300) == [{}]


@pytest.mark.parametrize("goal, name", [
    ("X = f(X)", "X"),
    ("A = 1, X = [a|X]", "X"),
    ("_Hidden = f(_Hidden), Y = g(_Hidden)", "Y"),   # cyclic below a reported variable
])
def test_a_cyclic_answer_is_refused_by_name(kb, goal, name):
    # written out, a cyclic term never ends: it used to fill the 1 GB Prolog stack (about 10 s)
    scene(kb)
    with pytest.raises(QueryError, match=rf"ask_raw: the answer binds {name} to a cyclic term"):
        kb.ask_raw(goal)
    assert kb.ask_raw("X = f(Y, Y), Y = a") == [{"X": {"functor": "f", "args": ["a", "a"]}, "Y": "a"}]
    assert kb.ask_raw("_Hidden = f(_Hidden), X = 1") == [{"X": 1}]   # an unreported cycle is no answer
    assert_intact(kb)
