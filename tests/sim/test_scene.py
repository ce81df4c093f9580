"""Scene files: the shipped scenes and a dozen broken ones."""

import copy

import pytest
import yaml

from core.errors import SceneError
from sim.scene import load_scene
from sim.scene.reader import parse_scene_yaml
from core.paths import SCENES_DIR


def test_grocery_layout_matches_the_paper_store():
    scene = load_scene("grocery")
    assert {f.id for f in scene.furniture} == {"counter_1", "display_1", "storage_1"}
    assert 15 <= len(scene.items) <= 30
    display_coffee = [i for i in scene.items_on("display_1") if i.cls == "CoffeeCan"]
    assert [i.id for i in display_coffee] == ["coffee_can_1"]
    coffee = scene.item_by_id("coffee_can_1")
    assert coffee.placement.level == 1 and coffee.placement.offset[0] > 0      # middle level, front row
    assert any(i.cls == "CoffeeCan" for i in scene.items_on("storage_1"))
    storage_only = {i.cls for i in scene.items_on("storage_1")} - {i.cls for i in scene.items_on("display_1")}
    assert storage_only                                                         # replenishment targets
    assert coffee.believed_at == "display_1"                                    # default: where it stands
    assert scene.item_world_pose("coffee_can_1").position == pytest.approx((0.09, 0.0, 0.80 + 0.065))
    assert scene.robot.model == "mobile_panda"


def test_tabletop_has_a_fixed_arm_eight_items_and_a_basket():
    scene = load_scene("tabletop_clutter")
    assert scene.robot.model == "fixed_panda"
    assert len(scene.items) == 8
    assert scene.furniture_by_id("basket_1").cls == "Basket"
    target = scene.item_world_pose("coffee_can_1")
    others = [scene.item_world_pose(i) for i in scene.items if i.id != "coffee_can_1"]
    assert target.position[0] >= max(o.position[0] for o in others) - 1e-6    # the back row, seen from the robot


def test_unknown_scene_lists_the_available_ones():
    with pytest.raises(SceneError, match="available: .*grocery.*tabletop_clutter"):
        load_scene("no_such_scene")


def _grocery():
    return parse_scene_yaml((SCENES_DIR / "grocery.yaml").read_text())


def _set(data, path, value):
    target = data
    for key in path[:-1]:
        target = target[key]
    if value is _DELETE:
        del target[path[-1]]
    else:
        target[path[-1]] = value


_DELETE = object()
BROKEN = [
    (("items", 3, "size"), [0.1, -2], r"items\[3\]\.size: expected 3 positive numbers, got \[0.1, -2\]"),
    (("items", 0, "shape"), "sphere", r"items\[0\]\.shape"),
    (("items", 1, "cls"), "Teapot", r"items\[1\]\.cls: expected an item class"),
    (("furniture", 1, "cls"), "Fridge", r"furniture\[1\]\.cls: expected a furniture class"),
    (("items", 2, "mass"), -1, r"items\[2\]\.mass"),
    (("items", 4, "placement", "on"), "shelf_9", r"items\[4\]\.placement\.on: expected a furniture id"),
    (("items", 5, "placement", "level"), 7, r"items\[5\]\.placement\.level: expected 0\.\.2"),
    (("items", 6, "id"), "cookie_box_1", r"items\[6\]\.id: duplicate id 'cookie_box_1'"),
    (("items", 7, "placement", "offset"), [0.09, 0.0], r"items\[7\]: snack_can_2 overlaps coffee_can_1"),
    (("items", 0, "placement", "offset"), [0.09, 0.49], r"items\[0\]\.placement: soup_can_1 sticks out of display_1"),
    (("robot", "model"), "pr2", r"robot\.model: expected a robot model"),
    (("furniture", 1, "levels"), [0.8, 0.45], r"furniture\[1\]\.levels: expected one or more increasing"),
    (("items", 2, "colour"), [2, 0, 0], r"items\[2\]\.colour"),
    (("items", 3, "placement"), _DELETE, r"items\[3\]: .*exactly one of 'placement'"),
    (("items", 0, "sizes"), [0.1, 0.1, 0.1], r"items\[0\]\.sizes: Extra inputs"),
    (("items", 8, "believed_at"), "fridge_1", r"items\[8\]\.believed_at: expected a furniture id"),
]


@pytest.mark.parametrize("path, value, message", BROKEN, ids=[".".join(map(str, b[0])) for b in BROKEN])
def test_broken_scene_names_file_field_and_expectation(tmp_path, path, value, message):
    data = copy.deepcopy(_grocery())
    _set(data, path, value)
    broken = tmp_path / "broken.yaml"
    broken.write_text(yaml.safe_dump(data))
    with pytest.raises(SceneError, match=r"scene broken\.yaml: .*" + message):
        load_scene(broken)


def test_too_tall_item_does_not_fit_under_the_board(tmp_path):
    data = _grocery()
    data["items"][0]["size"] = [0.07, 0.07, 0.5]
    broken = tmp_path / "tall.yaml"
    broken.write_text(yaml.safe_dump(data))
    with pytest.raises(SceneError, match=r"items\[0\]\.placement: soup_can_1 .* does not fit under the board"):
        load_scene(broken)


def test_null_believed_at_means_unknown(tmp_path):
    data = _grocery()
    data["items"][0]["believed_at"] = None
    path = tmp_path / "unknown.yaml"
    path.write_text(yaml.safe_dump(data))
    assert load_scene(path).items[0].believed_at is None
