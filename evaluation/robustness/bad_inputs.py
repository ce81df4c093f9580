"""The table of bad inputs: what a hostile or careless user gives knowplan, and the error each must get.

Each case is Python code run in a child process (``worker.py``) with its group's setup, or
``knowplan`` command-line arguments (group ``cli``). ``expect`` is the error class the input
must raise (a ``KnowplanError`` subclass; for the CLI: the class named on its one stderr
line, or ``usage`` for argparse's own refusal), or ``ok`` when the input is legitimate and
the code's assertions check the answer. ``contains`` must appear in the message
(case-insensitive): the field, file or value named, or what was expected.

Groups: ``plain`` (scratch files only), ``engine`` (one shared Engine on grocery, surveyed,
``kb`` = its KB), ``run`` (a fresh Engine per case, for cases that run goals), ``cli``.
Scratch files in every group: ``files[...]`` and, in CLI arguments, ``{binary}``, ``{a_file}``
(plain text), ``{a_dir}``, ``{latin1}``, ``{empty}``, ``{folder}``.
"""

from __future__ import annotations

from dataclasses import dataclass

GOAL = "(on coffee_can_1 counter_1)"


@dataclass(frozen=True)
class Case:
    id: str
    group: str
    expect: str
    contains: str
    code: str = ""
    argv: tuple[str, ...] = ()


def _scene(id: str, mutate: str, expect: str, contains: str) -> Case:
    """The grocery scene with one field spoilt by ``mutate`` (code over the dict ``d``)."""
    code = f"from sim.scene import load_scene\nd = grocery_dict()\n{mutate}\nload_scene(write_yaml('{id}.yaml', d))"
    return Case(id, "plain", expect, contains, code)


def _yaml(id: str, text_code: str, expect: str, contains: str) -> Case:
    """A scene file whose text is the value of the expression ``text_code`` (``G``: grocery.yaml's text)."""
    code = f"from sim.scene import load_scene\nG = grocery_text()\nload_scene(write('{id}.yaml', {text_code}))"
    return Case(id, "plain", expect, contains, code)


def _code(id: str, group: str, code: str, expect: str, contains: str) -> Case:
    return Case(id, group, expect, contains, code)


def _cli(id: str, argv: tuple[str, ...], expect: str, contains: str) -> Case:
    return Case(id, "cli", expect, contains, argv=argv)


ITEM0 = "d['items'][0]"
SHELF = "d['furniture'][1]"

SCENE_FILES = [
    _code("scene_binary", "plain", "from sim.scene import load_scene\nload_scene(files['binary'])", "SceneError", "binary.yaml"),
    _code("scene_latin1", "plain", "from sim.scene import load_scene\nload_scene(files['latin1'])", "SceneError", "utf-8"),
    _code("scene_directory", "plain", "from sim.scene import load_scene\nload_scene(files['a_dir'])", "SceneError", "a_dir"),
    _code("scene_missing", "plain", "from sim.scene import load_scene\nload_scene(str(tmp / 'nope.yaml'))", "SceneError", "nope"),
    _code("scene_unknown_name", "plain", "from sim.scene import load_scene\nload_scene('no_such_store')", "SceneError", "grocery"),
    _code("scene_empty", "plain", "from sim.scene import load_scene\nload_scene(files['empty'])", "SceneError", "empty.yaml"),
    _yaml("scene_comment_only", "'# nothing here\\n'", "SceneError", "scene_comment_only.yaml"),
    _yaml("scene_top_list", "'- 1\\n- 2\\n'", "SceneError", "mapping"),
    _yaml("scene_top_scalar", "'just text\\n'", "SceneError", "mapping"),
    _yaml("scene_deep_nesting", "'x: ' + '[' * 20000 + ']' * 20000 + '\\n'", "SceneError", "deep"),
    _yaml("scene_billion_laughs", "'a: &a [lol,lol,lol,lol,lol,lol,lol,lol,lol]\\n' + ''.join("
          "f'{chr(98 + i)}: &{chr(98 + i)} [' + ','.join(['*' + chr(97 + i)] * 9) + ']\\n' for i in range(8))",
          "SceneError", "alias"),
    _yaml("scene_duplicate_top_key", "G + '\\nname: again\\n'", "SceneError", "duplicate"),
    _yaml("scene_duplicate_item_key", "G.replace('mass: 0.35,', 'mass: 0.35, mass: 0.5,', 1)", "SceneError", "mass"),
    _yaml("scene_syntax_error", "G + '\\nitems: [unclosed\\n'", "SceneError", "yaml"),
    _yaml("scene_python_tag", "'name: !!python/object/apply:os.system [\"touch pwned\"]\\n'", "SceneError", "yaml"),
    _yaml("scene_huge_bad_value", "G.replace('mass: 0.35,', 'mass: ' + 'x' * 1_000_000 + ',', 1)", "SceneError",
          "items[0].mass"),
    _yaml("scene_too_large", "G + '#' + 'x' * 30_000_000 + '\\n'", "SceneError", "large"),
    _scene("scene_mass_bool", f"{ITEM0}['mass'] = True", "SceneError", "items[0].mass"),
    _scene("scene_size_bool", f"{ITEM0}['size'] = [True, 0.07, 0.1]", "SceneError", "items[0].size"),
    _scene("scene_mass_text", f"{ITEM0}['mass'] = 'heavy'", "SceneError", "items[0].mass"),
    _scene("scene_size_negative", f"{ITEM0}['size'] = [0.07, -0.07, 0.1]", "SceneError", "positive"),
    _scene("scene_pose_nan", f"{SHELF}['pose']['x'] = float('nan')", "SceneError", "furniture[1].pose.x"),
    _scene("scene_yaw_inf", f"{SHELF}['pose']['yaw'] = float('inf')", "SceneError", "furniture[1].pose.yaw"),
    _scene("scene_levels_nan", f"{SHELF}['levels'] = [0.45, float('nan'), 1.15]", "SceneError", "furniture[1].levels"),
    _scene("scene_levels_inf", f"{SHELF}['levels'] = [0.45, 0.8, float('inf')]", "SceneError", "furniture[1].levels"),
    _scene("scene_pose_huge", f"{SHELF}['pose']['x'] = 1e308", "SceneError", "furniture[1].pose.x"),
    _scene("scene_robot_nan", "d['robot']['base']['y'] = float('nan')", "SceneError", "robot"),
    _scene("scene_free_pose_inf", f"{ITEM0}.pop('placement'); {ITEM0}['pose'] = {{'x': 1.0, 'y': float('inf'), 'z': 1.0}}",
           "SceneError", "items[0].pose.y"),
    _scene("scene_offset_nan", f"{ITEM0}['placement']['offset'] = [float('nan'), 0.0]", "SceneError", "items[0].placement"),
    _scene("scene_board_too_thick", f"{SHELF}['board'] = 0.5", "SceneError", "board"),
    _scene("scene_board_bool", f"{SHELF}['board'] = True", "SceneError", "furniture[1].board"),
    _scene("scene_items_null", "d['items'] = None", "SceneError", "items"),
    _scene("scene_items_text", "d['items'] = 'abc'", "SceneError", "items"),
    _scene("scene_furniture_mapping", "d['furniture'] = {'a': 1}", "SceneError", "furniture"),
    _scene("scene_unicode_id", f"{ITEM0}['id'] = 'caf\\u00e9_1'", "SceneError", "items[0].id"),
    _scene("scene_long_id", f"{ITEM0}['id'] = 'a' * 10_000", "SceneError", "items[0].id"),
    _scene("scene_unknown_key", "d['colour_scheme'] = 'dark'", "SceneError", "colour_scheme"),
    _scene("scene_unknown_class", f"{ITEM0}['cls'] = 'Unobtainium'", "SceneError", "unobtainium"),
    _scene("scene_unknown_furniture", f"{ITEM0}['placement']['on'] = 'shelf_99'", "SceneError", "shelf_99"),
    _scene("scene_level_out_of_range", f"{ITEM0}['placement']['level'] = 7", "SceneError", "level"),
    _scene("scene_levels_decreasing", f"{SHELF}['levels'] = [0.8, 0.45]", "SceneError", "levels"),
    _scene("scene_colour_range", f"{ITEM0}['colour'] = [2, 0, 0]", "SceneError", "colour"),
    _code("scene_dict_surrogate", "plain", "from sim.scene import scene_from_dict\nd = grocery_dict()\n"
          f"{ITEM0}['id'] = 'can\\udc80'\nscene_from_dict(d)", "SceneError", "items[0].id"),
    _code("scene_dict_none", "plain", "from sim.scene import scene_from_dict\nscene_from_dict(None)", "SceneError", "mapping"),
]

QUERIES = [
    _code("raw_shell", "engine", "kb.ask_raw(\"shell('touch pwned')\")", "QueryError", "shell"),
    _code("raw_open_file", "engine", "kb.ask_raw(\"open('pwned', write, S), close(S)\")", "QueryError", "open"),
    _code("raw_assert", "engine", "kb.ask_raw('assertz(told(x))')", "QueryError", "assert"),
    _code("raw_retract", "engine", "kb.ask_raw('retract(pose(_, _))')", "QueryError", "retract"),
    _code("raw_halt", "engine", "kb.ask_raw('halt')", "QueryError", "halt"),
    _code("raw_call_shell", "engine", "kb.ask_raw(\"call(shell('touch pwned'))\")", "QueryError", "shell"),
    _code("raw_module_qualified", "engine", "kb.ask_raw(\"system:shell('touch pwned')\")", "QueryError", "shell"),
    _code("raw_set_flag", "engine", "kb.ask_raw('set_prolog_flag(unknown, fail)')", "QueryError", "set_prolog_flag"),
    _code("raw_consult", "engine", "kb.ask_raw(\"consult('/etc/hostname')\")", "QueryError", "consult"),
    _code("raw_format_file", "engine", "kb.ask_raw(\"format(atom(A), '~w', [x]), tmp_file(x, F)\")", "QueryError", "tmp_file"),
    _code("declare_call_then_shell", "engine",
          "from core.errors import QueryError\ntry:\n    kb.declare_told('call', 1)\nexcept QueryError:\n    pass\n"
          "assert 'call' not in kb.known_predicates(), 'call/1 registered by a failed declaration'\n"
          "kb.ask_raw(\"call(shell('touch pwned'))\")", "QueryError", "shell"),
    _code("declare_retract", "engine", "kb.declare_told('retract', 1)", "QueryError", "retract"),
    _code("declare_halt_then_ask", "engine",
          "from core.errors import QueryError\ntry:\n    kb.declare_told('halt', 0)\nexcept QueryError:\n    pass\n"
          "kb.ask('halt')", "QueryError", "halt"),
    _code("declare_assertz", "engine", "kb.declare_told('assertz', 1)", "QueryError", "assertz"),
    _code("declare_bad_name", "engine", "kb.declare_told('Bad Name', 1)", "QueryError", "bad name"),
    _code("declare_bad_arity", "engine", "kb.declare_told('my_fact', 99)", "QueryError", "arity"),
    _code("raw_after_full_stop", "engine", "kb.ask_raw('on_physical(X, display_1). halt.')", "QueryError", "full stop"),
    _code("raw_runaway", "engine", "kb.ask_raw('between(1, inf, X), fail')", "QueryError", "exceeded"),
    _code("raw_runaway_length", "engine", "kb.ask_raw('length(L, N), fail')", "QueryError", "exceeded"),
    _code("raw_runaway_lock_released", "engine",
          "from core.errors import QueryError\ntry:\n    kb.ask_raw('between(1, inf, X), fail', inference_limit=100000)\n"
          "except QueryError:\n    pass\nassert kb.ask('instance_of', 'X', 'CoffeeCan'), 'KB unusable after a bounded query'",
          "ok", ""),
    _code("raw_deep", "engine", "kb.ask_raw('(' * 5000 + 'true' + ')' * 5000)", "QueryError", "ask_raw"),
    _code("raw_megabyte", "engine", "kb.ask_raw('a' * 1_000_000)", "QueryError", "ask_raw"),
    _code("raw_surrogate", "engine", "kb.ask_raw(\"on_physical(X, 'can\\udc80')\")", "QueryError", "ask_raw"),
    _code("raw_empty", "engine", "kb.ask_raw('   ')", "QueryError", "ask_raw"),
    _code("raw_none", "engine", "kb.ask_raw(None)", "QueryError", "ask_raw"),
    _code("raw_syntax", "engine", "kb.ask_raw('on_physical(X')", "QueryError", "syntax"),
    _code("raw_unknown_predicate", "engine", "kb.ask_raw('no_such_thing(X)')", "QueryError", "no_such_thing"),
    _code("raw_inf_answer", "engine", "rows = kb.ask_raw('X is inf')\nassert rows and rows[0]['X'] == float('inf'), rows",
          "ok", ""),
    _code("raw_allowed", "engine", "rows = kb.ask_raw(\"findall(X, instance_of(X, 'CoffeeCan'), L), length(L, N)\")\n"
          "assert rows and rows[0]['N'] >= 1, rows", "ok", ""),
    _code("ask_big_int", "engine", "rows = kb.ask('on_level', 'O', 'display_1', 2**64)\nassert rows == [], rows",
          "ok", ""),  # a Prolog big integer: no level has that index
    _code("ask_nan", "engine", "kb.ask('on_level', 'O', 'display_1', float('nan'))", "QueryError", "nan"),
    _code("ask_not_text", "engine", "kb.ask(123)", "QueryError", "123"),
    _code("ask_none", "engine", "kb.ask(None, 'X')", "QueryError", "none"),
    _code("ask_unknown", "engine", "kb.ask('no_such_pred', 'X')", "QueryError", "no_such_pred"),
    _code("ask_arity", "engine", "kb.ask('on_physical', 'X')", "QueryError", "on_physical"),
    _code("ask_surrogate", "engine", "kb.ask('on_physical', 'X', 'shelf\\udc80')", "QueryError", "surrogate"),
    _code("ask_object", "engine", "kb.ask('on_physical', 'X', object())", "QueryError", "object"),
    _code("tell_surrogate", "engine", "kb.tell('has_role', 'shelf\\udc80', 'home')", "QueryError", "has_role"),
    _code("tell_variable", "engine", "from kb import Var\nkb.tell('has_role', Var('X'), 'home')", "QueryError", "constant"),
    _code("tell_control_char", "engine", "kb.tell('has_role', 'a\\x00b', 'home')", "QueryError", "control"),
    _code("tell_not_text", "engine", "kb.tell(None, 'a')", "QueryError", "none"),
    _code("sparql_service", "engine",
          "kb.sparql('SELECT * WHERE { SERVICE <http://127.0.0.1:9/sparql> { ?s ?p ?o } }')", "QueryError", "service"),
    _code("sparql_service_nested", "engine",
          "kb.sparql('SELECT * WHERE { { ?s ?p ?o } UNION { service <http://127.0.0.1:9/q> { ?s ?p ?o } } }')",
          "QueryError", "service"),
    _code("sparql_syntax", "engine", "kb.sparql('SELEKT ?x WHERE')", "QueryError", "sparql"),
    _code("sparql_none", "engine", "kb.sparql(None)", "QueryError", "sparql"),
]

GOALS = [
    _code("goal_deep", "engine", "engine.post_goal('(and ' * 5000 + '" + GOAL + "' + ')' * 5000)", "DomainError", "deep"),
    _code("goal_furniture_as_item", "engine", "engine.post_goal('(on counter_1 display_1)')", "DomainError", "counter_1"),
    _code("goal_robot_as_item", "engine", "engine.post_goal('(on robot_1 counter_1)')", "DomainError", "robot_1"),
    _code("goal_item_as_place", "engine", "engine.post_goal('(on coffee_can_1 soup_can_1)')", "DomainError", "soup_can_1"),
    _code("goal_int", "engine", "engine.post_goal(123)", "DomainError", "123"),
    _code("goal_none", "engine", "engine.post_goal(None)", "DomainError", "none"),
    _code("goal_bytes", "engine", "engine.post_goal(b'" + GOAL + "')", "DomainError", "bytes"),
    _code("goal_empty", "engine", "engine.post_goal('   ')", "DomainError", "goal"),
    _code("goal_unbalanced", "engine", "engine.post_goal('(on coffee_can_1 counter_1')", "DomainError", "goal"),
    _code("goal_unknown_object", "engine", "engine.post_goal('(on no_such_can counter_1)')", "DomainError", "no_such_can"),
    _code("goal_unknown_predicate", "engine", "engine.post_goal('(fly coffee_can_1)')", "DomainError", "fly"),
    _code("goal_arity", "engine", "engine.post_goal('(on coffee_can_1)')", "DomainError", "on"),
    _code("goal_surrogate", "engine", "engine.post_goal('(on can\\udc80 counter_1)')", "DomainError", "goal"),
    _code("goal_megabyte", "engine", "engine.post_goal('(on ' + 'x' * 1_000_000 + ' counter_1)')", "DomainError", "goal"),
    _code("priority_nan", "engine", f"engine.post_goal('{GOAL}', priority=float('nan'))", "OptionError", "priority"),
    _code("priority_inf", "engine", f"engine.post_goal('{GOAL}', priority=float('inf'))", "OptionError", "priority"),
    _code("priority_negative", "engine", f"engine.post_goal('{GOAL}', priority=-1)", "OptionError", "priority"),
    _code("priority_text", "engine", f"engine.post_goal('{GOAL}', priority='high')", "OptionError", "priority"),
    _code("priority_bool", "engine", f"engine.post_goal('{GOAL}', priority=True)", "OptionError", "priority"),
    _code("order_unknown_class", "engine", "engine.order('Unobtainium')", "KnowplanError", "unobtainium"),
    _code("order_unknown_place", "engine", "engine.order('CoffeeCan', to='nowhere_1')", "KnowplanError", "nowhere_1"),
    _code("order_priority", "engine", "engine.order('CoffeeCan', priority=-5)", "OptionError", "priority"),
    _code("order_not_text", "engine", "engine.order(42)", "KnowplanError", "42"),
    _code("goal_contradictory", "run",
          "engine.post_goal('(and (on coffee_can_1 counter_1) (on coffee_can_1 display_1))')\n"
          "report = engine.run(until_idle=False)\n"
          "assert not report.success and len(report.actions) == 0, (report.success, len(report.actions))",
          "ok", ""),
]

ENGINE_OPTIONS = [
    _code(f"seed_{name}", "plain", f"from knowplan.engine import Engine\nEngine('grocery', seed={value})", "OptionError", "seed")
    for name, value in (("text", "'abc'"), ("none", "None"), ("negative", "-1"), ("fraction", "1.7"), ("bool", "True"),
                        ("huge", "2**70"))
] + [
    _code("engine_scene_int", "plain", "from knowplan.engine import Engine\nEngine(123)", "KnowplanError", "scene"),
    _code("engine_planner_int", "plain", "from knowplan.engine import Engine\nEngine('grocery', planner=123)",
          "KnowplanError", "planner"),
    _code("engine_motion_none", "plain", "from knowplan.engine import Engine\nEngine('grocery', motion=None)",
          "KnowplanError", "motion"),
    _code("engine_mode", "plain", "from knowplan.engine import Engine\nEngine('grocery', mode='fast')", "OptionError", "mode"),
    _code("engine_planner_unknown", "plain", "from knowplan.engine import Engine\nEngine('grocery', planner='no-such')",
          "BackendError", "no-such"),
    _code("engine_motion_unknown", "plain", "from knowplan.engine import Engine\nEngine('grocery', motion='NoSuchRRT')",
          "BackendError", "nosuchrrt"),
    _code("faults_probability_range", "plain",
          "from knowplan.engine import Engine\nEngine('grocery', faults={'grasp_slip_probability': 7.5})",
          "FaultConfigError", "grasp_slip_probability"),
    _code("faults_probability_text", "plain",
          "from knowplan.engine import Engine\nEngine('grocery', faults={'grasp_slip_probability': 'often'})",
          "FaultConfigError", "grasp_slip_probability"),
    _code("faults_unknown_field", "plain", "from knowplan.engine import Engine\nEngine('grocery', faults={'gremlins': 1})",
          "FaultConfigError", "gremlins"),
    _code("faults_not_mapping", "plain", "from knowplan.engine import Engine\nEngine('grocery', faults='often')",
          "KnowplanError", "faults"),
    _code("tmi_budget_negative", "plain",
          "from knowplan.engine import Engine\nEngine('grocery', tmi_params={'max_checks_per_action': -1})",
          "KnowplanError", "max_checks_per_action"),
    _code("tmi_budget_zero", "plain",
          "from knowplan.engine import Engine\nEngine('grocery', tmi_params={'max_checks_per_query': 0})",
          "KnowplanError", "max_checks_per_query"),
    _code("tmi_unknown_field", "plain",
          "from knowplan.engine import Engine\nEngine('grocery', tmi_params={'time_limit_per_action': 5})",
          "KnowplanError", "time_limit_per_action"),
    _code("tmi_missing_file", "plain",
          "from knowplan.engine import Engine\nEngine('grocery', tmi_params=str(tmp / 'nope.yaml'))",
          "KnowplanError", "nope.yaml"),
    _code("report_parent_is_file", "plain",
          "from knowplan.engine import Engine\nEngine('grocery', report_path=files['a_file'] + '/run.jsonl')",
          "ReportError", "plain.txt"),
    _code("report_is_directory", "plain", "from knowplan.engine import Engine\nEngine('grocery', report_path=files['a_dir'])",
          "ReportError", "a_dir"),
    _code("snapshots_is_file", "plain", "from knowplan.engine import Engine\nEngine('grocery', snapshots=files['a_file'])",
          "ReportError", "plain.txt"),
    _code("plan_and_execute_goal_int", "plain",
          "import knowplan\nknowplan.plan_and_execute(42, scene='grocery')", "DomainError", "42"),
]

_REPORT = (
    "from knowplan.report import ExecutionReport, ActionRecord\n"
    "from planners.actions import Action\n"
    "def good_report(n=5):\n"
    "    r = ExecutionReport(goal='g', scene='s', seed=1)\n"
    "    path = r.save(tmp / 'good.jsonl')\n"
    "    for i in range(n):\n"
    "        r.add_action(ActionRecord(index=i, goal='g', action=f'A{i}', name='MoveBase', args=['robot_1'],\n"
    "                                  annotation='', success=True))\n"
    "    r.finish(success=True, status='SUCCESS')\n"
    "    return path.read_text().splitlines()\n"
    "lines = good_report()\n"
)


def _report(id: str, body: str, expect: str, contains: str) -> Case:
    return Case(id, "plain", expect, contains, _REPORT + body)


REPORTS = [
    _report("report_binary", "ExecutionReport.load(files['binary'])", "ReportError", "binary.yaml"),
    _report("report_directory", "ExecutionReport.load(files['a_dir'])", "ReportError", "a_dir"),
    _report("report_missing", "ExecutionReport.load(tmp / 'nope.jsonl')", "ReportError", "nope.jsonl"),
    _report("report_plain_text", "ExecutionReport.load(files['a_file'])", "ReportError", "plain.txt"),
    _report("report_other_json", "ExecutionReport.load(write('o.jsonl', '{\"a\": 1}\\n'))", "ReportError", "o.jsonl"),
    _report("report_empty", "ExecutionReport.load(files['empty'])", "ReportError", "empty"),
    _report("report_corrupt_line_kept", "lines[2] = '{corrupt'\nr = ExecutionReport.load(write('c.jsonl', '\\n'.join(lines)))\n"
            "assert (len(r.actions), r.status) == (4, 'SUCCESS'), (len(r.actions), r.status)", "ok", ""),
    _report("report_corrupt_line_strict", "lines[2] = '{corrupt'\n"
            "ExecutionReport.load(write('c.jsonl', '\\n'.join(lines)), strict=True)", "ReportError", "line 3"),
    _report("report_bom", "r = ExecutionReport.load(write('b.jsonl', '\\ufeff' + '\\n'.join(lines)))\n"
            "assert (len(r.actions), r.status) == (5, 'SUCCESS'), (len(r.actions), r.status)", "ok", ""),
    _report("report_torn_last_line", "text = '\\n'.join(lines)[:-7]\nr = ExecutionReport.load(write('t.jsonl', text))\n"
            "assert (len(r.actions), r.status) == (5, 'INTERRUPTED'), (len(r.actions), r.status)", "ok", ""),
    _report("report_success_text", "lines[-1] = lines[-1].replace('\"success\": true', '\"success\": \"yes\"')\n"
            "ExecutionReport.load(write('y.jsonl', '\\n'.join(lines)), strict=True)", "ReportError", "success"),
    _report("report_json_list_line", "lines.insert(2, '[1, 2, 3]')\n"
            "ExecutionReport.load(write('l.jsonl', '\\n'.join(lines)), strict=True)", "ReportError", "line 3"),
    _report("report_unknown_field", "lines[1] = lines[1][:-1] + ', \"colour\": 1}'\n"
            "ExecutionReport.load(write('u.jsonl', '\\n'.join(lines)), strict=True)", "ReportError", "colour"),
    _report("report_header_without_keys", "lines[0] = '{\"type\": \"header\"}'\n"
            "ExecutionReport.load(write('h.jsonl', '\\n'.join(lines)), strict=True)", "ReportError", "line 1"),
    _report("report_deep_json", "lines.insert(1, '[' * 100000 + ']' * 100000)\n"
            "ExecutionReport.load(write('d.jsonl', '\\n'.join(lines)), strict=True)", "ReportError", "line 2"),
    _report("report_save_dev_full", "ExecutionReport().save('/dev/full')", "ReportError", "/dev/full"),
    _report("report_save_parent_file", "ExecutionReport().save(files['a_file'] + '/r.jsonl')", "ReportError", "plain.txt"),
]

CLI = [
    _cli("cli_seed_negative", ("plan", "grocery", GOAL, "--seed", "-1"), "usage", "seed"),
    _cli("cli_seed_text", ("plan", "grocery", GOAL, "--seed", "abc"), "usage", "seed"),
    _cli("cli_bench_path", ("bench", "../../benchmarks/motion.py"), "BackendError", "benchmark"),
    _cli("cli_bench_absolute", ("bench", "{a_file}"), "BackendError", "benchmark"),
    _cli("cli_bench_unknown", ("bench", "no_such_bench"), "BackendError", "no_such_bench"),
    _cli("cli_query_syntax", ("query", "grocery", "on_physical(X"), "QueryError", "on_physical"),
    _cli("cli_query_unknown", ("query", "grocery", "shell(ls)"), "QueryError", "shell"),
    _cli("cli_query_scene_missing", ("query", "no_such_store", "on_physical(X, Y)"), "SceneError", "no_such_store"),
    _cli("cli_plan_scene_binary", ("plan", "{binary}", GOAL), "SceneError", "binary.yaml"),
    _cli("cli_plan_scene_dir", ("plan", "{a_dir}", GOAL), "SceneError", "a_dir"),
    _cli("cli_plan_furniture_goal", ("plan", "grocery", "(on counter_1 display_1)"), "DomainError", "counter_1"),
    _cli("cli_plan_garbage_goal", ("plan", "grocery", "((((("), "DomainError", "goal"),
    _cli("cli_report_parent_file", ("plan", "grocery", GOAL, "--report", "{a_file}/r.jsonl"), "ReportError", "plain.txt"),
    _cli("cli_report_dir", ("plan", "grocery", GOAL, "--report", "{a_dir}"), "ReportError", "a_dir"),
    _cli("cli_report_dev_full", ("plan", "grocery", GOAL, "--report", "/dev/full"), "ReportError", "/dev/full"),
    _cli("cli_snapshots_file", ("plan", "grocery", GOAL, "--snapshots", "{a_file}"), "ReportError", "plain.txt"),
    _cli("cli_planner_unknown", ("plan", "grocery", GOAL, "--planner", "no-such"), "BackendError", "no-such"),
    _cli("cli_motion_unknown", ("plan", "grocery", GOAL, "--motion", "NoSuchRRT"), "BackendError", "nosuchrrt"),
    _cli("cli_demo_unknown_scene", ("demo", "no_such_store"), "SceneError", "no_such_store"),
    _cli("cli_mode_unknown", ("plan", "grocery", GOAL, "--mode", "fast"), "usage", "mode"),
]

# Spoken commands and the Test Action Bank: nothing of the text reaches SQL or Prolog.
_BANK = "from tab.bank import TestActionBank\n"
INJECTION = "'); DROP TABLE tasks; --"
COMMANDS = [
    _code("command_empty", "plain", "from tab import classify\nclassify('')", "CommandError", "empty"),
    _code("command_10000_chars", "plain", "from tab import classify\nclassify('bring ' * 2000)", "CommandError", "300"),
    _code("command_sql", "plain", f"from tab import classify\nclassify({INJECTION!r})", "CommandError", "character"),
    _code("command_prolog", "plain", "from tab import classify\nclassify('bring X), shell(rm')", "CommandError", "character"),
    _code("command_not_english", "plain", "from tab import classify\nr = classify('bitte gib mir den kaffee')\n"
          "assert r.category == 'unclassified' and r.reason, r", "ok", ""),
    _code("bank_plain_text_file", "plain", _BANK + "TestActionBank(files['a_file'])", "TabDatabaseCorrupt", "plain.txt"),
    _code("bank_missing_file", "plain", _BANK + "TestActionBank(str(tmp / 'none.sqlite'))", "TabDatabaseMissing", "--init"),
    _code("bank_injection_name", "plain", _BANK + "b = TestActionBank(str(tmp / 'b.sqlite'), init=True)\n"
          f"b.teach({INJECTION!r}, 'food', category='pass')\n"
          f"assert b.path({INJECTION!r}, category='pass')[-1] == {INJECTION!r}\nassert len(b.tasks()) > 50",
          "ok", ""),
    _cli("cli_tab_corrupt_db", ("tab", "path", "pizza", "--db", "{a_file}"), "TabDatabaseCorrupt", "plain.txt"),
]

CASES: list[Case] = SCENE_FILES + QUERIES + GOALS + ENGINE_OPTIONS + REPORTS + CLI + COMMANDS
CASES_BY_ID = {case.id: case for case in CASES}
assert len(CASES_BY_ID) == len(CASES), "case ids must be unique"
