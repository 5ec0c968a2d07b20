"""Equations of state, dispatched per material from a flat parameter table.

Row layout of the material table (float64, one row per material), see `material_row`.
"""

import math

import numpy as np
from numba import njit

from fvsph_cli.eos.ideal_gas import ideal_gas_pressure, ideal_gas_sound_speed_sq
from fvsph_cli.eos.jwl import jwl_pressure, jwl_sound_speed_sq

EOS_JWL = 0
EOS_IDEAL_GAS = 1
# column indices of a material row
COL_EOS, COL_RHO0, COL_A, COL_B, COL_R1, COL_R2, COL_OMEGA, COL_E0, COL_D, COL_GAMMA = range(10)
N_COLS = 10


def material_row(mat: dict) -> np.ndarray:
    """Flat float64 parameter row of one resolved material table."""
    row = np.zeros(N_COLS)
    if mat["eos"] == "jwl":
        row[COL_EOS] = EOS_JWL
        for col, key in (
            (COL_RHO0, "rho0"),
            (COL_A, "A"),
            (COL_B, "B"),
            (COL_R1, "R1"),
            (COL_R2, "R2"),
            (COL_OMEGA, "omega"),
            (COL_E0, "e0"),
            (COL_D, "D"),
        ):
            row[col] = mat[key]
    else:
        row[COL_EOS] = EOS_IDEAL_GAS
        row[COL_RHO0] = mat["rho0"]
        row[COL_GAMMA] = mat["gamma"]
    return row


@njit(cache=True)
def eos_pressure_sound(params, rho, e, lam):
    """(p, c) of one particle. Explosive pressure is lam * p_JWL (programmed burn, DESIGN §4.1).

    The sound speed of explosive is that of the products at (rho, e) whatever lam is: unlit
    explosive would otherwise have c = 0 and no time-step limit (a floor the prototype needed).
    """
    if params[COL_EOS] == EOS_JWL:
        a = (params[COL_RHO0], params[COL_A], params[COL_B], params[COL_R1], params[COL_R2])
        p = jwl_pressure(rho, e, a[0], a[1], a[2], a[3], a[4], params[COL_OMEGA])
        c2 = jwl_sound_speed_sq(rho, e, a[0], a[1], a[2], a[3], a[4], params[COL_OMEGA])
        # far-expanded products can give c^2 < 0 off the isentrope; the omega term is a floor
        c2 = max(c2, params[COL_OMEGA] * (params[COL_OMEGA] + 1.0) * max(e, 0.0))
        return lam * p, math.sqrt(c2)
    g = params[COL_GAMMA]
    return ideal_gas_pressure(rho, e, g), math.sqrt(max(ideal_gas_sound_speed_sq(rho, e, g), 0.0))


@njit(cache=True)
def update_eos(material_table, material, rho, e, lam, p, cs):
    """Fill p and cs for every particle."""
    for i in range(rho.shape[0]):
        p[i], cs[i] = eos_pressure_sound(material_table[material[i]], rho[i], e[i], lam[i])
