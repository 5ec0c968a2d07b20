import numpy as np
import pytest

from fvsph_cli.analysis.cj import TNT, cj_jwl, jwl_pressure, jwl_sound_speed
from fvsph_cli.eos import Material, eos_module, ideal_gas, jwl
from fvsph_cli.eos.jwl import jwl_pressure as jwl_pressure_nb
from fvsph_cli.eos.jwl import jwl_sound_speed_sq

TNT_CASE = dict(
    eos="jwl", rho0=1630.0, A=371.2e9, B=3.231e9, R1=4.15, R2=0.95, omega=0.3, e0=4.29e6, D=6930.0
)
ARGS = (1630.0, 371.2e9, 3.231e9, 4.15, 0.95, 0.3)


def test_jwl_constant_volume_explosion_state():
    # at rho0, e0: A(1 - w/R1)e^-R1 + B(1 - w/R2)e^-R2 + w rho0 e0, evaluated by hand
    hand = (
        371.2e9 * (1 - 0.3 / 4.15) * np.exp(-4.15)
        + 3.231e9 * (1 - 0.3 / 0.95) * np.exp(-0.95)
        + 0.3 * 1630.0 * 4.29e6
    )
    assert jwl_pressure_nb(1630.0, 4.29e6, *ARGS) == pytest.approx(hand, rel=1e-12)
    assert hand == pytest.approx(8.3815e9, rel=1e-4)


@pytest.mark.parametrize("rho, e", [(1630.0, 4.29e6), (2227.7, 5.5e6), (800.0, 2e6), (50.0, 1e5)])
def test_numba_jwl_matches_the_analysis_jwl(rho, e):
    assert jwl_pressure_nb(rho, e, *ARGS) == pytest.approx(float(jwl_pressure(TNT, rho, e)))
    c2 = jwl_sound_speed_sq(rho, e, *ARGS)
    assert np.sqrt(c2) == pytest.approx(float(jwl_sound_speed(TNT, rho, e)), rel=1e-10)


@pytest.mark.parametrize("rho, e", [(1630.0, 4.29e6), (2200.0, 5.0e6), (900.0, 1.5e6)])
def test_jwl_sound_speed_is_the_isentropic_derivative(rho, e):
    # c^2 = dp/drho along de = p/rho^2 drho, by finite differences
    d = 1e-4 * rho
    p = jwl_pressure_nb(rho, e, *ARGS)
    de = p / rho**2 * d
    fd = (jwl_pressure_nb(rho + d, e + de, *ARGS) - jwl_pressure_nb(rho - d, e - de, *ARGS)) / (
        2 * d
    )
    assert jwl_sound_speed_sq(rho, e, *ARGS) == pytest.approx(fd, rel=1e-6)


def test_burn_fraction_scales_pressure_not_sound_speed():
    row = jwl.params(TNT_CASE)
    p1, c1 = jwl.pressure_sound(row, 2000.0, 4.5e6, 1.0)
    p_half, c_half = jwl.pressure_sound(row, 2000.0, 4.5e6, 0.5)
    p0, c0 = jwl.pressure_sound(row, 2000.0, 4.5e6, 0.0)
    assert p_half == pytest.approx(0.5 * p1)
    assert p0 == 0.0
    assert c0 == c_half == c1 > 0.0


def test_pressure_at_the_jwl_cj_point():
    cj = cj_jwl(TNT)
    e_cj = TNT.e0 + 0.5 * cj.p * (1 / TNT.rho0 - 1 / cj.rho)  # products Hugoniot
    p, c = jwl.pressure_sound(jwl.params(TNT_CASE), cj.rho, e_cj, 1.0)
    assert p == pytest.approx(20.99e9, rel=1e-3)
    assert c == pytest.approx(cj.D - cj.u, rel=1e-6)  # sonic: D = u + c


def test_ideal_gas():
    row = ideal_gas.params({"eos": "ideal_gas", "gamma": 1.4, "rho0": 1.0})
    p, c = ideal_gas.pressure_sound(row, 0.125, 2.0, 0.0)
    assert p == pytest.approx(0.4 * 0.125 * 2.0)
    assert c == pytest.approx(np.sqrt(1.4 * p / 0.125))


def test_material_updates_only_its_own_particles():
    mat = Material.from_case("TNT", TNT_CASE)
    rho, e, lam = np.full(4, 2000.0), np.full(4, 4.5e6), np.ones(4)
    p, cs = np.full(4, -1.0), np.full(4, -1.0)
    mat.update(np.array([1, 3]), rho, e, lam, p, cs)
    assert p[0] == p[2] == -1.0 and p[1] == p[3] > 0.0 and cs[1] > 0.0
    assert mat.explosive and mat.detonation_speed() == 6930.0


def test_an_unknown_eos_is_an_error_not_a_default():
    with pytest.raises(ValueError, match="unknown equation of state 'mie_grueneisen'"):
        eos_module("mie_grueneisen")
