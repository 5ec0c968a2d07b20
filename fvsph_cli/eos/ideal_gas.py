"""Ideal gas: p = (gamma - 1) rho e, c^2 = gamma p / rho."""

from numba import njit


@njit(cache=True)
def ideal_gas_pressure(rho, e, gamma):
    return (gamma - 1.0) * rho * e


@njit(cache=True)
def ideal_gas_sound_speed_sq(rho, e, gamma):
    return gamma * (gamma - 1.0) * e
