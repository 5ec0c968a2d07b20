"""Mie-Grueneisen pressure on a linear shock Hugoniot (Us = c0 + s up), the EOS of a condensed
material that is neither products nor gas: here the unreacted explosive ahead of the burn
(issue 13), later the inert solids.

With compression eta = 1 - rho0/rho, the reference curve is the principal Hugoniot from
(rho0, p = 0, e = 0) (Rankine-Hugoniot with Us = c0 + s up):

    p_H = rho0 c0^2 eta / (1 - s eta)^2,   e_H = p_H eta / (2 rho0),

and off it the Grueneisen term with rho Gamma = rho0 Gamma0 (Meyers, *Dynamic Behavior of
Materials*, 1994, eqs. 5.13-5.15; the form of LS-DYNA's *EOS_GRUNEISEN without its cubic terms):

    p = p_H + Gamma0 rho0 (e - e_H).

Below rho0 the Hugoniot is replaced by its tangent p = rho0 c0^2 eta. The pressure is floored
at 0: SPH particles under tension clump (the tensile instability), and an explosive that is
not yet lit in this model only has to push back when compressed.
"""

from __future__ import annotations

from numba import njit

#: compressions are capped a little short of the Hugoniot's pole at eta = 1/s
POLE_FRACTION = 0.95


@njit(cache=True, inline="always")
def hugoniot_pressure_sound_sq(rho, e, rho0, c0, s, gamma0):
    """(p, c^2) at density rho (kg/m^3) and specific energy e (J/kg, 0 at rest at rho0).

    c^2 = (dp/drho)_e + (p/rho^2)(dp/de)_rho, with (dp/de)_rho = Gamma0 rho0 and
    (dp/drho)_e = (rho0/rho^2)[p_H' (1 - Gamma0 eta / 2) - Gamma0 p_H / 2], ' = d/d eta.
    """
    eta = 1.0 - rho0 / rho
    if eta > 0.0:
        eta = min(eta, POLE_FRACTION / s) if s > 0.0 else eta
        denom = 1.0 - s * eta
        p_h = rho0 * c0 * c0 * eta / (denom * denom)
        dp_h = rho0 * c0 * c0 * (1.0 + s * eta) / (denom * denom * denom)
    else:
        p_h = rho0 * c0 * c0 * eta
        dp_h = rho0 * c0 * c0
    e_h = p_h * eta / (2.0 * rho0)
    p = p_h + gamma0 * rho0 * (e - e_h)
    dp_drho = rho0 / (rho * rho) * (dp_h * (1.0 - 0.5 * gamma0 * eta) - 0.5 * gamma0 * p_h)
    if p < 0.0:
        return 0.0, max(dp_drho, 0.0)
    return p, max(dp_drho + p * gamma0 * rho0 / (rho * rho), 0.0)


def hugoniot_pressure(rho: float, rho0: float, c0: float, s: float) -> float:
    """p_H (Pa) on the principal Hugoniot at density rho (for tests and docs; no cap)."""
    eta = 1.0 - rho0 / rho
    return rho0 * c0 * c0 * eta / (1.0 - s * eta) ** 2


def von_neumann_state(D: float, rho0: float, c0: float, s: float) -> tuple[float, float]:
    """(p, rho) of the unreacted Hugoniot on the Rayleigh line of speed D: the von Neumann
    spike of a ZND detonation at D (Us = D, up = (D - c0)/s)."""
    up = (D - c0) / s
    return rho0 * D * up, rho0 * D / (D - up)
