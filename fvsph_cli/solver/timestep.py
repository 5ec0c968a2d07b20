"""Global time step (DESIGN §4.2)."""

import math

import numpy as np
from numba import njit


@njit(cache=True)
def time_step(h, cs, v, acc, mu_max, alpha, beta, cfl):
    """dt = cfl min_i h_i / (c_i + |v_i| + 1.2 (alpha c_i + beta max_j |mu_ij|)),
    also bounded by cfl sqrt(h_i / |a_i|). Returns (dt, index of the limiting particle)."""
    best = np.inf
    arg = 0
    for i in range(h.shape[0]):
        speed = math.sqrt(v[i, 0] ** 2 + v[i, 1] ** 2 + v[i, 2] ** 2)
        signal = cs[i] + speed + 1.2 * (alpha * cs[i] + beta * mu_max[i])
        dt = h[i] / signal if signal > 0.0 else np.inf
        a = math.sqrt(acc[i, 0] ** 2 + acc[i, 1] ** 2 + acc[i, 2] ** 2)
        if a > 0.0:
            dt = min(dt, math.sqrt(h[i] / a))
        if dt < best:
            best = dt
            arg = i
    return cfl * best, arg
