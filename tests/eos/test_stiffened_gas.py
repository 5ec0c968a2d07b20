"""The stiffened gas (water): its pressure and sound speed, its case rules, the exact Riemann
solution it is checked against, and the SPH water shock tube against that solution."""

from pathlib import Path

import numpy as np
import pytest

from fvsph_cli.analysis.compare import run_metrics
from fvsph_cli.analysis.riemann import exact_riemann
from fvsph_cli.case import CaseError, loads_case
from fvsph_cli.eos import stiffened_gas

CASES = Path(__file__).resolve().parents[2] / "cases"
WATER = stiffened_gas.PRESETS["water"]
PARAMS = stiffened_gas.params(WATER)


def test_pressure_and_sound_speed_by_hand():
    rho, e = 1100.0, 3.0e6
    p, c = stiffened_gas.pressure_sound(PARAMS, rho, e, 0.0)
    assert p == pytest.approx(3.4 * 1100.0 * 3.0e6 - 4.4 * 6e8, rel=1e-14)
    assert c == pytest.approx(np.sqrt(4.4 * (p + 6e8) / 1100.0), rel=1e-14)
    # water at rest at 1 bar: the fit's sound speed, sqrt(4.4 (6e8 + 1e5) / 1000) = 1625 m/s
    u0 = (1e5 + 4.4 * 6e8) / (3.4 * 1000.0)
    assert stiffened_gas.pressure_sound(PARAMS, 1000.0, u0, 0.0)[1] == pytest.approx(1625.0, 1e-3)


@pytest.mark.parametrize("rho, e", [(1000.0, 8e5), (1200.0, 1.5e6), (900.0, 7e5)])
def test_sound_speed_is_the_isentropic_derivative(rho, e):
    d = 1e-5 * rho
    p = stiffened_gas.pressure_sound(PARAMS, rho, e, 0.0)[0]
    de = p / rho**2 * d  # de = p / rho^2 drho along an isentrope
    lo = stiffened_gas.pressure_sound(PARAMS, rho - d, e - de, 0.0)[0]
    hi = stiffened_gas.pressure_sound(PARAMS, rho + d, e + de, 0.0)[0]
    c = stiffened_gas.pressure_sound(PARAMS, rho, e, 0.0)[1]
    assert c**2 == pytest.approx((hi - lo) / (2 * d), rel=1e-6)


CASE = """
[materials.water]
preset = "water"
[[bodies]]
material = "water"
shape = {{ kind = "segment", x0 = 0.0, x1 = 1.0 }}
particles = 10
{state}
[solver]
t_end = 1e-4
"""


def test_a_body_gets_u_from_p_and_p_from_u():
    body = loads_case(CASE.format(state="p = 1e9"))["bodies"][0]
    assert body["u"] == pytest.approx((1e9 + 4.4 * 6e8) / (3.4 * 1000.0), rel=1e-14)
    body = loads_case(CASE.format(state="u = 8e5"))["bodies"][0]
    assert body["p"] == pytest.approx(3.4 * 1000.0 * 8e5 - 4.4 * 6e8, rel=1e-12)
    default = loads_case(CASE.format(state=""))["bodies"][0]
    assert default["p"] == 1e5 and default["rho"] == 1000.0  # the preset's p0 and rho0


@pytest.mark.parametrize(
    "state, path", [("p = 1e9\nu = 1e6", "bodies.0"), ("u = 1e5", "bodies.0.u")]
)
def test_inconsistent_or_tensile_states_are_refused(state, path):
    with pytest.raises(CaseError) as err:
        loads_case(CASE.format(state=state))
    assert err.value.path == path


def test_exact_solution_satisfies_the_shock_jump_conditions():
    # the p + p_inf transform, checked independently: mass and momentum fluxes through the
    # right-running shock are equal on both sides, and its energy jump obeys the Hugoniot
    # e1 - e0 = (p1 + p0) (1/rho0 - 1/rho1) / 2 of the stiffened gas itself
    g, p_inf = WATER["gamma"], WATER["p_inf"]
    t, x = 1e-4, np.linspace(-0.5, 0.5, 20001)
    ex = exact_riemann(1000.0, 0.0, 1e9, 1000.0, 0.0, 1e5, g, x, t, 0.0, p_inf)
    k = np.flatnonzero(np.diff(ex["rho"]) < -50.0)[-1]  # the shock: the last density drop
    behind, ahead = k - 5, k + 5
    s = x[k] / t  # shock speed
    r0, u0, p0, e0 = (ex[q][ahead] for q in ("rho", "u", "p", "e"))
    r1, u1, p1, e1 = (ex[q][behind] for q in ("rho", "u", "p", "e"))
    assert r1 * (u1 - s) == pytest.approx(r0 * (u0 - s), rel=1e-3)
    assert r1 * (u1 - s) ** 2 + p1 == pytest.approx(r0 * (u0 - s) ** 2 + p0, rel=1e-3)
    assert e1 - e0 == pytest.approx(0.5 * (p1 + p0) * (1 / r0 - 1 / r1), rel=1e-3)
    assert p1 == pytest.approx(4.5576e8, rel=1e-4) and u1 == pytest.approx(231.6, rel=1e-3)
    # and the EOS of the module gives back the exact solution's pressure from its (rho, e)
    for i in (behind, ahead, 0):
        p = stiffened_gas.pressure_sound(PARAMS, ex["rho"][i], ex["e"][i], 0.0)[0]
        assert p == pytest.approx(ex["p"][i], rel=1e-9, abs=1e-3)


@pytest.fixture(scope="module")
def water_runs(tmp_path_factory):
    from fvsph_cli.case import dump_case, load_case
    from fvsph_cli.simulate import run_case

    out = {}
    for spacing in (5e-3, 2.5e-3):
        overrides = [f"bodies.0.spacing={spacing}", f"bodies.1.spacing={spacing}"]
        case = load_case(CASES / "water_tube_1d.toml", overrides)
        outdir = tmp_path_factory.mktemp("water") / "run"
        summary = run_case(case, dump_case(case), outdir, verbosity=-1)
        out[spacing] = (summary, run_metrics(outdir))
    return out


def test_water_tube_against_the_exact_solution(water_runs):
    summary, metrics = water_runs[2.5e-3]
    assert summary["status"] == "done"
    assert abs(summary["energy"]["relative_error"]) < 1e-3
    final = metrics["final"]
    assert metrics["kind"] == "tube"
    # mean absolute errors over the half-chambers (measured 4.04 kg/m^3, 3.36 m/s, 6.87 MPa at
    # 800 particles), against rho ~ 1000, u* = 232 m/s, p* = 0.456 GPa: 0.4 %, 1.5 %, 1.5 %
    assert final["l1_density"] < 5.0
    assert final["l1_velocity"] < 4.5
    assert final["l1_pressure"] < 9.0e6


def test_water_tube_converges_under_refinement(water_runs):
    coarse, fine = (water_runs[s][1]["final"] for s in (5e-3, 2.5e-3))
    for key in ("l1_density", "l1_velocity", "l1_pressure"):
        assert fine[key] < 0.8 * coarse[key], key
