"""CJ states for the analysis: the seed's polytropic k-model (eqs. 1-3) here; the CJ point of
JWL products lives with its equation of state (`fvsph_cli/eos/jwl.py`) and is re-exported.

All quantities are SI: density kg/m^3, pressure Pa, specific internal energy J/kg, speeds m/s.
Relative volume V = rho0/rho.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from fvsph_cli.eos.base import CJState
from fvsph_cli.eos.jwl import JWL, TNT, cj_jwl

__all__ = [
    "JWL",
    "TNT",
    "CJState",
    "cj_jwl",
    "cj_k_model",
    "effective_k",
    "hugoniot_pressure",
    "jwl_pressure",
    "jwl_sound_speed",
]


def jwl_pressure(jwl: JWL, rho: ArrayLike, e: ArrayLike) -> np.ndarray:
    """JWL pressure [Pa] at density rho [kg/m^3] and specific internal energy e [J/kg]."""
    return jwl.pressure(rho, e)


def jwl_sound_speed(jwl: JWL, rho: ArrayLike, e: ArrayLike) -> np.ndarray:
    """JWL sound speed [m/s]."""
    return jwl.sound_speed(rho, e)


def hugoniot_pressure(jwl: JWL, V: ArrayLike) -> np.ndarray:
    """Products Hugoniot pressure [Pa] at relative volume V, centred at (rho0, e0, p = 0)."""
    return jwl.hugoniot_pressure(V)


def cj_k_model(rho0: float, D: float, k: float = 3.0) -> CJState:
    """CJ state of a polytropic explosive of index k (seed eqs. 1-3); c = D - u (sonic)."""
    rho = (k + 1.0) * rho0 / k  # seed eq. 1
    p = rho0 * D**2 / (k + 1.0)  # seed eq. 2
    u = D / (k + 1.0)  # seed eq. 3
    return CJState(D=D, p=p, rho=rho, u=u, c=D - u)


def effective_k(state: CJState, rho0: float) -> float:
    """Polytropic index that reproduces a CJ state: k = rho0 D^2 / p_CJ - 1 (seed eq. 2)."""
    return rho0 * state.D**2 / state.p - 1.0
