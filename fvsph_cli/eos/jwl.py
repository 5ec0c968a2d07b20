"""Jones-Wilkins-Lee equation of state of detonation products (seed eq. 7, DESIGN §4.1).

p = A(1 - w/(R1 V)) exp(-R1 V) + B(1 - w/(R2 V)) exp(-R2 V) + w rho e,  V = rho0/rho.
"""

import math

from numba import njit


@njit(cache=True)
def jwl_pressure(rho, e, rho0, A, B, R1, R2, omega):
    """Pressure of the products at density rho (kg/m^3) and specific energy e (J/kg)."""
    V = rho0 / rho
    return (
        A * (1.0 - omega / (R1 * V)) * math.exp(-R1 * V)
        + B * (1.0 - omega / (R2 * V)) * math.exp(-R2 * V)
        + omega * rho * e
    )


@njit(cache=True)
def jwl_sound_speed_sq(rho, e, rho0, A, B, R1, R2, omega):
    """Isentropic c^2 = (dp/drho)_e + (p/rho^2)(dp/de)_rho; may be < 0 far off the isentrope."""
    V = rho0 / rho
    dV_drho = -V / rho
    e1 = math.exp(-R1 * V)
    e2 = math.exp(-R2 * V)
    # d/dV of A(1 - w/(R V)) exp(-R V) = A exp(-R V) [w/(R V^2) - R (1 - w/(R V))]
    dp_dV = A * e1 * (omega / (R1 * V * V) - R1 + omega / V) + B * e2 * (
        omega / (R2 * V * V) - R2 + omega / V
    )
    p = jwl_pressure(rho, e, rho0, A, B, R1, R2, omega)
    return dp_dV * dV_drho + omega * e + p * omega / rho
