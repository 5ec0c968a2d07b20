"""2D/3D shapes in case files: spacing from the net volume, normalised axes, degenerate
shapes rejected with their key path."""

import copy
import math
import tomllib

import numpy as np
import pytest

from fvsph_cli.case import CaseError, dump_case, loads_case
from fvsph_cli.geometry import fill_body

CHARGE = """\
title = "conical shaped charge, quarter"
[domain]
dimension = 3
symmetry = ["x", "y"]
[materials.TNT]
preset = "TNT"
[[bodies]]
material = "TNT"
particles = 19316  # the quarter of the paper's 77,264
shape = { kind = "cylinder", base = [0, 0, 0], axis = [0, 0, 2], length = 0.15, radius = 0.04 }
[[bodies.subtract]]  # the cavity: base = the charge face z = 0, apex at z = 0.1
kind = "cone"
base = [0.0, 0.0, 0.0]
axis = [0.0, 0.0, 1.0]
length = 0.1
radius = 0.04
[[detonators]]
kind = "point"
position = [0.0, 0.0, 0.15]
[solver]
t_end = 21.6e-6
"""
NET = math.pi * 0.04**2 * 0.15 - math.pi * 0.04**2 * 0.1 / 3


@pytest.fixture
def raw():
    return tomllib.loads(CHARGE)


def _load(raw):
    return loads_case(dump_case(raw), source="case.toml")


def _full(raw):
    """The whole charge at the paper's 77,264 particles."""
    full = copy.deepcopy(raw)
    full["domain"]["symmetry"] = []
    full["bodies"][0]["particles"] = 77264
    return full


def test_spacing_comes_from_the_net_volume_of_the_modelled_part(raw):
    case = _load(raw)
    body = case["bodies"][0]
    assert body["particles"] == 19316
    assert body["spacing"] == pytest.approx((NET / 77264) ** (1 / 3), rel=1e-12)
    # the quarter at a quarter of the particles has exactly the whole charge's spacing
    assert body["spacing"] == _load(_full(raw))["bodies"][0]["spacing"]
    assert body["lattice"] == "cubic"
    assert body["shape"]["axis"] == [0.0, 0.0, 1.0]  # normalised
    assert loads_case(dump_case(case)) == case  # the resolved case loads again


def test_spacing_gives_particles_of_the_net_volume(raw):
    del raw["bodies"][0]["particles"]
    raw["bodies"][0]["spacing"] = 2e-3
    assert _load(raw)["bodies"][0]["particles"] == round(NET / 4 / 2e-3**3)
    raw["domain"]["symmetry"] = []
    assert _load(raw)["bodies"][0]["particles"] == round(NET / 2e-3**3)


def test_loaded_quarter_is_the_loaded_whole_charges_quadrant(raw):
    case, whole = _load(raw), _load(_full(raw))
    quarter = fill_body(case["bodies"][0], 3, case["domain"]["symmetry"])
    full = fill_body(whole["bodies"][0], 3, whole["domain"]["symmetry"])
    assert abs(full.points.shape[0] / 77264 - 1) < 0.03
    assert abs(quarter.points.shape[0] / 19316 - 1) < 0.03
    in_quadrant = (full.points[:, 0] > 0) & (full.points[:, 1] > 0)

    def ordered(pts):
        return pts[np.lexsort(pts.T[::-1])]

    assert np.array_equal(ordered(quarter.points), ordered(full.points[in_quadrant]))
    rho0 = case["materials"]["TNT"]["rho0"]
    mass = rho0 * quarter.particle_volume * quarter.points.shape[0]
    assert mass == pytest.approx(rho0 * NET / 4, rel=1e-6)
    assert quarter.particle_volume == pytest.approx(full.particle_volume, rel=1e-12)


def test_body_outside_the_modelled_part(raw):
    raw["bodies"][0]["shape"]["base"] = [-0.1, 0.0, 0.0]
    raw["bodies"][0]["subtract"] = []
    with pytest.raises(CaseError) as err:
        _load(raw)
    assert err.value.path == "bodies.0.shape" and "keeps only x >= 0, y >= 0" in str(err.value)


def test_2d_wedge_and_strip(raw):
    raw["domain"] = {"dimension": 2, "symmetry": ["x"]}
    body = raw["bodies"][0]
    body["shape"] = {
        "kind": "cylinder",
        "base": [0.0, 0.0],
        "axis": [0.0, 1.0],
        "length": 0.15,
        "radius": 0.04,
    }
    body["subtract"] = [
        {"kind": "cone", "base": [0.0, 0.0], "axis": [0.0, 1.0], "length": 0.1, "radius": 0.04}
    ]
    body["particles"] = 5000
    body["lattice"] = "hcp"
    raw["detonators"][0]["position"] = [0.0, 0.15]
    case = _load(raw)
    spacing = case["bodies"][0]["spacing"]
    half_area = (2 * 0.04 * 0.15 - 0.04 * 0.1) / 2
    assert spacing == pytest.approx((half_area / 5000) ** 0.5, rel=1e-12)
    half = fill_body(case["bodies"][0], 2, case["domain"]["symmetry"])
    assert np.all(half.points[:, 0] > 0) and np.all(half.points[:, 2] == 0)
    assert abs(half.points.shape[0] / 5000 - 1) < 0.03


def _set(raw, path, value):
    parts = path.split(".")
    node = raw
    for p in parts[:-1]:
        node = node[int(p)] if p.isdigit() else node[p]
    node[parts[-1]] = value


BAD = [
    ("zero axis", "bodies.0.shape.axis", [0.0, 0.0, 0.0], "bodies.0.shape.axis", "non-zero"),
    (
        "zero hole axis",
        "bodies.0.subtract.0.axis",
        [0, 0, 0],
        "bodies.0.subtract.0.axis",
        "non-zero",
    ),
    ("zero radius", "bodies.0.shape.radius", 0.0, "bodies.0.shape.radius", "must be > 0"),
    (
        "negative length",
        "bodies.0.subtract.0.length",
        -0.1,
        "bodies.0.subtract.0.length",
        "must be > 0",
    ),
    (
        "axis of 2 components",
        "bodies.0.shape.axis",
        [0.0, 1.0],
        "bodies.0.shape.axis",
        "must have 3 components",
    ),
    (
        "box hi <= lo",
        "bodies.0.shape",
        {"kind": "box", "lo": [0, 0, 0], "hi": [1, 0, 1]},
        "bodies.0.shape.hi",
        "must be greater than lo",
    ),
    (
        "sphere radius",
        "bodies.0.shape",
        {"kind": "sphere", "center": [0, 0, 0], "radius": -1},
        "bodies.0.shape.radius",
        "must be > 0",
    ),
    (
        "circle in 3D",
        "bodies.0.shape",
        {"kind": "circle", "center": [0, 0], "radius": 1},
        "bodies.0.shape.kind",
        "domain.dimension",
    ),
    (
        "rectangle in 3D",
        "bodies.0.subtract",
        [{"kind": "rectangle", "lo": [0, 0], "hi": [1, 1]}],
        "bodies.0.subtract.0.kind",
        "domain.dimension",
    ),
    (
        "unknown kind",
        "bodies.0.shape.kind",
        "cylindre",
        "bodies.0.shape.kind",
        "did you mean 'cylinder'?",
    ),
    ("bad lattice", "bodies.0.lattice", "fcc", "bodies.0.lattice", "'cubic', 'hcp'"),
    (
        "hole removes all",
        "bodies.0.subtract",
        [{"kind": "sphere", "center": [0, 0, 0.07], "radius": 1.0}],
        "bodies.0.subtract",
        "removes the whole shape",
    ),
]


@pytest.mark.parametrize(
    ("path", "value", "where", "fragment"), [b[1:] for b in BAD], ids=[b[0] for b in BAD]
)
def test_degenerate_shapes_are_rejected(raw, path, value, where, fragment):
    _set(raw, path, value)
    with pytest.raises(CaseError) as err:
        _load(raw)
    assert err.value.path == where
    assert fragment in str(err.value)


def test_shapes_need_their_dimension(raw):
    one_d = copy.deepcopy(raw)
    one_d["domain"] = {"dimension": 1, "symmetry": []}
    one_d["detonators"][0]["position"] = [0.0]
    with pytest.raises(CaseError) as err:
        _load(one_d)
    assert err.value.path == "bodies.0.shape.kind" and "domain.dimension" in str(err.value)
    slab = {"kind": "segment", "x0": 0.0, "x1": 0.1}
    one_d["bodies"][0].update(shape=slab, subtract=[], lattice="hcp")
    with pytest.raises(CaseError) as err:
        _load(one_d)
    assert err.value.path == "bodies.0.lattice" and "dimension >= 2" in str(err.value)
