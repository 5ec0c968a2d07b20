"""CJ states: seed k-model (eqs. 1-3) and the CJ point of the TNT JWL (DESIGN 5)."""

import numpy as np
import pytest

from fvsph_cli.analysis.cj import (
    JWL,
    TNT,
    cj_jwl,
    cj_k_model,
    effective_k,
    hugoniot_pressure,
    jwl_pressure,
    jwl_sound_speed,
)


def test_from_case_ignores_extra_keys():
    mat = {"eos": "jwl", "preset": "TNT", **{k: getattr(TNT, k) for k in TNT.__dataclass_fields__}}
    assert JWL.from_case(mat) == TNT


def test_jwl_pressure_hand_value():
    # V = 1: p = A(1 - w/R1)e^-R1 + B(1 - w/R2)e^-R2 + w rho0 e0
    a = 371.2e9 * (1 - 0.3 / 4.15) * np.exp(-4.15) + 3.231e9 * (1 - 0.3 / 0.95) * np.exp(-0.95)
    expected = a + 0.3 * 1630.0 * 4.29e6
    assert jwl_pressure(TNT, 1630.0, 4.29e6) == pytest.approx(expected, rel=1e-14)
    # vectorised, and the ideal-gas limit at large expansion
    p = jwl_pressure(TNT, np.array([1630.0, 1e-3]), np.array([4.29e6, 1e5]))
    assert p.shape == (2,)
    assert p[1] == pytest.approx(0.3 * 1e-3 * 1e5, rel=1e-12)


def test_jwl_sound_speed_matches_finite_differences():
    rho, e = 2000.0, 3.0e6
    h_rho, h_e = 1e-3, 1e-1
    dp_drho = (jwl_pressure(TNT, rho + h_rho, e) - jwl_pressure(TNT, rho - h_rho, e)) / (2 * h_rho)
    dp_de = (jwl_pressure(TNT, rho, e + h_e) - jwl_pressure(TNT, rho, e - h_e)) / (2 * h_e)
    c2 = dp_drho + jwl_pressure(TNT, rho, e) / rho**2 * dp_de
    assert jwl_sound_speed(TNT, rho, e) ** 2 == pytest.approx(c2, rel=1e-7)


def test_k_model_seed_values():
    s = cj_k_model(1630.0, 6930.0, k=3.0)
    assert s.rho == pytest.approx(2173.33, abs=0.01)
    assert s.p == pytest.approx(19.57e9, rel=1e-4)
    assert s.u == pytest.approx(1732.5, rel=1e-12)
    assert s.c == pytest.approx(6930.0 - 1732.5, rel=1e-12)
    assert effective_k(s, 1630.0) == pytest.approx(3.0, rel=1e-12)


def test_jwl_cj_point_tnt():
    s = cj_jwl(TNT)
    assert s.D == pytest.approx(6928.8, abs=0.1)
    assert s.p == pytest.approx(20.99e9, rel=5e-4)
    assert s.rho == pytest.approx(2227.7, abs=0.1)
    assert s.u == pytest.approx(1859.0, abs=0.5)
    assert effective_k(s, TNT.rho0) == pytest.approx(2.73, abs=0.005)


def test_jwl_cj_point_is_sonic_tangent_and_on_hugoniot():
    s = cj_jwl(TNT)
    V = TNT.rho0 / s.rho
    # sonic (Chapman-Jouguet) condition
    assert s.u + s.c == pytest.approx(s.D, rel=1e-6)
    # on the Hugoniot, on the Rayleigh line, and mass conservation
    assert s.p == pytest.approx(float(hugoniot_pressure(TNT, V)), rel=1e-12)
    assert s.p == pytest.approx(TNT.rho0 * s.D**2 * (1 - V), rel=1e-12)
    assert TNT.rho0 * s.D == pytest.approx(s.rho * (s.D - s.u), rel=1e-12)
    # tangency: every other Hugoniot point needs a faster Rayleigh line
    Vs = np.linspace(0.55, 0.95, 401)
    D = np.sqrt(hugoniot_pressure(TNT, Vs) / (TNT.rho0 * (1 - Vs)))
    assert np.all(D >= s.D * (1 - 1e-12))


def test_cj_jwl_depends_on_constants_not_on_case_D():
    faster = JWL(**{**TNT.__dict__, "D": 9000.0})
    assert cj_jwl(faster).D == pytest.approx(cj_jwl(TNT).D, rel=1e-12)
    hotter = JWL(**{**TNT.__dict__, "e0": 1.2 * TNT.e0})
    assert cj_jwl(hotter).D > cj_jwl(TNT).D + 50.0
