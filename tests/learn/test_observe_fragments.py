"""Tracking a demonstration on purpose-built clouds: a moved object put against a still one, when
the after views see a face of the still object the before views did not (it is left over from
the still object's claim and must not join the moved object), and when they see a moved object
in two pieces (the piece apart must still join it)."""

import numpy as np

from learn.observe import shape_of, track

STEP = 0.003


def face(corner, u, v):
    """Points on the rectangle corner + s*u + t*v, s, t in [0, 1], every STEP."""
    corner, u, v = (np.asarray(a, float) for a in (corner, u, v))
    s = np.arange(0.0, np.linalg.norm(u) + 1e-9, STEP) / np.linalg.norm(u)
    t = np.arange(0.0, np.linalg.norm(v) + 1e-9, STEP) / np.linalg.norm(v)
    ss, tt = np.meshgrid(s, t)
    return corner + ss.reshape(-1, 1) * u + tt.reshape(-1, 1) * v


def box(centre, size, faces=("top", "-x", "+x", "-y", "+y")):
    """The named faces of an axis-aligned box standing on z = 0 (its bottom is never seen)."""
    (cx, cy), (sx, sy, sz) = centre, size
    x0, y0 = cx - sx / 2, cy - sy / 2
    make = {"top": lambda: face((x0, y0, sz), (sx, 0, 0), (0, sy, 0)),
            "-x": lambda: face((x0, y0, 0), (0, sy, 0), (0, 0, sz)),
            "+x": lambda: face((x0 + sx, y0, 0), (0, sy, 0), (0, 0, sz)),
            "-y": lambda: face((x0, y0, 0), (sx, 0, 0), (0, 0, sz)),
            "+y": lambda: face((x0, y0 + sy, 0), (sx, 0, 0), (0, 0, sz))}
    return np.vstack([make[name]() for name in faces])


TABLE = face((-0.4, -0.4, 0.0), (0.8, 0, 0), (0, 0.8, 0))
BOARD = ((0.0, 0.0), (0.1, 0.1, 0.3))          # the still object
BLOCK = (0.06, 0.06, 0.1)                      # the moved one
BLOCK_AFTER = (0.05 + 0.03, 0.0)               # against the board's +x face


def test_a_still_objects_newly_seen_face_does_not_join_the_moved_object_against_it():
    # the board's -x face is hidden in the before views and seen in the after views
    before = np.vstack([TABLE, box(*BOARD, faces=("top", "+x", "-y", "+y")), box((0.25, 0.2), BLOCK)])
    # the board's +x face is behind the block now, the block's -x face against the board
    after = np.vstack([TABLE, box(*BOARD, faces=("top", "-x", "-y", "+y")),
                       box(BLOCK_AFTER, BLOCK, faces=("top", "+x", "-y", "+y"))])
    tracked = track(before, after)
    assert len(tracked.before) == 2 and len(tracked.moved) == 1
    block = next(o for o in tracked.after if o.id == tracked.moved[0])
    # the block alone: its size and place, none of the board's face 5 cm beyond it
    assert np.all(block.points[:, 0] > 0.045), block.points[:, 0].min()
    assert np.allclose(shape_of(block.points), sorted(BLOCK, reverse=True), atol=0.012)
    middle = (block.points[:, :2].min(axis=0) + block.points[:, :2].max(axis=0)) / 2
    assert np.allclose(middle, BLOCK_AFTER, atol=0.01), middle


def test_a_piece_of_the_moved_object_seen_apart_still_joins_it():
    # a block with a thin post on top, joined by a bar the after views do not see
    stand = (0.25, 0.2)
    post = lambda c: face((c[0] - 0.01, c[1] + 0.06, 0.1), (0.02, 0, 0), (0, 0, 0.1))
    bar = lambda c: face((c[0] - 0.01, c[1], 0.1), (0.02, 0, 0), (0, 0.06, 0))
    before = np.vstack([TABLE, box(*BOARD), box(stand, BLOCK), bar(stand), post(stand)])
    moved = (-0.2, -0.2)
    after = np.vstack([TABLE, box(*BOARD), box(moved, BLOCK), post(moved)])
    tracked = track(before, after)
    assert len(tracked.moved) == 1
    block = next(o for o in tracked.after if o.id == tracked.moved[0])
    # the post (5.5 cm from the block, 25 cm from the board) is part of it
    assert block.points[:, 2].max() > 0.18 and block.points[:, 1].max() > moved[1] + 0.055


def test_a_face_resting_on_a_still_object_stays_the_moved_objects():
    # a block put on the board's top: its sides come down to the board's top face, their
    # lowest centimetre as near the board's before-points as its own top is, but at right
    # angles to it (a loop's bar on a peg lost its middle so, and with it its hole)
    top = BOARD[1][2]
    before = np.vstack([TABLE, box(*BOARD), box((0.25, 0.2), BLOCK)])
    on_board = box(BOARD[0], BLOCK, faces=("top", "-x", "+x", "-y", "+y")) + [0.0, 0.0, top]
    after = np.vstack([TABLE, box(*BOARD), on_board])
    tracked = track(before, after)
    assert len(tracked.moved) == 1
    block = next(o for o in tracked.after if o.id == tracked.moved[0])
    # its lowest voxels within a voxel of the board top (a still object claiming them: 1 cm up)
    assert block.points[:, 2].min() < top + 0.007, block.points[:, 2].min() - top

