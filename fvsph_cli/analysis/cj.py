"""Chapman–Jouguet (CJ) states: the seed's polytropic k-model and the CJ point of a JWL EOS.

All quantities are SI: density kg/m^3, pressure Pa, specific internal energy J/kg, speeds m/s.
Relative volume V = rho0/rho, specific volume v = 1/rho.

JWL (DESIGN 4.1):
    p = A (1 - w/(R1 V)) exp(-R1 V) + B (1 - w/(R2 V)) exp(-R2 V) + w rho e.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike


@dataclass(frozen=True)
class JWL:
    """JWL products EOS constants (SI).

    rho0 [kg/m^3] unreacted density, A, B [Pa], R1, R2, omega [-], e0 [J/kg] specific
    detonation energy, D [m/s] detonation velocity used by the programmed burn.
    """

    rho0: float
    A: float
    B: float
    R1: float
    R2: float
    omega: float
    e0: float
    D: float

    @classmethod
    def from_case(cls, mat: dict[str, Any]) -> JWL:
        """Build from a case material table (keys as the fields; other keys ignored)."""
        names = ("rho0", "A", "B", "R1", "R2", "omega", "e0", "D")
        return cls(**{k: float(mat[k]) for k in names})


#: TNT, seed table 1 (DESIGN 4.1).
TNT = JWL(1630.0, 371.2e9, 3.231e9, 4.15, 0.95, 0.3, 4.29e6, 6930.0)


@dataclass(frozen=True)
class CJState:
    """CJ state: detonation speed D, pressure p, density rho, particle velocity u, sound speed c."""

    D: float
    p: float
    rho: float
    u: float
    c: float


def _cold_terms(jwl: JWL, V: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The two exponential JWL terms p_ref(V) [Pa] and their derivative dp_ref/dV [Pa]."""
    w = jwl.omega
    x1 = np.exp(-jwl.R1 * V)
    x2 = np.exp(-jwl.R2 * V)
    p_ref = jwl.A * (1.0 - w / (jwl.R1 * V)) * x1 + jwl.B * (1.0 - w / (jwl.R2 * V)) * x2
    # d/dV [(1 - w/(R V)) e^{-R V}] = (w/(R V^2) + w/V - R) e^{-R V}
    dp_dV = jwl.A * (w / (jwl.R1 * V**2) + w / V - jwl.R1) * x1
    dp_dV = dp_dV + jwl.B * (w / (jwl.R2 * V**2) + w / V - jwl.R2) * x2
    return p_ref, dp_dV


def jwl_pressure(jwl: JWL, rho: ArrayLike, e: ArrayLike) -> np.ndarray:
    """JWL pressure [Pa] at density rho [kg/m^3] and specific internal energy e [J/kg]."""
    rho = np.asarray(rho, dtype=float)
    e = np.asarray(e, dtype=float)
    p_ref, _ = _cold_terms(jwl, jwl.rho0 / rho)
    return p_ref + jwl.omega * rho * e


def jwl_sound_speed(jwl: JWL, rho: ArrayLike, e: ArrayLike) -> np.ndarray:
    """JWL sound speed [m/s]: c^2 = (dp/drho)_e + (p/rho^2) (dp/de)_rho."""
    rho = np.asarray(rho, dtype=float)
    e = np.asarray(e, dtype=float)
    V = jwl.rho0 / rho
    p_ref, dp_dV = _cold_terms(jwl, V)
    p = p_ref + jwl.omega * rho * e
    dp_drho = -dp_dV * V / rho + jwl.omega * e  # dV/drho = -V/rho
    c2 = dp_drho + p / rho**2 * (jwl.omega * rho)
    return np.sqrt(np.maximum(c2, 0.0))


def cj_k_model(rho0: float, D: float, k: float = 3.0) -> CJState:
    """CJ state of a polytropic explosive of index k (seed eqs. 1-3); c = D - u (sonic)."""
    rho = (k + 1.0) * rho0 / k  # seed eq. 1
    p = rho0 * D**2 / (k + 1.0)  # seed eq. 2
    u = D / (k + 1.0)  # seed eq. 3
    return CJState(D=D, p=p, rho=rho, u=u, c=D - u)


def hugoniot_pressure(jwl: JWL, V: ArrayLike) -> np.ndarray:
    """Products Hugoniot pressure [Pa] at relative volume V, centred at (rho0, e0, p = 0).

    From e - e0 = p (v0 - v)/2 with v0 - v = (1 - V)/rho0, substituted in the (linear in e)
    JWL: p [1 - w (1 - V)/(2 V)] = p_ref(V) + w rho0 e0 / V.
    """
    V = np.asarray(V, dtype=float)
    p_ref, _ = _cold_terms(jwl, V)
    return (p_ref + jwl.omega * jwl.rho0 * jwl.e0 / V) / (1.0 - jwl.omega * (1.0 - V) / (2.0 * V))


def _rayleigh_speed(jwl: JWL, V: float) -> float:
    """Speed D [m/s] of the Rayleigh line from (V = 1, p = 0) through the Hugoniot at V.

    Rayleigh line: rho0^2 D^2 = p / (v0 - v)  =>  D^2 = p / (rho0 (1 - V)).
    """
    return float(np.sqrt(hugoniot_pressure(jwl, V) / (jwl.rho0 * (1.0 - V))))


def _state_on_hugoniot(jwl: JWL, V: float) -> CJState:
    """Detonation state at V on the Hugoniot, on the Rayleigh line through it."""
    D = _rayleigh_speed(jwl, V)
    p = float(hugoniot_pressure(jwl, V))
    rho = jwl.rho0 / V
    e = jwl.e0 + 0.5 * p * (1.0 - V) / jwl.rho0  # Hugoniot energy
    u = D * (1.0 - V)  # mass conservation: rho0 D = rho (D - u)
    c = float(jwl_sound_speed(jwl, rho, e))
    return CJState(D=D, p=p, rho=rho, u=u, c=c)


GOLDEN = 0.5 * (3.0 - 5.0**0.5)  # golden-section fraction


def golden_minimum(f, lo: float, hi: float, xatol: float) -> float:
    """Minimiser of a unimodal f on [lo, hi] to within xatol (golden-section search; no scipy
    here: importing scipy.optimize would double the start-up of a short run)."""
    a, b = lo, hi
    x1, x2 = a + GOLDEN * (b - a), b - GOLDEN * (b - a)
    f1, f2 = f(x1), f(x2)
    while b - a > xatol:
        if f1 <= f2:
            b, x2, f2 = x2, x1, f1
            x1 = a + GOLDEN * (b - a)
            f1 = f(x1)
        else:
            a, x1, f1 = x1, x2, f2
            x2 = b - GOLDEN * (b - a)
            f2 = f(x2)
    return 0.5 * (a + b)


def bisect_root(f, lo: float, hi: float) -> float:
    """Root of f in [lo, hi], f(lo) f(hi) < 0, by bisection down to adjacent floats."""
    f_lo = f(lo)
    while True:
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            return mid
        f_mid = f(mid)
        if f_mid == 0.0:
            return mid
        if (f_mid < 0.0) == (f_lo < 0.0):
            lo, f_lo = mid, f_mid
        else:
            hi = mid


def cj_jwl(jwl: JWL) -> CJState:
    """CJ point of the JWL products: Rayleigh line from (V = 1, p = 0) tangent to the Hugoniot.

    The tangency is the minimum of the Rayleigh speed D(V) along the Hugoniot (located by a
    golden-section search on V in (0.5, 0.99)), polished by bisection on the equivalent sonic
    condition u + c = D. Returns that minimal D, not the case's programmed-burn D.
    """
    V_min = golden_minimum(lambda V: _rayleigh_speed(jwl, V), 0.5, 0.99, 1e-10)

    def sonic(V: float) -> float:
        s = _state_on_hugoniot(jwl, V)
        return (s.u + s.c - s.D) / s.D

    lo, hi = max(0.5, V_min - 0.01), min(0.99, V_min + 0.01)
    if sonic(lo) * sonic(hi) < 0.0:
        V_min = bisect_root(sonic, lo, hi)
    return _state_on_hugoniot(jwl, V_min)


def effective_k(state: CJState, rho0: float) -> float:
    """Polytropic index that reproduces a CJ state: k = rho0 D^2 / p_CJ - 1 (seed eq. 2)."""
    return rho0 * state.D**2 / state.p - 1.0
