"""Curvilinear pair terms (methods/rings.py): the axis in balance, energy and z-momentum
conserved, the refusals, and the three geometries' runs against exact answers."""

import numpy as np
import pytest

from fvsph_cli.analysis.compare import run_metrics
from fvsph_cli.analysis.cutplane import charge_axis, section
from fvsph_cli.analysis.runs import load_run
from fvsph_cli.case import loads_case
from fvsph_cli.case.errors import CaseError
from fvsph_cli.simulate import prepare
from fvsph_cli.solver.evaluate import Evaluator

GAS_RZ = """
[domain]
dimension = 2
geometry = "axisymmetric"
[materials.gas]
eos = "ideal_gas"
gamma = 1.4
[[bodies]]
material = "gas"
shape = { kind = "rectangle", lo = [0.0, 0.0], hi = [0.1, 0.1] }
spacing = 0.005
rho = 1.0
p = 1e5
[solver]
method = "fvsph"
t_end = 1e-5
"""


def _at_rest(overrides=()):
    case = loads_case(GAS_RZ, list(overrides))
    state = prepare(case)
    Evaluator(case)(state)
    return state


@pytest.mark.parametrize("method", ["fvsph", "standard"])
def test_uniform_gas_is_in_balance_up_to_the_axis(method):
    """At uniform pressure the pressure sum balances the hoop term p/(rho r) on every ring
    inside the body, the rings next to the axis included: the ghosts across the axis enter
    with r < 0. With |r| there the first ring was pushed off the axis at 0.57 p/(rho dx)."""
    state = _at_rest([f"solver.method={method}"])
    scale = 1e5 / (1.0 * 0.005)  # p / (rho dx)
    inside = (state.x[:, 0] < 0.06) & (np.abs(state.x[:, 1] - 0.05) < 0.02)
    assert inside.sum() >= 12 * 8
    # what is left is the lattice's first-order consistency error times p/(rho r): 5e-5 to
    # 1.3e-2 of p/(rho dx) on the first ring, by method and h_factor (1.2 to 2.0)
    assert np.abs(state.acc[inside]).max() < 2e-2 * scale
    assert np.abs(state.drho[inside]).max() < 1e-12  # at rest


GAS_1D = """
[domain]
dimension = 1
geometry = "spherical"
[materials.gas]
eos = "ideal_gas"
gamma = 1.4
[[bodies]]
material = "gas"
shape = { kind = "segment", x0 = 0.0, x1 = 0.1 }
spacing = 0.005
rho = 1.0
p = 1e5
[solver]
t_end = 1e-5
"""


@pytest.mark.parametrize("geometry", ["spherical", "cylindrical"])
@pytest.mark.parametrize(("method", "bound"), [("fvsph", 0.03), ("standard", 0.1)])
def test_uniform_gas_is_in_balance_at_the_centre_in_1d(geometry, method, bound):
    """The first shells at rest, uniform pressure, h_factor 1.2-2.0: measured at most 1.9e-2
    (fvsph) and 9.2e-2 (standard, h_factor 1.2) of p/(rho dr). Exact shell volumes as masses
    gave the first spherical shell 1.33 cells of area and pushed it at 0.31-0.48."""
    for h_factor in (1.2, 1.5, 2.0):
        overrides = [f"domain.geometry={geometry}", f"solver.method={method}",
                     f"solver.h_factor={h_factor}"]  # fmt: skip
        case = loads_case(GAS_1D, overrides)
        state = prepare(case)
        Evaluator(case)(state)
        first = state.x[:, 0] < 0.025
        assert np.abs(state.acc[first, 0]).max() < bound * 1e5 / 0.005, h_factor


def test_refusals_name_the_key(tmp_path):
    cases = {
        "domain.geometry": ["domain.geometry=spherical"],
        "domain.symmetry.0": ['domain.symmetry=["x"]'],
        "solver.method": ["solver.method=gradh"],
        "solver.fvsph.form": ["solver.fvsph.form=literal"],
        "output.formats.0": ['domain.geometry="cartesian"', 'output.formats=["revolved"]'],
    }
    for path, overrides in cases.items():
        with pytest.raises(CaseError) as err:
            loads_case(GAS_RZ, overrides)
        assert err.value.path == path, (path, str(err.value))
    wall = GAS_RZ + "[[walls]]\npoint = [0.1, 0.0]\nnormal = [-1.0, 0.0]\n"
    with pytest.raises(CaseError, match="normal to the axis") as err:
        loads_case(wall, [])
    assert err.value.path == "walls.0.normal"


REDUCED_SEDOV = ["bodies.0.spacing=0.02", "solver.t_end=0.03", "output.every=0.03"]


def test_reduced_sedov_in_rz(run_case_file):
    """635 rings to t = 0.03 s at the case's cfl (0.04) and density_bound_below (0.95, 33
    resets here): the spherical blast's radius, the axis against the rest and energy to 1e-4
    (the case to 0.05 s at 0.005: docs/axisymmetric.md); energy to time-step error: halving
    cfl from 0.1 divides it by 3.6."""
    outdir, summary = run_case_file("sedov_rz.toml", REDUCED_SEDOV)
    assert summary["status"] == "done"
    assert summary["density_bound_resets"] > 0  # the case's bound acts (33 here)
    final = run_metrics(outdir)["final"]
    assert final["energy_total"] == 1.0  # the half above z = 0 holds half of it
    assert abs(final["shock_radius_error"]) < 0.04, final  # measured -2.05 %
    assert final["axis_vs_off_axis"] < 0.1, final  # measured 0.050
    assert abs(summary["energy"]["relative_error"]) < 1e-4, summary["energy"]  # -7.3e-5
    # the gas the shock swept last, against where the exact flow carries it: +1.4 % here
    # (+0.2 % for the case at 0.005); the gas near the axis behind it lags, -6.6 % at this
    # resolution (-3.2 % at 20-70 degrees; -1.4 % against -0.3 % at 0.005)
    assert abs(final["shell_position_error"]) < 0.03, final
    assert final["axis_position_error"] > -0.12, final
    errors = []
    for cfl in (0.1, 0.05):
        _, run = run_case_file("sedov_rz.toml", [*REDUCED_SEDOV, f"solver.cfl={cfl}"],
                               tag=f"cfl{cfl:g}")  # fmt: skip
        errors.append(run["energy"]["relative_error"])
    assert errors[0] / errors[1] > 3.0, errors  # an axis-pair energy error would not shrink


def test_sedov_in_1d_spherical(run_case_file):
    """250 shells to t = 0.05 s (the case has 500): the shock radius within 2 % of the exact
    one (measured -0.6 %; -0.4 and -0.2 % at 500 and 1,000 shells), L1 of the density against
    the exact profile (0.030; 0.0135 and 0.0070: first order), and energy to 1e-4 (-8.0e-5;
    -1.7e-5 at 500 shells)."""
    outdir, summary = run_case_file("sedov_spherical_1d.toml", ["bodies.0.spacing=0.002"])
    assert summary["status"] == "done"
    final = run_metrics(outdir)["final"]
    assert abs(final["shock_radius_error"]) < 0.02, final
    assert final["l1_density"] < 0.035, final
    assert 3.4 < final["peak_density"] < 4.0, final  # 3.63 of the exact 4
    assert abs(summary["energy"]["relative_error"]) < 1e-4, summary["energy"]


def test_sphere_detonates_outwards_at_d(run_case_file):
    """The TNT sphere at 0.2 mm: the front on D t to within 2 spacings; the peak short of
    p_CJ by the kernel's cut of the spherical Taylor wave's square-root slope (-22 % here,
    -11 % at 0.05 mm: docs/axisymmetric.md)."""
    outdir, summary = run_case_file("tnt_sphere_1d.toml", ["bodies.0.spacing=2e-4"])
    assert summary["status"] == "done"
    assert abs(summary["energy"]["relative_error"]) < 1e-4  # measured 3.9e-5
    final = run_metrics(outdir)["final"]
    assert abs(final["front_error_spacings"]) < 2.0, final  # measured -0.47
    assert -0.3 < final["cj_jwl_error"]["pressure"] < -0.1, final


def test_charge_in_rz_runs_and_conserves_energy(run_case_file):
    overrides = ["solver.t_end=7.2e-6", "output.times=[7.2e-6]"]
    outdir, summary = run_case_file("shaped_charge_rz.toml", overrides)
    assert summary["status"] == "done"
    assert abs(summary["energy"]["relative_error"]) < 1e-4
    case, snaps = load_run(outdir)
    snap = snaps[-1]
    momentum_z = (snap["mass"] * snap["velocity"][:, 1]).sum()
    scale = (snap["mass"] * np.abs(snap["velocity"][:, 1])).sum()
    # the pairs across the axis take r with its sign (consistency up to the axis), which
    # trades z-momentum conservation there: measured 3.5e-4 (fvsph; standard 4.7e-5)
    assert abs(momentum_z) < 1e-3 * scale
    assert summary["dimension"] == 2
    # fvsph plot draws the meridian plane mirrored across the axis; the axis is r = 0
    sec = section(snap, case, 1.96e-3)
    assert sec["h"].shape[0] == 2 * snap["position"].shape[0]
    assert np.allclose(np.sort(sec["h"]), -np.sort(sec["h"])[::-1])
    origin, direction = charge_axis(case)
    assert np.allclose(direction, [0.0, 1.0, 0.0]) and not origin.any()


def _noh_plateau(outdir):
    """Mean density and pressure of the shocked gas (a quarter to three quarters of the exact
    shock radius t/3) and the shock radius (the last shell above the mid density)."""
    _, snaps = load_run(outdir)
    s = snaps[-1]
    r, rho, p = s["position"][:, 0], s["density"], s["pressure"]
    radius = s["time"] / 3.0
    post = (r > 0.25 * radius) & (r < 0.75 * radius)
    mid = 0.5 * (16.0 + 1.0 + s["time"] / radius)  # between 16 and the inflow's 1 + t/r there
    return rho[post].mean(), p[post].mean(), r[rho > mid].max(), radius


@pytest.mark.parametrize(("method", "density_bound"), [("fvsph", 0.03), ("standard", 0.1)])
def test_noh_cylindrical_implosion(run_case_file, method, density_bound):
    """Noh's cylindrical problem at 0.005 (200 shells): the shocked gas at rest at density 16
    and pressure 16/3 behind a shock at t/3. Measured: fvsph -2.0 % and -0.8 %, shock +0.3 %;
    standard +6.2 % and +7.4 %, shock -2.1 % (standard is +3.5 % in the planar problem too;
    docs/axisymmetric.md)."""
    outdir, summary = run_case_file("noh_cylindrical_1d.toml", [f"solver.method={method}"])
    assert summary["status"] == "done"
    density, pressure, shock, exact = _noh_plateau(outdir)
    assert abs(density / 16.0 - 1.0) < density_bound, density
    assert abs(pressure / (16.0 / 3.0) - 1.0) < density_bound, pressure
    assert abs(shock - exact) < 2 * 0.005, (shock, exact)
    assert abs(summary["energy"]["relative_error"]) < 1e-4


@pytest.mark.slow
def test_sedov_rz_case_meets_the_bounds(run_case_file):
    """cases/sedov_rz.toml as it stands (9,951 rings, about 5 minutes on one core): the shock
    radius by the density peak within 2 % of the exact one (measured -1.51 %), the rings
    within two kernels of the axis within 5 % of the exact profile and of the rings off it
    (2.9 %, 3.7 %), energy to 1e-4 (-7.5e-5); the gas the shock swept last where the exact
    flow carries it (+0.2 %)."""
    outdir, summary = run_case_file("sedov_rz.toml")
    final = run_metrics(outdir)["final"]
    assert abs(final["shock_radius_error"]) < 0.02, final
    assert final["axis_vs_exact"] < 0.05 and final["axis_vs_off_axis"] < 0.05, final
    assert abs(final["shell_position_error"]) < 0.01, final
    assert abs(summary["energy"]["relative_error"]) < 1e-4, summary["energy"]


@pytest.mark.parametrize("text", [GAS_RZ, GAS_1D])
def test_a_ring_across_the_axis_fails_the_run(text):
    """A ring (shell) at r <= 0 has no volume and its hoop terms divide by r: the run fails
    with axis_crossed (summary and checkpoint as for every failure), naming it."""
    from fvsph_cli.solver.failures import Failure
    from fvsph_cli.solver.run import Run

    case = loads_case(text, [])
    state = prepare(case)
    run = Run(case, state, on_output=lambda s: None)
    info = {"iterations": 1, "change": 0.0, "worst": 0}
    run.check_state(info)  # all off the axis
    nearest = int(np.argmin(state.x[:, 0]))
    state.x[nearest, 0] = 0.0
    with pytest.raises(Failure, match="crossed the axis") as exc:
        run.check_state(info)
    assert exc.value.code == "axis_crossed" and exc.value.ids == [int(state.ids[nearest])]


def _charge_integrals(outdir, whole: float) -> dict:
    """Kinetic energy (J) and the mass (kg) faster than 2 and 4 km/s toward the cone's
    opening (-z), of the whole charge, at 14.4 and 21.6 us."""
    case, snaps = load_run(outdir)
    axial = 1 if case["domain"].get("geometry") == "axisymmetric" else 2
    out = {}
    for snap in snaps:
        t = round(snap["time"] * 1e6, 1)
        if t in (14.4, 21.6):
            m, v = snap["mass"] * whole, snap["velocity"]
            toward = -v[:, axial]
            out[t] = {"ke": 0.5 * (m * (v**2).sum(axis=1)).sum(),
                      "fast2": m[toward > 2e3].sum(), "fast4": m[toward > 4e3].sum()}  # fmt: skip
    return out


@pytest.mark.slow
def test_charge_in_rz_against_the_3d_quarter_at_the_same_spacing(run_case_file):
    """The paper's charge at 1.96 mm, fvsph, r-z (1,020 rings) against the 3D quarter (19,316
    particles, about a minute): the axis maxima are not resolved at this spacing in either
    (docs/shaped-charge.md), but what the products carry is. Measured: kinetic energy +4.4 %
    at 14.4 us and +2.0 % at 21.6 us (the r-z one within 0.7 % of its own at 0.98 mm); the
    mass faster than 2 km/s toward the opening +2.8 %, than 4 km/s -4.8 % at 21.6 us."""
    quarter, _ = run_case_file("shaped_charge_3d_quarter.toml",
                               ["output.times=[14.4e-6, 21.6e-6]"], tag="quarter")  # fmt: skip
    rings, _ = run_case_file("shaped_charge_rz.toml", tag="rz")
    q, r = _charge_integrals(quarter, 4.0), _charge_integrals(rings, 1.0)
    for t in (14.4, 21.6):
        assert abs(r[t]["ke"] / q[t]["ke"] - 1.0) < 0.05, (t, r[t], q[t])
    assert abs(r[21.6]["fast2"] / q[21.6]["fast2"] - 1.0) < 0.05, (r, q)
    assert abs(r[21.6]["fast4"] / q[21.6]["fast4"] - 1.0) < 0.10, (r, q)
