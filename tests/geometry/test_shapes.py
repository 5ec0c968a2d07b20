"""Shapes: containment, analytic volume, bounding boxes, mirror symmetry (DESIGN §2)."""

import math

import numpy as np
import pytest

from fvsph_cli.case import schema
from fvsph_cli.geometry import SHAPES, bounds, contains, volume
from fvsph_cli.geometry.shapes import symmetric


def _pts(*rows):
    out = np.zeros((len(rows), 3))
    for i, row in enumerate(rows):
        out[i, : len(row)] = row
    return out


# (shape, dim, inside points, outside points)
CASES = [
    ({"kind": "segment", "x0": -0.1, "x1": 0.2}, 1, [[-0.1], [0.0], [0.19]], [[-0.11], [0.2]]),
    (
        {"kind": "rectangle", "lo": [-1.0, 0.0], "hi": [1.0, 0.5]},
        2,
        [[0.0, 0.25], [-1.0, 0.0], [0.99, 0.49]],
        [[1.0, 0.2], [0.0, 0.5], [0.0, -0.01], [-1.01, 0.2]],
    ),
    (
        {"kind": "box", "lo": [0.0, 0.0, 0.0], "hi": [1.0, 2.0, 3.0]},
        3,
        [[0.5, 1.0, 1.5], [0.0, 0.0, 0.0], [0.99, 1.99, 2.99]],
        [[1.0, 1.0, 1.0], [0.5, 2.0, 1.0], [0.5, 1.0, -0.1]],
    ),
    (
        {"kind": "circle", "center": [1.0, -1.0], "radius": 0.5},
        2,
        [[1.0, -1.0], [1.49, -1.0], [1.0, -0.51], [1.3, -1.3]],
        [[1.5, -1.0], [1.4, -0.6], [0.0, 0.0]],
    ),
    (
        {"kind": "sphere", "center": [0.0, 0.0, 1.0], "radius": 1.0},
        3,
        [[0.0, 0.0, 1.0], [0.0, 0.0, 0.01], [0.57, 0.57, 1.57]],
        [[0.0, 0.0, 2.0], [0.58, 0.58, 1.58], [0.0, 0.0, -0.01]],
    ),
    (  # the shaped charge: cylinder along z from z = 0
        {
            "kind": "cylinder",
            "base": [0.0, 0.0, 0.0],
            "axis": [0.0, 0.0, 1.0],
            "length": 0.15,
            "radius": 0.04,
        },
        3,
        [[0.0, 0.0, 0.0], [0.039, 0.0, 0.1], [0.028, 0.028, 0.149]],
        [[0.0, 0.0, 0.15], [0.0, 0.0, -1e-9], [0.04, 0.0, 0.1], [0.029, 0.029, 0.05]],
    ),
    (  # slanted cylinder: axis (1, 1, 0) / sqrt 2 from the origin, length 2, radius 0.5
        {
            "kind": "cylinder",
            "base": [0.0, 0.0, 0.0],
            "axis": [2**-0.5, 2**-0.5, 0.0],
            "length": 2.0,
            "radius": 0.5,
        },
        3,
        [[1.0, 1.0, 0.0], [0.3, 0.0, 0.0], [1.0, 1.0, 0.49], [1.4, 1.4, 0.0]],
        [[1.5, 1.5, 0.0], [1.0, 1.0, 0.51], [0.0, -0.1, 0.0], [1.4, 0.6, 0.0]],
    ),
    (  # 2D strip along y of half-width 0.5
        {"kind": "cylinder", "base": [0.0, 1.0], "axis": [0.0, 1.0], "length": 2.0, "radius": 0.5},
        2,
        [[0.0, 1.0], [0.49, 2.99], [-0.49, 2.0]],
        [[0.5, 2.0], [0.0, 3.0], [0.0, 0.99]],
    ),
    (  # the shaped-charge cavity: base radius 0.04 on z = 0, apex at z = 0.1
        {
            "kind": "cone",
            "base": [0.0, 0.0, 0.0],
            "axis": [0.0, 0.0, 1.0],
            "length": 0.1,
            "radius": 0.04,
        },
        3,
        [[0.0, 0.0, 0.0], [0.039, 0.0, 0.0], [0.0, 0.0, 0.099], [0.019, 0.0, 0.05]],
        [[0.0, 0.0, 0.1], [0.021, 0.0, 0.05], [0.0, 0.0, -0.01], [0.03, 0.03, 0.0]],
    ),
    (  # 2D wedge: base [0, 0] half-width 1, apex at (2, 0)
        {"kind": "cone", "base": [0.0, 0.0], "axis": [1.0, 0.0], "length": 2.0, "radius": 1.0},
        2,
        [[0.0, 0.99], [1.0, 0.49], [1.99, 0.0], [0.0, -0.99]],
        [[1.0, 0.51], [2.0, 0.0], [-0.01, 0.0], [0.0, 1.0]],
    ),
]


@pytest.mark.parametrize(("shape", "dim", "inside", "outside"), CASES)
def test_contains_hand_picked_points(shape, dim, inside, outside):
    assert contains(shape, _pts(*inside)).all()
    assert not contains(shape, _pts(*outside)).any()


@pytest.mark.parametrize(("shape", "dim", "inside", "outside"), CASES)
def test_bounds_contain_the_shape_and_are_tight(shape, dim, inside, outside):
    lo, hi = bounds(shape, dim)
    assert lo.shape == hi.shape == (dim,)
    rng = np.random.default_rng(1)
    pad = 0.1 * (hi - lo)
    pts = np.zeros((200_000, 3))
    pts[:, :dim] = rng.uniform(lo - pad, hi + pad, (200_000, dim))
    hit = pts[contains(shape, pts), :dim]
    assert np.all(hit >= lo) and np.all(hit <= hi)
    # tight: the inside points reach within 5 % of each face of the box (cone apexes are thin)
    assert np.all(hit.min(axis=0) - lo < 0.05 * (hi - lo))
    assert np.all(hi - hit.max(axis=0) < 0.05 * (hi - lo))


@pytest.mark.parametrize(("shape", "dim", "inside", "outside"), CASES)
def test_volume_matches_a_monte_carlo_count(shape, dim, inside, outside):
    lo, hi = bounds(shape, dim)
    rng = np.random.default_rng(2)
    pts = np.zeros((400_000, 3))
    pts[:, :dim] = rng.uniform(lo, hi, (400_000, dim))
    estimate = contains(shape, pts).mean() * np.prod(hi - lo)
    assert estimate == pytest.approx(volume(shape, dim), rel=0.01)


@pytest.mark.parametrize(("shape", "dim", "inside", "outside"), CASES)
def test_schema_measure_is_the_geometric_volume(shape, dim, inside, outside):
    keys = {k: v for k, v in shape.items() if k != "kind"}
    assert schema.SHAPE.variant(shape["kind"]).measure(keys) == volume(shape, dim)
    assert dim in schema.SHAPE.variant(shape["kind"]).dims == SHAPES[shape["kind"]].dims


def test_analytic_volumes():
    r, length = 0.04, 0.15
    cyl = {"kind": "cylinder", "base": [0, 0, 0], "axis": [0, 0, 1], "length": length, "radius": r}
    cone = {**cyl, "kind": "cone", "length": 0.1}
    assert volume(cyl, 3) == pytest.approx(math.pi * r**2 * length)
    assert volume(cone, 3) == pytest.approx(math.pi * r**2 * 0.1 / 3)
    assert volume({**cyl, "base": [0, 0], "axis": [0, 1]}, 2) == pytest.approx(2 * r * length)
    assert volume({**cone, "base": [0, 0], "axis": [0, 1]}, 2) == pytest.approx(r * 0.1)
    assert volume({"kind": "sphere", "center": [0, 0, 0], "radius": 2.0}, 3) == pytest.approx(
        32 * math.pi / 3
    )


def test_mirror_symmetry_of_shapes():
    z_cyl = {"kind": "cylinder", "base": [0, 0, 0], "axis": [0, 0, 1], "length": 1, "radius": 1}
    assert symmetric(z_cyl, 0) and symmetric(z_cyl, 1) and not symmetric(z_cyl, 2)
    centred = {**z_cyl, "base": [0, 0, -0.5]}
    assert symmetric(centred, 2)
    assert not symmetric({**z_cyl, "base": [0.1, 0, 0]}, 0)
    cone = {**z_cyl, "kind": "cone"}
    assert symmetric(cone, 0) and not symmetric({**cone, "base": [0, 0, -0.5]}, 2)
    assert symmetric({"kind": "box", "lo": [-1, 0, 2], "hi": [1, 1, 3]}, 0)
    assert not symmetric({"kind": "box", "lo": [-1, 0, 2], "hi": [1, 1, 3]}, 1)
    assert symmetric({"kind": "circle", "center": [0.0, 3.0], "radius": 1}, 0)
    assert not symmetric({"kind": "circle", "center": [0.0, 3.0], "radius": 1}, 1)
    assert symmetric({"kind": "segment", "x0": -2.0, "x1": 2.0}, 0)
