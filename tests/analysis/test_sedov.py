"""Sedov-Taylor blast: the exact similarity solution, the run metrics, one reduced 3D run."""

import math

import numpy as np
import pytest

from fvsph_cli.analysis.runs import load_run
from fvsph_cli.analysis.sedov import (
    SedovSolution,
    sedov_metrics,
    shell_profile,
    shock_from_profile,
    smoothed_density,
)

VOLUME = {1: 2.0, 2: math.pi, 3: 4.0 * math.pi / 3.0}
AREA = {1: 2.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}
CASES = [(3, 5 / 3), (3, 1.4), (2, 1.4), (2, 5 / 3), (1, 1.4), (1, 5 / 3), (3, 1.2), (3, 3.0)]

# --------------------------------------------------------------------------- exact solution


def test_xi0_for_gamma_five_thirds_in_3d():
    assert SedovSolution(5 / 3).xi0 == pytest.approx(1.15167, abs=1e-5)


@pytest.mark.parametrize(
    ("dim", "gamma", "alpha", "rel"),
    # Kamm & Timmes (2007), E = alpha rho0 R^(d+2) / t^2: spherical alpha = 0.851072 (their
    # E0 for R = 1 at t = 1); cylindrical and planar as tabulated to 4 digits (their planar
    # alpha is per side of the plane; ours, for the whole energy, is twice it; we get 0.53874
    # per side, 4e-4 above the table's 0.5385, with the swept mass exact to 1e-12)
    [(3, 1.4, 0.851072, 2e-6), (2, 1.4, 0.9840, 1e-4), (1, 1.4, 2 * 0.5385, 5e-4)],
)
def test_energy_constant_against_kamm_timmes(dim, gamma, alpha, rel):
    xi0 = SedovSolution(gamma, dim).xi0
    assert xi0 ** -(dim + 2) == pytest.approx(alpha, rel=rel)


def _integrate(sol: SedovSolution, t: float, n: int = 200_000) -> tuple[float, float]:
    """(energy, mass) inside the shock from the profile, by the midpoint rule in r."""
    big_r = float(sol.shock_radius(t))
    r = (np.arange(n) + 0.5) * big_r / n
    pr = sol.profile(r, t)
    dv = AREA[sol.dim] * r ** (sol.dim - 1) * (big_r / n)
    energy = ((0.5 * pr["rho"] * pr["u"] ** 2 + pr["p"] / (sol.gamma - 1.0)) * dv).sum()
    return float(energy), float((pr["rho"] * dv).sum())


@pytest.mark.parametrize(("dim", "gamma"), CASES)
def test_profile_holds_the_energy_and_the_swept_mass(dim, gamma):
    sol = SedovSolution(gamma, dim, rho0=2.7, E=3.5)
    t = 0.37
    energy, mass = _integrate(sol, t)
    big_r = float(sol.shock_radius(t))
    assert energy == pytest.approx(3.5, rel=1e-3)
    assert mass == pytest.approx(VOLUME[dim] * big_r**dim * 2.7, rel=1e-3)


@pytest.mark.parametrize(("dim", "gamma"), CASES)
def test_strong_shock_jump_and_ambient_beyond(dim, gamma):
    sol = SedovSolution(gamma, dim, rho0=1.3, E=0.8)
    t = 0.2
    big_r, speed = float(sol.shock_radius(t)), float(sol.shock_speed(t))
    behind = sol.profile(big_r * (1 - 1e-9), t)
    assert behind["rho"][0] == pytest.approx(1.3 * (gamma + 1) / (gamma - 1), rel=1e-6)
    assert behind["u"][0] == pytest.approx(2 * speed / (gamma + 1), rel=1e-6)
    assert behind["p"][0] == pytest.approx(2 * 1.3 * speed**2 / (gamma + 1), rel=1e-6)
    ahead = sol.profile([big_r * 1.001, 5 * big_r], t)
    assert np.all(ahead["rho"] == 1.3) and np.all(ahead["u"] == 0) and np.all(ahead["p"] == 0)


def test_shock_radius_scaling_and_centre():
    sol = SedovSolution(5 / 3, 3, rho0=2.0, E=8.0)
    t = np.array([0.01, 0.1, 1.0])
    assert np.allclose(sol.shock_radius(t), 1.15167 * (8.0 * t**2 / 2.0) ** 0.2, rtol=1e-5)
    assert sol.shock_speed(0.1) == pytest.approx(0.4 * sol.shock_radius(0.1) / 0.1)
    centre = sol.profile([0.0, 1e-4, 1e-3], 1.0)
    # the centre: vacuum density, finite pressure, velocity ~ r
    assert centre["rho"][0] == 0.0 and centre["p"][0] > 0
    assert centre["p"][1] == pytest.approx(centre["p"][2], rel=1e-6)
    assert centre["u"][2] == pytest.approx(10 * centre["u"][1], rel=1e-6)
    # monotone: density and velocity rise from the centre to the shock
    r = np.linspace(0.0, 0.999, 500) * float(sol.shock_radius(1.0))
    pr = sol.profile(r, 1.0)
    assert np.all(np.diff(pr["rho"]) > 0) and np.all(np.diff(pr["u"]) > 0)


def test_bad_arguments():
    for kwargs in ({"gamma": 1.0}, {"gamma": 7.5}, {"gamma": 1.4, "dim": 4}):
        with pytest.raises(ValueError):
            SedovSolution(**kwargs)
    with pytest.raises(ValueError):
        SedovSolution(1.4).profile([0.1], 0.0)


def test_smoothed_density_keeps_uniform_density_and_mass():
    sol = SedovSolution(5 / 3, 3)
    t, h = 0.05, 0.02
    big_r = float(sol.shock_radius(t))
    far = smoothed_density(sol, np.array([big_r + 2.5 * h, 2 * big_r]), t, h)
    assert np.allclose(far, 1.0, rtol=1e-3)
    # smoothing moves mass but keeps it: integrate over a ball past the smoothed shock
    r = (np.arange(400) + 0.5) * (big_r + 3 * h) / 400
    mass = (smoothed_density(sol, r, t, h) * 4 * np.pi * r**2).sum() * r[0] * 2
    assert mass == pytest.approx(4 / 3 * np.pi * (big_r + 3 * h) ** 3, rel=2e-3)


# --------------------------------------------------------------------------- metrics


def _octant_lattice(n: int) -> tuple[np.ndarray, float]:
    s = 0.5 / n
    g = (np.arange(n) + 0.5) * s
    x = np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)
    return x, s


@pytest.mark.parametrize(("dim", "gamma"), [(3, 5 / 3), (2, 1.4), (1, 5 / 3)])
def test_lagrangian_radius_keeps_the_ambient_mass_inside(dim, gamma):
    """The gas from r0 lies at r with the exact mass inside r equal to rho0 V(r0) (quadrature
    of the profile, independent of the grid the map uses); beyond the shock it has not moved."""
    from scipy.integrate import quad

    sol = SedovSolution(gamma, dim, rho0=2.0, E=3.0)
    t = 0.2
    big_r = float(sol.shock_radius(t))
    r0 = np.array([0.3, 0.6, 0.85, 0.95, 0.995]) * big_r
    r = sol.lagrangian_radius(r0, t)
    assert np.all(np.diff(r) > 0) and np.all(r > r0)  # swept outward, order kept
    for a, b in zip(r0, r, strict=True):
        inside, _ = quad(lambda x: sol.profile(x, t)["rho"][0] * AREA[dim] * x ** (dim - 1),
                         0.0, b, limit=400, epsabs=1e-12)  # fmt: skip
        assert inside == pytest.approx(2.0 * VOLUME[dim] * a**dim, rel=2e-4)
    assert list(sol.lagrangian_radius([big_r, 1.2 * big_r], t)) == [big_r, 1.2 * big_r]


RZ_CASE = {
    "domain": {"dimension": 2, "geometry": "axisymmetric", "symmetry": ["y"]},
    "materials": {"gas": {"eos": "ideal_gas", "gamma": 5 / 3}},
    "bodies": [{"material": "gas", "rho": 1.0, "spacing": 0.02, "lattice": "hcp",
                "shape": {"kind": "rectangle", "lo": [0.0, 0.0], "hi": [0.5, 0.5]}}],
    "deposits": [{"energy": 0.5, "position": [0.0, 0.0]}],
    "solver": {"t_end": 0.05},
}  # fmt: skip


def _rz_snapshot(stretch_axis: float, seed: int = 3) -> tuple[dict, dict]:
    """RZ_CASE's rings carried to where the exact flow puts their gas at t = 0.05, those it
    puts within 0.048 m (4 h, h = 0.012) of the axis stretched by `stretch_axis` about the
    centre; rows shuffled (ids kept)."""
    from fvsph_cli.analysis.runs import initial_particles
    from fvsph_cli.case import loads_case
    from fvsph_cli.case.load import dump_case

    case = loads_case(dump_case(RZ_CASE))
    x0 = initial_particles(case)[0]
    sol = SedovSolution(5 / 3)
    t = 0.05
    r0 = np.linalg.norm(x0[:, :2], axis=1)
    x = x0 * (sol.lagrangian_radius(r0, t) / r0)[:, None]
    x *= np.where(x[:, 0] < 0.048, stretch_axis, 1.0)[:, None]
    order = np.random.default_rng(seed).permutation(r0.size)
    r = np.linalg.norm(x[order, :2], axis=1)
    snap = {"time": t, "position": x[order], "id": order, "mass": 2 * np.pi * x0[order, 0],
            "smoothing_length": np.full(r.size, 0.012),
            "density": sol.profile(r, t)["rho"]}  # fmt: skip
    return snap, case


def test_positions_against_the_exact_flow_in_rz():
    """Rings carried to where the exact flow puts their gas read 0 in every position metric
    (shell, worst sector, axis, off axis); those within 4 h of the axis (8 degrees at the
    shell) stretched by 2 %: the axis reads +2 %, the
    rings at 20-70 degrees 0, the worst sector is the one at the axis, part of it stretched."""
    snap, case = _rz_snapshot(1.0)
    m = sedov_metrics(snap, case)
    for key in ("shell_position_error", "shell_position_error_worst_sector",
                "axis_position_error", "off_axis_position_error"):  # fmt: skip
        assert abs(m[key]) < 2e-4, (key, m[key])
    m = sedov_metrics(*_rz_snapshot(1.02))
    assert m["axis_position_error"] == pytest.approx(0.02, abs=2e-4)
    assert abs(m["off_axis_position_error"]) < 2e-4
    assert m["shell_position_error_sector_deg"] == 0.0
    assert 0.002 < m["shell_position_error_worst_sector"] < 0.018
    assert 0.0 < m["shell_position_error"] < 0.002  # mass-weighted: rings near the axis are light


def test_positions_of_an_empty_shell_band_are_nan():
    """No gas from 0.8-0.98 R in the snapshot (here the rings beyond 0.2 m dropped; a body
    smaller than the blast): the shell and sector metrics are nan, not an error."""
    snap, case = _rz_snapshot(1.0)
    keep = np.linalg.norm(snap["position"][:, :2], axis=1) < 0.2  # the rings inside 0.2 m
    m = sedov_metrics({k: (v[keep] if np.ndim(v) else v) for k, v in snap.items()}, case)
    assert np.isnan(m["shell_position_error"]) and np.isnan(m["shell_position_error_worst_sector"])


def _octant_case(spacing: float) -> dict:
    return {
        "domain": {"dimension": 3, "symmetry": ["x", "y", "z"]},
        "materials": {"gas": {"eos": "ideal_gas", "gamma": 5 / 3}},
        "bodies": [{"material": "gas", "rho": 1.0, "spacing": spacing}],
        "deposits": [{"energy": 0.125, "position": [0.0, 0.0, 0.0], "radius": 0.0}],
    }


def test_metrics_of_the_exact_profile_on_a_lattice():
    """Particles carrying the exact (and the kernel-smoothed exact) density: the estimators
    find what the module docstring says."""
    x, s = _octant_lattice(40)
    case = _octant_case(s)
    sol = SedovSolution(5 / 3)
    t = 0.05
    big_r = float(sol.shock_radius(t))
    r = np.linalg.norm(x, axis=1)
    snap = {"time": t, "position": x, "smoothing_length": np.full(r.shape, 1.2 * s)}
    m = sedov_metrics(dict(snap, density=sol.profile(r, t)["rho"]), case)
    assert m["energy_total"] == 1.0
    assert m["shock_radius_exact"] == pytest.approx(big_r)
    # unsmoothed: the peak is a shell just inside R, the fall to half height within a shell
    assert -1.5 * m["bin_width"] < m["shock_radius"] - big_r < 0
    assert abs(m["shock_radius_outer"] - big_r) < m["bin_width"]
    assert m["l1_density"] < 0.02
    # kernel-smoothed at h: the peak moves in by a few per cent, the half height out
    grid = np.linspace(1e-4, r.max(), 600)
    smooth = np.interp(r, grid, smoothed_density(sol, grid, t, 1.2 * s))
    ms = sedov_metrics(dict(snap, density=smooth), case)
    assert -0.06 < ms["shock_radius_error"] < -0.01
    assert 0.0 < ms["shock_radius_outer_error"] < 0.05
    assert ms["shock_radius_smoothed_exact"] == pytest.approx(ms["shock_radius"], abs=0.3 * s)
    assert ms["l1_density_smoothed"] < 0.02


def test_shock_from_profile_and_bins():
    c = np.arange(10) + 0.5
    m = np.array([0, 0.5, 1, 2, 3, 4, 3, 1, 1, 1], float)
    est = shock_from_profile(c, m, 1.0)
    assert est["peak_density"] == 4.0
    assert est["peak"] == pytest.approx(5.5)  # symmetric neighbours: the vertex is the shell
    assert est["outer"] == pytest.approx(6.5 + 0.5 / 2.0)  # 2.5 crossed between 3 and 1
    edges, mean, count = shell_profile(np.array([0.1, 0.2, 1.5, 9.0]), np.ones(4), 1.0, 2.0)
    assert list(edges) == [0.0, 1.0, 2.0] and list(count) == [2, 1] and list(mean) == [1, 1]


def test_metrics_need_a_sedov_case():
    case = _octant_case(0.1)
    case["deposits"][0]["position"] = [0.1, 0.0, 0.0]
    with pytest.raises(ValueError, match="symmetry plane x"):
        sedov_metrics({"time": 0.1, "position": np.zeros((1, 3))}, case)
    case["deposits"] = []
    with pytest.raises(ValueError, match="exactly one"):
        sedov_metrics({"time": 0.1, "position": np.zeros((1, 3))}, case)


# --------------------------------------------------------------------------- a reduced run

# cases/sedov_3d.toml at 12^3 particles in the octant (spacing 1/24), to t = 0.02 (52 steps)
REDUCED = [
    "bodies.0.spacing=0.041666666666666664",
    "solver.t_end=0.02",
    "output.every=0.02",
    'solver.method="fvsph"',
]


def test_reduced_sedov_run(run_case_file):
    outdir, summary = run_case_file("sedov_3d.toml", REDUCED)
    assert summary["status"] == "done"
    assert summary["n_particles"] == 12**3
    assert abs(summary["energy"]["relative_error"]) < 2e-3  # measured -6.5e-4
    case, snaps = load_run(outdir)
    m = sedov_metrics(snaps[-1], case)
    assert m["shock_radius_exact"] == pytest.approx(0.24083, rel=1e-4)
    # measured -0.5 % here; -0.1 % to -2.8 % at spacings 1/20 to 1/32 and t = 0.02 to 0.05,
    # -1.5 % for the full case (docs/sedov.md). A factor 2 in the blast energy moves R by 15 %,
    # a deposit that ignored the mirrors (1/8 of E) by -34 %.
    assert abs(m["shock_radius_error"]) < 0.04, m
    assert 1.2 < m["peak_density"] < 2.0  # measured 1.39: 12 particles per radius smear it
    # the command line reports the same
    from click.testing import CliRunner

    from fvsph_cli.cli import main

    res = CliRunner().invoke(main, ["compare", str(outdir)])
    assert res.exit_code == 0, res.output
    assert "Sedov blast" in res.output and f"{m['shock_radius']:.4f}" in res.output


@pytest.mark.slow  # the whole cube and its octant, side by side
def test_octant_equals_whole_cube(run_case_file):
    """Three mirror planes and energy / 8 give the whole cube's blast (spacing 1/20)."""
    coarse = ["bodies.0.spacing=0.05", "solver.t_end=0.02", "output.every=0.02"]
    full = ["domain.symmetry=[]", "bodies.0.shape.lo=[-0.5, -0.5, -0.5]", "deposits.0.energy=1.0"]
    out_oct, s_oct = run_case_file("sedov_3d.toml", coarse, tag="octant")
    out_cube, s_cube = run_case_file("sedov_3d.toml", coarse + full, tag="cube")
    assert (s_oct["n_particles"], s_cube["n_particles"]) == (10**3, 20**3)
    assert s_cube["energy"]["initial"] == pytest.approx(8 * s_oct["energy"]["initial"], rel=1e-9)
    m_oct = sedov_metrics(load_run(out_oct)[1][-1], load_run(out_oct)[0])
    m_cube = sedov_metrics(load_run(out_cube)[1][-1], load_run(out_cube)[0])
    assert m_oct["energy_total"] == m_cube["energy_total"] == 1.0
    assert m_oct["shock_radius"] == pytest.approx(m_cube["shock_radius"], rel=1e-3)
    assert m_oct["l1_density"] == pytest.approx(m_cube["l1_density"], rel=1e-2)
