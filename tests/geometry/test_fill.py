"""Lattice fill of bodies: counts against volumes, masses, symmetry cuts (DESIGN §1, §2)."""

import math

import numpy as np
import pytest

from fvsph_cli.geometry import fill_body, net_volume, volume

RHO0 = 1630.0
R, L, H = 0.04, 0.15, 0.1  # shaped charge: radius, length, cavity depth
CHARGE = {
    "shape": {
        "kind": "cylinder",
        "base": [0.0, 0.0, 0.0],
        "axis": [0.0, 0.0, 1.0],
        "length": L,
        "radius": R,
    },
    "subtract": [
        {
            "kind": "cone",
            "base": [0.0, 0.0, 0.0],
            "axis": [0.0, 0.0, 1.0],
            "length": H,
            "radius": H * math.tan(math.radians(21.8)),
        }
    ],
}
CHARGE_VOLUME = math.pi * R**2 * L - math.pi * CHARGE["subtract"][0]["radius"] ** 2 * H / 3

SMOOTH = [
    ({"kind": "circle", "center": [0.01, -0.02], "radius": 0.1}, 2),
    (
        {
            "kind": "cylinder",
            "base": [0.0, 0.01],
            "axis": [0.6, 0.8],
            "length": 0.2,
            "radius": 0.03,
        },
        2,
    ),
    ({"kind": "cone", "base": [0.01, 0.0], "axis": [0.8, -0.6], "length": 0.1, "radius": 0.04}, 2),
    ({"kind": "sphere", "center": [0.01, -0.02, 0.0], "radius": 0.1}, 3),
    (
        {
            "kind": "cylinder",
            "base": [0.0, 0.01, 0.0],
            "axis": [0.48, 0.64, 0.6],
            "length": 0.2,
            "radius": 0.03,
        },
        3,
    ),
    (
        {
            "kind": "cone",
            "base": [0.01, 0.0, 0.0],
            "axis": [0.48, 0.64, 0.6],
            "length": 0.1,
            "radius": 0.04,
        },
        3,
    ),
    (CHARGE["subtract"][0], 3),  # its flat base lies on the lattice plane z = 0
]
# shapes with flat faces normal to the lattice axes: (shape, dim, lengths across those faces)
ALIGNED = [
    ({"kind": "rectangle", "lo": [-0.1, 0.02], "hi": [0.13, 0.2]}, 2, [0.23, 0.18]),
    ({"kind": "box", "lo": [-0.1, 0.02, -0.03], "hi": [0.13, 0.2, 0.05]}, 3, [0.23, 0.18, 0.08]),
    (CHARGE["shape"], 3, [L]),
    (
        {
            "kind": "cylinder",
            "base": [0.0, 0.01],
            "axis": [0.0, 1.0],
            "length": 0.2,
            "radius": 0.03,
        },
        2,
        [0.2, 0.06],
    ),
]


def _filled_error(shape, dim, lattice, n):
    """(N spacing^dim / V - 1, spacing) for a fill aiming at n particles."""
    v = volume(shape, dim)
    spacing = (v / n) ** (1.0 / dim)
    filled = fill_body({"shape": shape, "spacing": spacing, "lattice": lattice}, dim)
    assert filled.spacing == spacing
    assert filled.particle_volume * filled.points.shape[0] == pytest.approx(v, rel=1e-12)
    return filled.points.shape[0] * spacing**dim / v - 1.0, spacing


@pytest.mark.parametrize("lattice", ["cubic", "hcp"])
@pytest.mark.parametrize(("shape", "dim"), SMOOTH, ids=[f"{s['kind']}-{d}d" for s, d in SMOOTH])
def test_filled_volume_converges(shape, dim, lattice):
    # measured |error|: <= 1.2 % at 3000 particles, <= 0.13 % at 30000, <= 0.03 % at 200000
    coarse, _ = _filled_error(shape, dim, lattice, 3_000)
    fine, _ = _filled_error(shape, dim, lattice, 30_000)
    assert abs(coarse) < 0.03
    assert abs(fine) < 0.005


@pytest.mark.parametrize("lattice", ["cubic", "hcp"])
@pytest.mark.parametrize(
    ("shape", "dim", "sizes"), ALIGNED, ids=[f"{s['kind']}-{d}d" for s, d, _ in ALIGNED]
)
def test_filled_flat_faces_are_off_by_at_most_one_layer(shape, dim, sizes, lattice):
    # the lattice is fixed in space and cuts flat faces at arbitrary heights: at most one
    # layer of points (layers <= 1.13 spacing apart in hcp) is gained or lost across each
    # size, plus the curved-surface error of the smooth shapes above
    errors = []
    for n in (3_000, 30_000, 200_000):
        error, spacing = _filled_error(shape, dim, lattice, n)
        assert abs(error) < 1.13 * spacing * np.sum(1.0 / np.array(sizes)) + 0.003
        errors.append(abs(error))
    assert errors[-1] < 0.01


def test_box_on_lattice_planes_is_filled_exactly():
    spacing = 0.01
    box = {"kind": "box", "lo": [-0.1, 0.0, 0.02], "hi": [0.05, 0.2, 0.1]}
    filled = fill_body({"shape": box, "spacing": spacing}, 3)
    assert filled.points.shape[0] == 15 * 20 * 8
    assert filled.particle_volume == pytest.approx(spacing**3)


def test_cubic_lattice_is_cell_centred_about_the_origin():
    box = {"kind": "box", "lo": [-0.1, -0.1, -0.1], "hi": [0.1, 0.1, 0.1]}
    pts = fill_body({"shape": box, "spacing": 0.007}, 3).points
    k = pts / 0.007 - 0.5
    assert np.allclose(k, np.round(k), atol=1e-9)


def _sorted(pts):
    return pts[np.lexsort(pts.T[::-1])]


def _charge(particles=77_264, lattice="cubic"):
    spacing = (net_volume(CHARGE, 3) / particles) ** (1.0 / 3.0)
    return {**CHARGE, "spacing": spacing, "lattice": lattice}


@pytest.mark.parametrize("lattice", ["cubic", "hcp"])
def test_shaped_charge_count_and_mass(lattice):
    body = _charge(lattice=lattice)
    filled = fill_body(body, 3)
    n = filled.points.shape[0]
    assert abs(n / 77_264 - 1.0) < 0.03  # measured: cubic 75784 (-1.9 %), hcp 76800 (-0.6 %)
    mass = RHO0 * filled.particle_volume * n
    assert mass == pytest.approx(RHO0 * CHARGE_VOLUME, rel=1e-6)
    # nothing inside the cavity or outside the charge
    r = np.hypot(filled.points[:, 0], filled.points[:, 1])
    z = filled.points[:, 2]
    assert np.all((z > 0) & (z < L) & (r < R))
    assert not np.any((z < H) & (r < CHARGE["subtract"][0]["radius"] * (1 - z / H)))


def test_cubic_shaped_charge_is_mirror_symmetric():
    pts = fill_body(_charge(), 3).points
    assert not np.any(pts[:, :2] == 0.0)  # nothing on the planes x = 0, y = 0
    for axis in (0, 1):
        mirrored = pts.copy()
        mirrored[:, axis] *= -1.0
        assert np.array_equal(_sorted(mirrored), _sorted(pts))


@pytest.mark.parametrize("lattice", ["cubic", "hcp"])
def test_quarter_is_exactly_the_full_models_quadrant(lattice):
    body = _charge(lattice=lattice)
    full = fill_body(body, 3)
    quarter = fill_body(body, 3, ["x", "y"])
    quadrant = full.points[(full.points[:, 0] > 0) & (full.points[:, 1] > 0)]
    assert np.array_equal(_sorted(quarter.points), _sorted(quadrant))
    assert quarter.spacing == full.spacing
    mass_full = RHO0 * full.particle_volume * full.points.shape[0]
    mass_quarter = RHO0 * quarter.particle_volume * quarter.points.shape[0]
    assert mass_quarter == pytest.approx(mass_full / 4, rel=1e-12)
    if lattice == "cubic":  # symmetric: exactly a quarter of the particles, same masses
        assert 4 * quarter.points.shape[0] == full.points.shape[0]
        assert quarter.particle_volume == pytest.approx(full.particle_volume, rel=1e-12)
    else:  # hcp keeps its points off the planes by >= d/4
        d = body["spacing"] * 2 ** (1 / 6)
        assert np.all(np.abs(full.points) > 0.24 * d)


def test_symmetry_cut_of_an_asymmetric_body_is_counted():
    sphere = {"kind": "sphere", "center": [0.03, 0.0, 0.0], "radius": 0.1}
    body = {"shape": sphere, "spacing": 0.004}
    half = fill_body(body, 3, ["x"])
    assert np.all(half.points[:, 0] >= 0)
    h = 0.1 - 0.03  # x >= 0 leaves the sphere less a cap of height h
    kept = 4 / 3 * math.pi * 0.1**3 - math.pi * h**2 * (3 * 0.1 - h) / 3
    assert half.particle_volume * half.points.shape[0] == pytest.approx(kept, rel=1e-3)


def test_segment_keeps_its_exact_fit():
    body = {"shape": {"kind": "segment", "x0": 0.0, "x1": 0.1}, "spacing": 0.1 / 126}
    filled = fill_body(body, 1)
    assert filled.points.shape == (126, 3)
    dx = 0.1 / 126
    assert np.allclose(filled.points[:, 0], (np.arange(126) + 0.5) * dx, rtol=0, atol=1e-15)
    assert np.all(filled.points[:, 1:] == 0.0)
    assert filled.spacing == dx and filled.particle_volume == dx
    # a slightly different spacing still fits the segment exactly
    filled = fill_body({**body, "spacing": 0.1 / 126 * 1.001}, 1)
    assert filled.points.shape[0] == 126 and filled.spacing == dx
    # symmetry 'x' keeps x >= 0: all of [0, 0.1], half of a centred segment
    assert fill_body(body, 1, ["x"]).points.shape[0] == 126
    centred = fill_body({"shape": {"kind": "segment", "x0": -0.1, "x1": 0.1}, "spacing": 0.01}, 1)
    half = fill_body(
        {"shape": {"kind": "segment", "x0": -0.1, "x1": 0.1}, "spacing": 0.01}, 1, ["x"]
    )
    assert half.points.shape[0] == 10 and centred.points.shape[0] == 20
    assert half.particle_volume == pytest.approx(0.01)


def test_segment_with_a_hole():
    body = {
        "shape": {"kind": "segment", "x0": 0.0, "x1": 1.0},
        "spacing": 0.01,
        "subtract": [{"kind": "segment", "x0": 0.2, "x1": 0.5}],
    }
    filled = fill_body(body, 1)
    assert filled.points.shape[0] == 70
    assert filled.particle_volume == pytest.approx(0.01)


def test_empty_body_fills_nothing():
    shape = {"kind": "sphere", "center": [0.0, 0.0, 0.0], "radius": 0.01}
    filled = fill_body({"shape": shape, "spacing": 1.0}, 3)
    assert filled.points.shape == (0, 3) and filled.particle_volume == 0.0
