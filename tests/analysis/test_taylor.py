"""Exact Taylor wave behind a CJ detonation lit at one end (DESIGN 5)."""

import numpy as np
import pytest
from scipy.integrate import simpson

from fvsph_cli.analysis.cj import TNT, cj_jwl, cj_k_model, jwl_sound_speed
from fvsph_cli.analysis.taylor import TaylorWave

T = 14e-6  # s
N = 40001  # points per smooth piece (Simpson)


@pytest.fixture(scope="module")
def wall():
    return TaylorWave(TNT, wall=True)


@pytest.fixture(scope="module")
def free():
    return TaylorWave(TNT, wall=False)


def integrals(wave, t):
    """Mass, momentum and total energy per unit area [kg/m^2, kg/(m s), J/m^2] of the products.

    Integrated piecewise over the smooth pieces (core, fan) with Simpson's rule.
    """
    edges = [0.0, wave.core_c * t] if wave.wall else []
    edges += [wave.rear_speed * t, wave.front_speed * t]
    totals = np.zeros(3)
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        x = np.linspace(a, b, N)
        s = wave.profile(x, t)
        dens = [s["rho"], s["rho"] * s["u"], s["rho"] * (s["e"] + 0.5 * s["u"] ** 2)]
        totals += [simpson(f, x=x) for f in dens]
    return totals


def test_wall_reference_figures(wall):
    assert wall.front_speed * T == pytest.approx(97.0e-3, abs=0.05e-3)
    assert wall.core_c * T == pytest.approx(50.6e-3, abs=0.05e-3)
    assert wall.core_p == pytest.approx(5.64e9, abs=0.005e9)
    assert wall.core_rho == pytest.approx(1460.0, abs=1.0)
    s = wall.profile(np.array([-1e-3, 10e-3, 50e-3, 96.9e-3, 97.1e-3]), T)
    assert np.isnan(s["rho"][0])
    np.testing.assert_allclose(s["p"][1:3], wall.core_p, rtol=1e-12)
    np.testing.assert_allclose(s["u"][1:3], 0.0, atol=1e-9)
    assert s["p"][3] == pytest.approx(cj_jwl(TNT).p, rel=0.01)  # just behind the front
    assert (s["rho"][4], s["u"][4], s["p"][4], s["e"][4]) == (TNT.rho0, 0.0, 0.0, TNT.e0)


def test_fan_starts_at_cj_state(wall):
    cj = cj_jwl(TNT)
    s = wall.profile(np.array([cj.D * T]), T)
    assert s["rho"][0] == pytest.approx(cj.rho, rel=1e-9)
    assert s["u"][0] == pytest.approx(cj.u, rel=1e-9)
    assert s["p"][0] == pytest.approx(cj.p, rel=1e-9)


@pytest.mark.parametrize("is_wall", [True, False])
def test_fan_inversion_is_exact(is_wall, wall, free):
    wave = wall if is_wall else free
    x = np.linspace(wave.rear_speed * T, wave.front_speed * T, 2001)[1:]
    s = wave.profile(x, T)
    c = jwl_sound_speed(TNT, s["rho"], s["e"])
    np.testing.assert_allclose(s["u"] + c, x / T, rtol=0, atol=1e-6 * wave.front_speed)
    assert np.all(np.diff(s["rho"]) > 0) and np.all(np.diff(s["u"]) > 0)


def test_isentrope_and_riemann_invariant(wall):
    # from deep in the polytropic vacuum tail (below 1e-6 rho0) across the junction to rho_CJ
    rho = np.sort(np.append(np.geomspace(1e-6, 0.999 * wall.cj.rho, 200), 1e-6 * TNT.rho0))
    h = 1e-6 * rho
    lo, mid, hi = wall.isentrope(rho - h), wall.isentrope(rho), wall.isentrope(rho + h)
    # c^2 = dp/drho along the isentrope (JWL sound-speed formula vs finite difference)
    np.testing.assert_allclose((hi["p"] - lo["p"]) / (2 * h), mid["c"] ** 2, rtol=1e-5)
    # de = (p/rho^2) drho
    np.testing.assert_allclose((hi["e"] - lo["e"]) / (2 * h), mid["p"] / rho**2, rtol=1e-5)
    # C- invariant on the fan: du = (c/rho) drho
    np.testing.assert_allclose((hi["u"] - lo["u"]) / (2 * h), mid["c"] / rho, rtol=1e-5)


def test_wall_conserves_mass_momentum_energy(wall):
    mass, mom, energy = integrals(wall, T)
    front = wall.front_speed * T
    assert mass == pytest.approx(TNT.rho0 * front, rel=1e-6)
    assert mom == pytest.approx(wall.core_p * T, rel=1e-6)  # wall force p_core for time t
    assert energy == pytest.approx(TNT.rho0 * TNT.e0 * front, rel=1e-6)


def test_free_end_conserves_mass_momentum_energy(free):
    assert free.u_escape == pytest.approx(-7462.0, abs=0.5)
    assert np.isnan(free.core_p)
    mass, mom, energy = integrals(free, T)
    front = free.front_speed * T
    assert mass == pytest.approx(TNT.rho0 * front, rel=1e-6)
    assert abs(mom) < 1e-6 * TNT.rho0 * free.cj.u * front
    assert energy == pytest.approx(TNT.rho0 * TNT.e0 * front, rel=1e-6)
    s = free.profile(np.array([1.01 * free.u_escape * T, 0.99 * free.u_escape * T]), T)
    assert s["rho"][0] == 0.0 and s["p"][0] == 0.0
    assert 0.0 < s["rho"][1] < 1e-3 * TNT.rho0


def test_self_similar(wall):
    x = np.linspace(1e-4, 0.099, 101)
    a, b = wall.profile(x, T), wall.profile(2 * x, 2 * T)
    for k in ("rho", "u", "p", "e"):
        np.testing.assert_allclose(a[k], b[k], rtol=1e-12)


def test_rejects_non_sonic_front_and_bad_time(wall):
    with pytest.raises(ValueError):
        TaylorWave(TNT, wall=True, cj=cj_k_model(TNT.rho0, TNT.D))
    with pytest.raises(ValueError):
        wall.profile(np.array([0.0]), 0.0)
