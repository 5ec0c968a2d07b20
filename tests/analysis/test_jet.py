"""The jet of a lined charge (analysis/jet.py) measured on made-up snapshots whose jet is known:
the tip, the jet's mass and energy above the cut-off, the velocity gradient and virtual
origin, the elements numbered from the apex, and masses of the whole charge."""

import math
from pathlib import Path

import numpy as np
import pytest

from fvsph_cli.analysis import jet
from fvsph_cli.analysis.reference import reference_of
from fvsph_cli.analysis.runs import initial_particles
from fvsph_cli.case import load_case
from fvsph_cli.geometry import Geometry, fill_body
from fvsph_cli.geometry.shapes import revolved_volume

# the shipped lined charge, coarse, its liner's rim left uncut (no sub-lattice count at load)
LINED = Path(__file__).resolve().parents[2] / "cases" / "lined_charge_rz.toml"
COARSE = ["bodies.0.spacing=2e-3", "bodies.1.spacing=1e-3", "bodies.1.subtract=[]"]


def _snapshot(case: dict, time: float, move) -> dict:
    """A snapshot at `time` of the case's particles, the liner's moved by `move(x) -> (x, v)`."""
    x, names = initial_particles(case)
    params_geometry = Geometry(2, (), "axisymmetric")
    masses = np.concatenate([b["rho"] * fill_body(b, params_geometry).volumes
                             for b in _resolved_bodies(case)])  # fmt: skip
    v = np.zeros_like(x)
    liner = names == "copper"
    x = x.copy()
    x[liner], v[liner] = move(x[liner])
    return {"time": time, "id": np.arange(x.shape[0]), "position": x, "velocity": v,
            "mass": masses}  # fmt: skip


def _resolved_bodies(case: dict) -> list[dict]:
    rho = {name: m["rho0"] for name, m in case["materials"].items()}
    return [{**b, "rho": rho[b["material"]]} for b in case["bodies"]]


def test_a_lined_charge_is_compared_by_its_jet():
    case = load_case(LINED, COARSE)
    assert reference_of(case).kind == "jet"
    origin, direction = jet.jet_frame(case)
    assert direction.tolist() == [0.0, -1.0, 0.0]  # away from the detonator at the top


def test_tip_jet_slug_and_gradient_of_a_known_jet():
    case = load_case(LINED, COARSE)
    liner = jet.Liner(case)
    t = 30e-6

    def move(x):
        # the inner half of the liner (nearer the cavity's axis side) becomes a jet on the
        # axis: v = (z - z0) / (t - t0) with z0 = 0.05 m up the axis, t0 = 10 us, along -z;
        # the rest a slug at rest
        inner = x[:, 0] < 0.4 * (0.1 - x[:, 1]) - 1e-3 * math.hypot(1, 0.4)
        out, v = x.copy(), np.zeros_like(x)
        n = inner.sum()
        along = np.linspace(0.0, 0.12, n)  # distance along the jet from z0
        out[inner, 0] = 0.2e-3
        out[inner, 1] = 0.05 - along
        v[inner, 1] = -along / (t - 10e-6)
        v[inner, 0] = -150.0  # falling in towards the axis
        return out, v

    snap = _snapshot(case, t, move)
    m = jet.jet_metrics(snap, liner, cutoff=2000.0)
    speed = 0.12 / 20e-6  # 6 km/s at the tip
    assert m["tip_position"] == pytest.approx(0.12 - 0.05, rel=1e-9)  # from the base, along -z
    assert m["tip_speed"] == pytest.approx(speed, rel=1e-9)
    assert m["velocity_gradient"] == pytest.approx(1.0 / 20e-6, rel=1e-9)
    assert m["virtual_origin"] == pytest.approx(-0.05, rel=1e-9)
    assert m["virtual_time"] == pytest.approx(10e-6, rel=1e-9)
    # the jet: the moved particles faster than 2 km/s, i.e. the front 2/3 of the line
    c = liner.coordinates(snap)
    fast = c["vz"] > 2000.0
    assert m["jet_mass"] == pytest.approx(c["m"][fast].sum())
    assert 0.1 < m["jet_fraction"] < 0.5
    v2 = c["vz"][fast] ** 2 + 150.0**2
    assert m["jet_kinetic_energy"] == pytest.approx(0.5 * (c["m"][fast] * v2).sum())
    # the front: the foremost 5 % of the jet's mass, walked from the tip back
    front_m = front_mv = 0.0
    for k in np.argsort(-c["z"][fast]):
        front_m += c["m"][fast][k]
        front_mv += c["m"][fast][k] * c["vz"][fast][k]
        if front_m >= jet.FRONT_SHARE * c["m"][fast].sum():
            break
    assert m["front_speed"] == pytest.approx(front_mv / front_m, rel=1e-12)
    assert 0.9 * speed < m["front_speed"] < speed
    # the jet's spread: every jet particle 0.2 mm off the axis, falling in at 150 m/s
    assert m["jet_radius"] == pytest.approx(0.2e-3, rel=1e-12)
    assert m["jet_radial_speed"] == pytest.approx(-150.0, rel=1e-12)
    assert m["slug_mass"] + m["jet_mass"] == pytest.approx(m["liner_mass"])
    liner_volume = revolved_volume(case["bodies"][1]["shape"], 2, 1)  # the rim uncut here
    assert m["liner_mass"] == pytest.approx(8930 * liner_volume, rel=1e-12)


def test_elements_are_numbered_from_the_apex():
    case = load_case(LINED, COARSE)
    liner = jet.Liner(case)

    def move(x):  # each particle's axial speed its initial height: the apex fastest
        v = np.zeros_like(x)
        v[:, 1] = -1e5 * x[:, 1]
        return x.copy(), v

    snap = _snapshot(case, 1e-6, move)
    m = jet.jet_metrics(snap, liner, cutoff=2000.0)
    speeds = [e["speed"] for e in m["elements"]]
    assert np.all(np.diff(speeds) < 0.0)  # element 0 at the apex (z = 0.1): the fastest
    # element 0: the liner above a tenth of its height below the apex
    z, mass = snap["position"][liner.ids, 1], snap["mass"][liner.ids]
    top = z > z.max() - (z.max() - z.min()) / jet.ELEMENTS
    assert speeds[0] == pytest.approx(1e5 * np.average(z[top], weights=mass[top]), rel=1e-9)
    assert liner.element_from_apex[0] == pytest.approx(0.5 * np.ptp(z) / jet.ELEMENTS, rel=1e-12)


def test_collapse_speed_is_each_elements_peak_mean_speed():
    """Three snapshots with the liner moving inwards at 1, 3 then 2 km/s (element k at k + 1
    times that, so the elements differ): each element's collapse speed is its middle one."""
    case = load_case(LINED, COARSE)
    liner = jet.Liner(case)

    def moving(speed):
        def move(x):
            v = np.zeros_like(x)
            v[:, 0] = -speed * (1.0 + liner.element)  # x: the liner, in the order of its ids
            return x.copy(), v

        return move

    snaps = [_snapshot(case, t, moving(s)) for t, s in ((1e-6, 1e3), (2e-6, 3e3), (3e-6, 2e3))]
    elements = jet.jet_fields(case, snaps)["final"]["elements"]
    assert [e["collapse_speed"] for e in elements] == pytest.approx(
        [3e3 * (k + 1) for k in range(jet.ELEMENTS)], rel=1e-12
    )


def test_a_quarter_model_counts_the_whole_charges_mass():
    case = {"domain": {"dimension": 3, "symmetry": ["x", "y"]}}
    assert jet.mass_factor(case, np.array([0.0, 0.0, -1.0])) == 4.0
    assert jet.mass_factor(case, np.array([1.0, 0.0, 0.0])) == 2.0  # only y = 0 holds the axis
    assert jet.mass_factor({"domain": {"dimension": 2, "symmetry": []}}, np.zeros(3)) == 1.0


@pytest.mark.slow  # 18-42 s: make test's 3 minutes (the same run is in the regression matrix)
def test_the_shipped_lined_charge_coarse_makes_a_jet(tmp_path):
    """cases/lined_charge_rz.toml at 4 mm (one liner layer at 2 mm) to its 40 us: a jet above
    the cut-off, ahead of the liner's base, with energy conserved to 1e-3, and the theory's
    elements and the penetration estimate into steel beside it (`fvsph compare`)."""
    from fvsph_cli.analysis.compare import compare_text, run_metrics
    from fvsph_cli.case import dump_case
    from fvsph_cli.simulate import run_case

    overrides = ["bodies.0.spacing=4e-3", "bodies.1.spacing=2e-3", "analysis.target_density=7850.0"]
    case = load_case(LINED, overrides)
    run_case(case, dump_case(case), tmp_path / "run", verbosity=-1)
    metrics = run_metrics(tmp_path / "run")
    assert metrics["kind"] == "jet" and metrics["status"] == "done"
    assert abs(metrics["energy_error"]) < 1e-3
    final = metrics["final"]
    assert final["jet_mass"] > 0.0 and final["tip_speed"] > 3000.0 and final["tip_position"] > 0
    assert len(metrics["theory"]["elements"]) == jet.ELEMENTS
    text = compare_text([metrics])
    assert "PER jet m/s" in text and "hydrodynamic penetration" in text
    # Birkhoff's steady-jet estimate into steel from the jet's length above the cut-off
    want = final["jet_length"] * math.sqrt(8930.0 / 7850.0)
    assert final["penetration_estimate"] == pytest.approx(want, rel=1e-12)
