"""Volumes of revolution (domain.geometry axisymmetric, cylindrical, spherical): analytic where
the shape allows, counted with the weight A_k r^k elsewhere, and particle masses that sum to
rho0 times them."""

import math

import numpy as np
import pytest

from fvsph_cli.case import load_case
from fvsph_cli.geometry import Geometry, fill_body, net_volume
from fvsph_cli.geometry.net import count_volume
from fvsph_cli.geometry.shapes import contains, revolved_volume
from fvsph_cli.simulate import prepare

RECT = {"kind": "rectangle", "lo": [0.1, 0.0], "hi": [0.2, 1.0]}
CONE = {"kind": "cone", "base": [0.0, 0.0], "axis": [0.0, 1.0], "length": 0.1, "radius": 0.04}
TORUS = {"kind": "circle", "center": [0.3, 0.0], "radius": 0.1}
BALL = {"kind": "circle", "center": [0.0, 0.2], "radius": 0.1}


@pytest.mark.parametrize(
    ("shape", "exact"),
    [
        (RECT, math.pi * (0.2**2 - 0.1**2)),  # an annulus of length 1
        (CONE, math.pi * 0.04**2 * 0.1 / 3.0),  # the triangle across the axis: a cone
        (TORUS, 2.0 * math.pi * 0.3 * math.pi * 0.1**2),  # Pappus
        (BALL, 4.0 / 3.0 * math.pi * 0.1**3),  # a disc on the axis: a sphere
    ],
)
def test_revolved_volume_is_analytic_and_agrees_with_a_weighted_count(shape, exact):
    assert revolved_volume(shape, 2, 1) == pytest.approx(exact, rel=1e-12)
    lo = np.array([0.0, -1.0])
    hi = np.array([1.0, 2.0])
    counted = count_volume(lambda p: contains(shape, p) & (p[:, 0] >= 0.0), lo, hi, curvature=1)
    assert counted == pytest.approx(exact, rel=2e-3)


def test_a_shape_the_axis_cuts_unsymmetrically_is_counted():
    shape = {"kind": "rectangle", "lo": [-0.1, 0.0], "hi": [0.2, 1.0]}
    assert revolved_volume(shape, 2, 1) is None
    body = {"shape": shape}
    assert net_volume(body, 2, curvature=1) == pytest.approx(math.pi * 0.2**2, rel=2e-4)


def test_spherical_and_cylindrical_segments():
    seg = {"kind": "segment", "x0": 0.01, "x1": 0.05}
    assert revolved_volume(seg, 1, 2) == pytest.approx(4 / 3 * math.pi * (0.05**3 - 0.01**3))
    assert revolved_volume(seg, 1, 1) == pytest.approx(math.pi * (0.05**2 - 0.01**2))


def test_charge_with_cavity_holds_rho0_times_its_volume_of_revolution():
    """The paper's charge in r-z: a cylinder (R 40 mm, 150 mm) less the cone (R 40, 100 mm)."""
    case = load_case("cases/shaped_charge_rz.toml")
    state = prepare(case)
    volume = math.pi * 0.04**2 * 0.15 - math.pi * 0.04**2 * 0.1 / 3.0
    # the cone shares the rectangle's faces, so the part of it inside is counted (net.py: a
    # few 1e-6 in 2D; measured -6e-6); the masses sum to rho0 times that to round-off
    assert state.m.sum() == pytest.approx(1630.0 * volume, rel=2e-5)
    assert state.x[:, 0].min() > 0.0
    # rings: mass in proportion to r (2 pi r rho dA on the square lattice's cells)
    per_radius = state.m / state.x[:, 0]
    assert np.ptp(per_radius) <= 1e-12 * per_radius.mean()


def test_shells_carry_r_squared_and_sum_to_the_sphere():
    """In proportion to r^2 (the area form needs each shell's area m / (4 pi r^2 rho) to be
    its cell), scaled to the sphere's exact volume; a segment from below the centre is filled
    from the centre out (the first shell half a spacing from it)."""
    geometry = Geometry(1, coordinates="spherical")
    body = {"shape": {"kind": "segment", "x0": -0.0125, "x1": 0.05}, "spacing": 0.01}
    filled = fill_body(body, geometry)
    np.testing.assert_allclose(filled.points[:, 0], [0.005, 0.015, 0.025, 0.035, 0.045])
    assert filled.volumes.sum() == pytest.approx(4 / 3 * math.pi * 0.05**3, rel=1e-12)
    per_r2 = filled.volumes / filled.points[:, 0] ** 2
    assert np.ptp(per_r2) <= 1e-12 * per_r2.mean()


def test_geometry_refuses_what_it_cannot_mean():
    with pytest.raises(ValueError, match="dimension"):
        Geometry(3, coordinates="axisymmetric")
    with pytest.raises(ValueError, match="axis"):
        Geometry(2, ("x",), coordinates="axisymmetric")
    # the axis is mirror plane 0, before domain.symmetry
    g = Geometry(2, ("y",), coordinates="axisymmetric")
    assert g.mirror_symmetry == ("x", "y")
    assert g.curvature == 1 and g.revolution == pytest.approx(2 * math.pi)
