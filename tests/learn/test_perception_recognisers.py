"""Each recogniser alone on purpose-built clouds (evaluation.clouds): a box has one top
surface and one base, a ring has a hole, a rail has pegs; the pipeline's named errors."""

import numpy as np
import pytest

from core.errors import BackendError, PerceptionError
from evaluation import clouds as C
from perception import (DepthView, PerceptionParams, Recognisers, cloud_from_view, preprocess,
                        recognise_features, recognise_relations, segment)
from perception import features as F
from perception import relations as R

P = PerceptionParams()


def one_object(boxes, **placement):
    points = np.concatenate([C.shape_cloud(boxes, noise_m=0.001, **placement), C.plane_cloud()])
    objects = segment(preprocess(points, P), P)
    assert len(objects) == 1
    return objects[0]


def test_box_has_one_top_surface_and_one_base():
    box = one_object(C.solid_box(0.2, 0.15, 0.1), yaw=0.4)
    (top,) = F.surface(box, P)
    (bottom,) = F.base(box, P)
    assert top.center[2] == pytest.approx(0.1, abs=0.005)
    assert sorted(top.bbox.extents[:2]) == pytest.approx([0.15, 0.2], abs=0.01)
    assert bottom.center[2] < 0.01
    assert F.hole(box, P) == [] and F.peg(box, P) == []


def test_ring_has_a_hole_and_no_surface():
    ring = one_object(C.square_ring(outer=0.1, bar=0.012), yaw=1.0, position=(0.1, 0.0, 0.0))
    (hole,) = F.hole(ring, P)
    assert hole.center == pytest.approx([0.1, 0.0, 0.05], abs=0.01)
    assert sorted(hole.bbox.extents)[1:] == pytest.approx([0.076, 0.076], abs=0.012)
    assert F.surface(ring, P) == [] and F.peg(ring, P) == []


def test_mug_handle_is_a_hole_and_its_open_top_no_surface():
    cup = one_object(C.mug())
    assert len(F.hole(cup, P)) >= 1
    assert F.surface(cup, P) == []


def test_rail_has_three_pegs_pointing_out():
    rail = one_object(C.peg_rail(pegs=3), yaw=0.3)
    pegs = F.peg(rail, P)
    assert len(pegs) == 3
    direction = np.array([np.cos(0.3), np.sin(0.3), 0.0])
    for peg in pegs:
        assert abs(peg.bbox.rotation[:, 0] @ direction) > 0.95
        assert peg.center[2] == pytest.approx(0.266, abs=0.01)
        assert peg.attributes["length_m"] >= 0.07


def test_relations_of_a_stack_and_a_hang():
    box = one_object(C.solid_box(0.2, 0.15, 0.1))
    can_points = C.shape_cloud(C.solid_box(0.06, 0.06, 0.12), position=(0.0, 0.0, 0.1))
    from perception import object_entity
    can = object_entity(can_points, None, "o1")
    (surface,) = F.surface(box, P)
    (can_base,) = F.base(can, P)
    (can_centre,) = F.mass_center(can, P)
    assert R.touching(can_base, surface, P) and R.above(can_centre, surface, P)
    assert not R.above(can_base, surface, P) and not R.below(can_centre, surface, P)
    assert R.below(surface, can_centre, P)


def test_peg_inside_hole_of_a_hanging_ring():
    rail = one_object(C.peg_rail(pegs=1))
    (peg,) = F.peg(rail, P)
    from perception import object_entity
    # the ring hangs on the peg: its aperture's top edge rests on the peg, its plane across the peg
    ring_boxes = C.square_ring(outer=0.1, bar=0.012)
    ring = object_entity(C.shape_cloud(ring_boxes, position=(0.06, 0.0, 0.26 + 0.006 + 0.012 - 0.1), yaw=np.pi / 2),
                         None, "o1")
    (hole,) = F.hole(ring, P)
    (centre,) = F.mass_center(ring, P)
    assert R.inside(peg, hole, P) and not R.inside(hole, peg, P)
    assert R.below(hole, peg, P) and R.below(centre, peg, P)


def test_registry_switches_recognisers_off_by_name_and_names_unknown_ones():
    chosen = Recognisers.all().without("peg", "inside")
    assert "peg" not in chosen.features and "inside" not in chosen.relations
    with pytest.raises(BackendError, match="known: .*hole"):
        Recognisers.all().without("handle")
    box = one_object(C.solid_box(0.2, 0.15, 0.1))
    kinds = {f.type for f in recognise_features([box], Recognisers.named(["surface", "base"]), P)}
    assert kinds == {"surface", "base"}
    assert recognise_relations(recognise_features([box], chosen, P), chosen, P) == []   # one object: no pairs


def test_empty_and_all_plane_clouds_are_named_errors():
    with pytest.raises(PerceptionError, match="empty"):
        preprocess(np.zeros((0, 3)), P)
    with pytest.raises(PerceptionError, match="all support plane"):
        preprocess(C.plane_cloud(), P)


def test_depth_view_back_projects_and_drops_background():
    import pybullet as p
    client = p.connect(p.DIRECT)
    try:
        view = p.computeViewMatrix([0, 0, 1], [0, 0, 0], [1, 0, 0], physicsClientId=client)
        projection = p.computeProjectionMatrixFOV(60, 1.0, 0.1, 5.0, physicsClientId=client)
        depth = np.ones((8, 8))
        # depth-buffer value of a point 1 m in front (z = 0): OpenGL's non-linear mapping
        near, far, distance = 0.1, 5.0, 1.0
        depth[2:6, 2:6] = (far + near - 2 * near * far / distance) / (far - near) / 2 + 0.5
        points = cloud_from_view(DepthView(depth, view, projection))
    finally:
        p.disconnect(client)
    assert len(points) == 16
    assert points[:, 2] == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize("loop_w, loop_h, yaw", [(0.064, 0.065, 0.3), (0.07, 0.075, 1.2), (0.067, 0.07, -0.5),
                                                   (0.065, 0.072, 2.2)])
def test_a_holes_extent_is_its_apertures_not_a_cell_short(loop_w, loop_h, yaw):
    # a tag's loop (issue 27): the empty cells alone fell short of the aperture by about a
    # cell (6 mm), and a peg resting on the aperture's top edge was not inside the hole
    from evaluation.demos import loop_tag
    tag = one_object(loop_tag(0.05, 0.2, loop_w, loop_h), yaw=yaw, position=(0.1, 0.0, 0.0))
    (hole,) = F.hole(tag, P)
    aperture = sorted([loop_w - 2 * 0.01, loop_h - 0.01])
    assert sorted(hole.bbox.extents)[1:] == pytest.approx(aperture, abs=0.0035)


def test_a_peg_resting_on_the_top_edge_of_a_hole_seen_a_little_short_is_inside_it():
    # the hole's plane is x-z (its normal y, along the peg); its aperture 5 cm square as seen
    from perception import BBox, Entity
    hole = Entity("hole", "o1.hole0", BBox(np.array([0.0, 0.0, 0.0]), np.eye(3), np.array([0.05, 0.02, 0.05])),
                  np.zeros((0, 3)))

    def peg_at(z):
        return Entity("peg", "o0.peg0", BBox(np.array([0.0, 0.0, z]), np.eye(3), np.array([0.012, 0.09, 0.012])),
                      np.zeros((0, 3)))
    # resting on the aperture's top edge, its centre a few millimetres above the top the cells
    # made of it (a cell short, a peg's lip on its bounding box): inside, with the footprint's slack
    assert R.inside(peg_at(0.025 + 0.006), hole, P)
    assert not R.inside(peg_at(0.025 + P.relation_margin_m + 0.005), hole, P)
