"""Net volume of bodies: analytic where holes lie inside, counted on a sub-lattice elsewhere."""

import math

import pytest

from fvsph_cli.geometry import bounds, contains, net_volume, volume
from fvsph_cli.geometry.net import count_volume, hole_inside

R = 0.1


def _sphere(x, r=R, y=0.0, z=0.0):
    return {"kind": "sphere", "center": [x, y, z], "radius": r}


def _lens(r, d):
    """Volume of the intersection of two balls of radius r, centres d apart."""
    return math.pi * (4 * r + d) * (2 * r - d) ** 2 / 12


def _lens_2d(r, d):
    """Area of the intersection of two discs of radius r, centres d apart."""
    return 2 * r**2 * math.acos(d / (2 * r)) - 0.5 * d * math.sqrt(4 * r**2 - d**2)


def _cap(r, h):
    return math.pi * h**2 * (3 * r - h) / 3


def test_holes_inside_are_taken_off_analytically():
    cyl = {"kind": "cylinder", "base": [0, 0, 0], "axis": [0, 0, 1], "length": 0.15, "radius": 0.04}
    cone = {"kind": "cone", "base": [0, 0, 0], "axis": [0, 0, 1], "length": 0.1, "radius": 0.04}
    assert hole_inside(cone, cyl, 3)
    expected = math.pi * 0.04**2 * 0.15 - math.pi * 0.04**2 * 0.1 / 3
    assert net_volume({"shape": cyl, "subtract": [cone]}, 3) == pytest.approx(expected, rel=1e-14)
    # a quarter: both are symmetric about x = 0 and y = 0
    quarter = net_volume({"shape": cyl, "subtract": [cone]}, 3, ["x", "y"])
    assert quarter == pytest.approx(expected / 4, rel=1e-14)


def test_hole_partly_outside_is_counted():
    # sphere minus a sphere shifted by d: the lens is what is removed
    d = 0.12
    body = {"shape": _sphere(0.0), "subtract": [_sphere(d)]}
    assert not hole_inside(_sphere(d), _sphere(0.0), 3)
    exact = volume(_sphere(0.0), 3) - _lens(R, d)
    # measured relative error 4e-5
    assert net_volume(body, 3) == pytest.approx(exact, rel=1e-4)


def test_hole_partly_outside_in_2d():  # measured relative error 4e-6
    d = 0.05
    circle = {"kind": "circle", "center": [0.0, 0.0], "radius": R}
    hole = {**circle, "center": [d, 0.0]}
    exact = math.pi * R**2 - _lens_2d(R, d)
    assert net_volume({"shape": circle, "subtract": [hole]}, 2) == pytest.approx(exact, rel=1e-5)


def test_overlapping_holes_are_counted_once():
    box = {"kind": "box", "lo": [-1.0, -1.0, -1.0], "hi": [1.0, 1.0, 1.0]}
    d = 0.1
    holes = [_sphere(-d / 2), _sphere(d / 2)]
    exact = 8.0 - (2 * volume(holes[0], 3) - _lens(R, d))
    assert net_volume({"shape": box, "subtract": holes}, 3) == pytest.approx(exact, rel=1e-5)


def test_disjoint_holes_and_holes_outside():
    box = {"kind": "box", "lo": [-1.0, -1.0, -1.0], "hi": [1.0, 1.0, 1.0]}
    holes = [_sphere(-0.5), _sphere(0.5), _sphere(5.0)]
    assert net_volume({"shape": box, "subtract": holes}, 3) == pytest.approx(
        8.0 - 2 * volume(holes[0], 3), rel=1e-14
    )


def test_symmetry_cut_of_an_asymmetric_shape_is_counted():
    c = 0.03  # x >= 0 removes a cap of height R - c
    exact = volume(_sphere(c), 3) - _cap(R, R - c)
    assert net_volume({"shape": _sphere(c)}, 3, ["x"]) == pytest.approx(exact, rel=1e-4)
    # symmetric about y = 0 as well: that plane halves it exactly
    assert net_volume({"shape": _sphere(c)}, 3, ["x", "y"]) == pytest.approx(exact / 2, rel=1e-4)
    # entirely on one side of the plane: untouched / nothing left
    assert net_volume({"shape": _sphere(0.5)}, 3, ["x"]) == volume(_sphere(0.5), 3)
    assert net_volume({"shape": _sphere(-0.5)}, 3, ["x"]) == 0.0


def test_a_hole_covering_the_shape_leaves_nothing():
    body = {"shape": _sphere(0.0, r=0.05), "subtract": [_sphere(0.0)]}
    assert net_volume(body, 3) == 0.0


def test_count_volume_accuracy():
    # the sub-lattice count behind the non-analytic cases, on shapes with a known volume
    # measured: sphere 4e-5, slanted cone 1.6e-4, circle 2e-5
    for shape, dim, rel in [
        (_sphere(0.013, y=-0.02), 3, 1e-4),
        (
            {
                "kind": "cone",
                "base": [0.0, 0.0, 0.0],
                "axis": [0.6, 0.0, 0.8],
                "length": 0.1,
                "radius": 0.04,
            },
            3,
            3e-4,
        ),
        ({"kind": "circle", "center": [0.01, 0.0], "radius": 0.1}, 2, 5e-5),
    ]:
        lo, hi = bounds(shape, dim)
        counted = count_volume(lambda p, s=shape: contains(s, p), lo, hi)
        assert counted == pytest.approx(volume(shape, dim), rel=rel)
