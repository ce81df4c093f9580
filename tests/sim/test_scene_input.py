"""Hostile and broken scene input: every case is a SceneError naming the file, the
field and what was expected; never a raw exception, a hang or a message of megabytes."""

import math
import re

import pytest
import yaml

from core.errors import SceneError
from core.paths import SCENES_DIR
from sim.generate.big import many_item_scene
from sim.scene import MAX_ITEMS, load_scene, scene_from_dict
from sim.scene.fields import MAX_ID_CHARS, MAX_MAGNITUDE, check_id
from sim.scene.reader import MAX_DEPTH, MAX_FILE_BYTES, MAX_NODES, parse_scene_yaml

BASE = """\
name: t
robot: {model: mobile_panda, base: {x: -1.0, y: 0.0, yaw: 0.0}}
furniture:
  - {id: shelf_a, cls: Shelf, pose: {x: 0.0, y: 0.0, yaw: 0.0}, size: [0.4, 1.0, 1.55], levels: [0.45, 0.8, 1.15]}
items:
  - {id: box_a, cls: CookieBox, shape: box, size: [0.05, 0.05, 0.1], mass: 0.2,
     placement: {on: shelf_a, level: 1, offset: [0.0, 0.0]}}
"""
MAX_MESSAGE_CHARS = 5000


def variant(*replacements: tuple[str, str]) -> str:
    text = BASE
    for old, new in replacements:
        assert old in text, old
        text = text.replace(old, new)
    return text


def load_text(tmp_path, text: str | bytes, name: str = "hostile.yaml"):
    path = tmp_path / name
    path.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8", "surrogatepass"))
    return load_scene(path)


def refused(tmp_path, text, name: str = "hostile.yaml") -> str:
    with pytest.raises(SceneError) as caught:
        load_text(tmp_path, text, name)
    message = str(caught.value)
    assert len(message) < MAX_MESSAGE_CHARS, message[:300]
    assert name in message
    return message


def test_the_base_scene_is_valid(tmp_path):
    scene = load_text(tmp_path, BASE)
    assert [i.id for i in scene.items] == ["box_a"]


CASES = [
    ("empty file", "", "the file is empty"),
    ("only a comment", "# nothing here\n", "the file is empty"),
    ("list at top level", "- a\n- b\n", "expected a mapping at the top level"),
    ("scalar at top level", "just words\n", "expected a mapping at the top level"),
    ("items null", variant(("items:\n  - {id: box_a", "items: null\nx_items:\n  - {id: box_a")), "items"),
    ("items a string", "name: t\nrobot: {model: mobile_panda, base: {x: 0, y: 0}}\nfurniture: []\nitems: lots\n",
     "items: Input should be a valid list"),
    ("furniture a mapping", "name: t\nrobot: {model: mobile_panda, base: {x: 0, y: 0}}\nfurniture: {a: 1}\n",
     "furniture: Input should be a valid list"),
    ("bool mass", variant(("mass: 0.2", "mass: true")), "items[0].mass: expected a number, got True"),
    ("bool pose x", variant(("base: {x: -1.0", "base: {x: false")), "robot.base.x: expected a number, got False"),
    ("bool level", variant(("level: 1", "level: true")), "items[0].placement.level: expected an integer"),
    ("bool in size", variant(("size: [0.05, 0.05, 0.1]", "size: [true, 0.05, 0.1]")),
     "items[0].size: expected 3 positive numbers"),
    ("bool board", variant(("levels: [0.45, 0.8, 1.15]}", "levels: [0.45, 0.8, 1.15], board: true}")),
     "furniture[0].board: expected a number"),
    ("string number", variant(("mass: 0.2", "mass: '0.2'")), "items[0].mass: expected a number, got '0.2'"),
    ("nan pose", variant(("base: {x: -1.0", "base: {x: .nan")), "robot.base.x: expected a finite number"),
    ("inf yaw", variant(("yaw: 0.0}, size", "yaw: -.inf}, size")), "furniture[0].pose.yaw: expected a finite number"),
    ("nan level", variant(("levels: [0.45, 0.8", "levels: [.nan, 0.8")), "furniture[0].levels[0]: expected a finite"),
    ("inf level", variant(("0.8, 1.15]", "0.8, .inf]")), "furniture[0].levels[2]: expected a finite number"),
    ("nan offset", variant(("offset: [0.0, 0.0]", "offset: [.nan, 0.0]")), "items[0].placement.offset: expected 2"),
    ("huge coordinate", variant(("base: {x: -1.0", "base: {x: 1.0e+308")), "magnitude at most"),
    ("huge int coordinate", variant(("base: {x: -1.0", "base: {x: " + "9" * 400)), "magnitude at most"),
    ("inf size", variant(("size: [0.05, 0.05, 0.1]", "size: [0.05, 0.05, .inf]")), "expected a finite number"),
    ("negative size", variant(("size: [0.05, 0.05, 0.1]", "size: [0.05, -0.05, 0.1]")),
     "items[0].size: expected 3 positive numbers, got [0.05, -0.05, 0.1]"),
    ("zero mass", variant(("mass: 0.2", "mass: 0")), "items[0].mass: Input should be greater than 0"),
    ("board thicker than the shelf", variant(("levels: [0.45, 0.8, 1.15]}", "levels: [0.45, 0.8, 1.15], board: 0.3}")),
     "board: 0.3 m is too thick"),
    ("board as thick as the level gap", variant(("size: [0.4, 1.0, 1.55], levels: [0.45, 0.8, 1.15]}",
                                                 "size: [0.4, 1.0, 1.55], levels: [0.45, 0.5, 1.15], board: 0.05}")),
     "level spacing"),
    ("duplicate key", variant(("mass: 0.2,", "mass: 0.2, mass: 0.3,")), "duplicate key 'mass'"),
    ("duplicate top key", BASE + "name: again\n", "duplicate key 'name' (first on line 1)"),
    ("unicode id", variant(("id: box_a", "id: böx")), "items[0].id: expected a snake_case id"),
    ("trailing newline id", variant(("id: box_a", 'id: "box_a\\n"')), "items[0].id: expected a snake_case id"),
    ("surrogate escape", variant(("name: t", 'name: "t\\ud800"')), "not valid YAML"),
    ("long id", variant(("id: box_a", "id: b" + "x" * 10_000)), "at most 100 characters"),
    ("id a number", variant(("id: box_a", "id: 12")), "items[0].id: Input should be a valid string"),
    ("unknown key", variant(("mass: 0.2,", "mass: 0.2, weight: 3,")), "items[0].weight: Extra inputs"),
    ("python tag", variant(("name: t", "name: !!python/object:os.system ls")), "not valid YAML"),
    ("two documents", BASE + "---\nname: u\n", "not valid YAML"),
    ("unclosed flow", "name: [t\n", "not valid YAML"),
    ("tab indentation", "name: t\nrobot:\n\t model: x\n", "not valid YAML"),
    ("nul byte", "name: t\x00\n", "not valid YAML"),
    ("unhashable key", "? [a, b]\n: 1\n", "not valid YAML"),
    ("recursive alias", "a: &a [1, *a]\n", "line 1: an alias refers to a value that contains it"),
    ("class cycle", BASE + "classes: {Aa: {parent: Bb}, Bb: {parent: Aa}}\n", "classes.Aa: its parents lead back"),
    ("class its own parent", BASE + "classes: {Aa: {parent: Aa}}\n", "classes.Aa: its parents lead back"),
    ("robot id not snake_case", variant(("base: {x", "id: 'R 2', base: {x")), "robot.id: expected a snake_case id"),
    ("unknown robot", variant(("mobile_panda", "hal_9000")), "robot.model: expected a robot model"),
    ("camera width bool", BASE + "cameras: {c: {eye: [1, 1, 1], target: [0, 0, 0], width: true}}\n",
     "cameras.c.width: expected an integer"),
    ("camera eye nan", BASE + "cameras: {c: {eye: [.nan, 1, 1], target: [0, 0, 0]}}\n", "cameras.c.eye: expected 3"),
    ("1 MB value", variant(("name: t", "name: t\ndescription: [" + "x" * 1_000_000 + "]")), "description"),
    ("1 MB key", "k" * 1_000_000 + ": 1\n", "not valid YAML"),
    ("1 MB quoted key", "? " + "k" * 1_000_000 + "\n: 1\n", "Extra inputs"),
]


@pytest.mark.parametrize("text, fragment", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_hostile_scene_text_is_a_scene_error(tmp_path, text, fragment):
    assert fragment in refused(tmp_path, text)


def test_binary_file(tmp_path):
    message = refused(tmp_path, bytes(range(256)) * 40, "binary.yaml")
    assert "not UTF-8 text" in message


def test_latin1_file(tmp_path):
    assert "not UTF-8 text (byte 0xe9" in refused(tmp_path, BASE.replace("name: t", "name: caf\xe9").encode("latin-1"))


def test_directory_as_scene(tmp_path):
    (tmp_path / "scenes.yaml").mkdir()
    for given in (tmp_path, tmp_path / "scenes.yaml"):
        with pytest.raises(SceneError, match="is a directory; expected a YAML file"):
            load_scene(given)


@pytest.mark.parametrize("given", ["missing.yaml", "no_such_scene", "bad\x00name", "n" * 5000, "../nowhere/x.yml"])
def test_missing_scene_lists_the_available_ones(tmp_path, given):
    with pytest.raises(SceneError, match="available: .*grocery") as caught:
        load_scene(given)
    assert len(str(caught.value)) < MAX_MESSAGE_CHARS


@pytest.mark.parametrize("given", [None, 3, ["grocery"]])
def test_scene_name_of_the_wrong_type(given):
    with pytest.raises(SceneError, match="expected a scene name or a path"):
        load_scene(given)


def test_file_too_large(tmp_path):
    path = tmp_path / "huge.yaml"
    with path.open("wb") as stream:
        stream.truncate(MAX_FILE_BYTES + 1)  # sparse: no 20 MB written
    with pytest.raises(SceneError, match=f"larger than {MAX_FILE_BYTES:,} bytes"):
        load_scene(path)


@pytest.mark.parametrize("text", ["[" * 20_000, "x: " + "[" * 100 + "]" * 100, "a:\n" + "".join(" " * k + "b:\n" for k in range(1, 2000)),
                                  "x: " + "{a: " * 20_000])
def test_deep_nesting(tmp_path, text):
    assert f"nested deeper than {MAX_DEPTH} levels" in refused(tmp_path, text)


def test_moderate_nesting_is_only_a_field_error(tmp_path):
    message = refused(tmp_path, variant(("name: t", "name: " + "[" * 30 + "]" * 30)))
    assert "name: Input should be a valid string" in message


LOL = ['lol0: &lol0 "lol"'] + [f"lol{k}: &lol{k} [{', '.join([f'*lol{k - 1}'] * 10)}]" for k in range(1, 10)]


def test_billion_laughs(tmp_path):
    text = "\n".join(LOL) + "\n"
    assert len(text) < 1000
    assert f"expands to more than {MAX_NODES:,} values" in refused(tmp_path, text)


def test_small_alias_reuse_is_fine(tmp_path):
    text = variant(("items:", "colours: &c [0.1, 0.2, 0.3]\nitems:"), ("mass: 0.2,", "mass: 0.2, colour: *c,"))
    with pytest.raises(SceneError, match="colours: Extra inputs"):  # aliases work: only the unknown key is wrong
        load_text(tmp_path, text)
    text = variant(("size: [0.05, 0.05, 0.1]", "size: &s [0.05, 0.05, 0.1]"))
    text += "  - {id: box_b, cls: CookieBox, shape: box, size: *s, mass: 0.2, placement: {on: shelf_a, level: 2}}\n"
    assert [i.size for i in load_text(tmp_path, text).items] == [[0.05, 0.05, 0.1]] * 2


def test_five_level_bomb_within_the_budget_is_refused_by_fields_with_a_short_message(tmp_path):
    text = "\n".join(LOL[:6]) + "\n"  # 100,000 values: allowed by the reader, wrong as a scene
    message = refused(tmp_path, text)
    assert "lol5: Extra inputs" in message and "chars)" in message


def test_duplicate_key_names_key_and_lines(tmp_path):
    message = refused(tmp_path, variant(("    placement: {on: shelf_a", "    shape: cylinder, placement: {on: shelf_a")))
    assert "line 7: duplicate key 'shape' (first on line 6)" in message


def test_merge_keys_may_override(tmp_path):
    text = variant(("items:", "defaults: &d {shape: box, mass: 0.3}\nitems:"),
                   ("shape: box, size: [0.05, 0.05, 0.1], mass: 0.2,", "<<: *d, size: [0.05, 0.05, 0.1], mass: 0.2,"))
    assert "duplicate" not in refused(tmp_path, text)  # only the unknown top key 'defaults'


@pytest.mark.parametrize("old, new, path", [
    ("x: -1.0", "x: true", "robot.base.x"), ("y: 0.0, yaw", "y: true, yaw", "robot.base.y"),
    ("yaw: 0.0}}", "yaw: false}}", "robot.base.yaw"), ("pose: {x: 0.0", "pose: {x: true", "furniture[0].pose.x"),
    ("0.8, 1.15]", "true, 1.15]", "furniture[0].levels[1]"), ("mass: 0.2", "mass: true", "items[0].mass"),
    ("level: 1", "level: true", "items[0].placement.level"),
    ("offset: [0.0, 0.0]}", "offset: [0.0, 0.0], yaw: true}", "items[0].placement.yaw"),
])
def test_bool_is_refused_in_every_numeric_field(tmp_path, old, new, path):
    message = refused(tmp_path, variant((old, new)))
    assert f"{path}: expected" in message and ("True" in message or "False" in message), message


def test_ints_still_count_as_floats(tmp_path):
    scene = load_text(tmp_path, variant(("base: {x: -1.0, y: 0.0, yaw: 0.0}", "base: {x: -1, y: 0, yaw: 0}"),
                                        ("mass: 0.2", "mass: 1")))
    assert scene.robot.base.x == -1.0 and isinstance(scene.items[0].mass, float)


@pytest.mark.parametrize("where, value", [("x: -1.0", "x: .nan"), ("x: -1.0", "x: .inf"), ("yaw: 0.0}}\nfurniture", "yaw: .nan}}\nfurniture")])
def test_nan_and_inf_in_the_robot_pose(tmp_path, where, value):
    assert "robot.base" in refused(tmp_path, variant((where, value)))


def test_free_pose_nan_and_bound(tmp_path):
    free = "pose: {x: 0.0, y: 0.0, z: 0.6, yaw: 0.0}"
    text = variant(("placement: {on: shelf_a, level: 1, offset: [0.0, 0.0]}", free))
    assert load_text(tmp_path, text).items[0].pose.z == 0.6
    assert "items[0].pose.z: expected a finite number" in refused(tmp_path, text.replace("z: 0.6", "z: .nan"))
    too_far = text.replace("x: 0.0, y: 0.0, z", f"x: {MAX_MAGNITUDE * 2}, y: 0.0, z")
    assert "items[0].pose.x: expected a number of magnitude at most" in refused(tmp_path, too_far)


def test_every_message_is_short_for_many_bad_items(tmp_path):
    data = many_item_scene(3000)
    for item in data["items"]:
        item["mass"], item["id"] = True, "Bad " + "x" * 200
    with pytest.raises(SceneError) as caught:
        scene_from_dict(data, source="many.yaml")
    message = str(caught.value)
    assert len(message) < MAX_MESSAGE_CHARS and "items[0].mass" in message and "more problems" in message


def test_many_unknown_furniture_references_keep_the_message_short():
    data = many_item_scene(2000)
    for item in data["items"]:
        item["placement"]["on"] = "nowhere"
    with pytest.raises(SceneError, match=r"items\[0\]\.placement\.on: expected a furniture id") as caught:
        scene_from_dict(data, source="many.yaml")
    assert len(str(caught.value)) < MAX_MESSAGE_CHARS


def test_too_many_items():
    data = many_item_scene(10)
    data["items"] = data["items"] * (MAX_ITEMS // 10 + 1)
    with pytest.raises(SceneError, match=f"items: List should have at most {MAX_ITEMS} items"):
        scene_from_dict(data, source="many.yaml")


def test_overlap_found_among_many_items():
    data = many_item_scene(3000)
    data["items"][2500]["placement"] = dict(data["items"][1234]["placement"], offset=[0.0, 0.01])
    data["items"][2500]["placement"]["offset"] = [data["items"][1234]["placement"]["offset"][0],
                                                   data["items"][1234]["placement"]["offset"][1] + 0.01]
    with pytest.raises(SceneError, match=r"items\[2500\]: bench_box_2500 overlaps bench_box_1234 \(items\[1234\]\)"):
        scene_from_dict(data, source="many.yaml")


def test_a_big_free_item_is_compared_with_all():
    data = many_item_scene(500)
    data["items"][-1].pop("placement")
    data["items"][-1].update(size=[5.0, 5.0, 0.1], pose={"x": 0.0, "y": 0.0, "z": 0.35, "yaw": 0.3})
    with pytest.raises(SceneError, match=r"items\[499\]: bench_box_499 overlaps|overlaps bench_box_499"):
        scene_from_dict(data, source="many.yaml")


def test_ten_thousand_items_load(tmp_path):
    path = tmp_path / "many.yaml"
    dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
    path.write_text(yaml.dump(many_item_scene(10_000), Dumper=dumper, sort_keys=False))
    scene = load_scene(path)
    assert len(scene.items) == 10_000 and len({i.id for i in scene.items}) == 10_000
    assert all(math.isfinite(scene.item_world_pose(i).position[2]) for i in scene.items[:50])


def test_lone_surrogates_in_memory():
    data = parse_scene_yaml(BASE)
    data["items"][0]["id"] = "box_\ud800"
    with pytest.raises(SceneError, match=r"items\[0\]\.id: expected a snake_case id"):
        scene_from_dict(data, source="mem.yaml")


@pytest.mark.parametrize("text, fragment", [
    ('name: "t\\ud800"', "lone surrogate"),
    ("[" * 20_000, f"nested deeper than {MAX_DEPTH} levels"),
    ("\n".join(LOL), "expands to more than"),
    ("a: 1\nb: 2\na: 3\n", "line 3: duplicate key 'a' (first on line 1)"),
])
def test_the_pure_python_reader_keeps_the_same_rules(text, fragment):
    with pytest.raises(SceneError, match=re.escape(fragment)):
        parse_scene_yaml(text, pure=True)


def test_both_readers_agree_on_a_shipped_scene():
    text = (SCENES_DIR / "grocery.yaml").read_text()
    assert parse_scene_yaml(text, pure=True) == parse_scene_yaml(text)


def test_a_pile_of_items_on_one_spot_is_refused_at_once():
    data = many_item_scene(5000)
    for item in data["items"]:
        item["placement"] = {"on": "bench_shelf_0", "level": 0, "offset": [0.0, 0.0]}
    with pytest.raises(SceneError, match=r"items\[1\]: bench_box_1 overlaps bench_box_0 .*more problems") as caught:
        scene_from_dict(data, source="pile.yaml")
    assert len(str(caught.value)) < MAX_MESSAGE_CHARS


def test_many_tiny_items_in_one_cell_are_swept_not_paired():
    data = many_item_scene(2)
    big = data["items"][0]
    tiny = [dict(big, id=f"grain_{k}", size=[0.0005, 0.0005, 0.0005],
                 placement={"on": "bench_shelf_0", "level": 0, "offset": [-0.15 + k * 0.0001, 0.5]})
            for k in range(3000)]
    data["items"] = [big, *[dict(big, id=f"box_{k}", placement={"on": "bench_shelf_0", "level": 1 + k % 3,
                                                                 "offset": [0.0, -0.9 + 0.08 * (k // 3)]})
                            for k in range(60)], *tiny]
    assert len(scene_from_dict(data, source="grains.yaml").items) == 3061  # within the 1 mm tolerance: fine
    data["items"][-1].pop("placement")
    data["items"][-1]["pose"] = {"x": 0.0, "y": -0.9 + 0.005, "z": 0.65}  # inside box_0, far bigger than a grain
    with pytest.raises(SceneError, match=r"items\[3060\]: grain_2999 overlaps box_0 \(items\[1\]\)"):
        scene_from_dict(data, source="grains.yaml")


def test_check_id_takes_snake_case_ids_and_names_what_it_refuses():
    assert check_id("coffee_can_1") == "coffee_can_1"
    for bad in ("CoffeeCan", "coffee can", "1can", "a" * (MAX_ID_CHARS + 1)):
        with pytest.raises(ValueError, match="expected a snake_case id"):
            check_id(bad)
