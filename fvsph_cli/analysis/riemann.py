"""Exact Riemann solver for the 1D Euler equations of an ideal gas (Toro 2009, chapter 4), and
of a stiffened gas p = (gamma - 1) rho e - gamma p_inf.

Units are whatever the inputs use (SI in fvsph): density, velocity, pressure; the specific
internal energy returned is e = (p + gamma p_inf) / ((gamma - 1) rho). Both sides share one
gamma and p_inf. A stiffened gas is an ideal gas in p + p_inf: with that pressure the mass,
momentum and energy equations are the ideal gas's (p_inf is constant, so its gradient and time
derivative vanish), and so are the wave relations (e.g. Ivings, Causon & Toro 1998, Int. J.
Numer. Meth. Fluids 28, 395): `exact_riemann` solves the ideal-gas problem in p + p_inf.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike


@dataclass(frozen=True)
class RiemannSolution:
    """Star region and wave speeds of one Riemann problem.

    A shock has head = tail = its speed. Speeds are in the frame of x (x0 at the diaphragm).
    """

    p_star: float
    u_star: float
    rho_star_l: float
    rho_star_r: float
    left_shock: bool
    right_shock: bool
    left_head: float
    left_tail: float
    right_tail: float
    right_head: float


def _pressure_function(p: float, rho: float, pk: float, ck: float, g: float) -> tuple[float, float]:
    """f_K(p) and f_K'(p) for one side (Toro eqs. 4.6-4.7, 4.37)."""
    if p > pk:  # shock
        a = 2.0 / ((g + 1.0) * rho)
        b = (g - 1.0) / (g + 1.0) * pk
        q = np.sqrt(a / (p + b))
        return (p - pk) * q, q * (1.0 - 0.5 * (p - pk) / (b + p))
    pr = p / pk  # rarefaction
    f = 2.0 * ck / (g - 1.0) * (pr ** ((g - 1.0) / (2.0 * g)) - 1.0)
    return f, pr ** (-(g + 1.0) / (2.0 * g)) / (rho * ck)


def _guess_pressure(rl, ul, pl, cl, rr, ur, pr, cr, g) -> float:
    """Adaptive initial guess (Toro 9.5.1): PVRS, two-rarefaction or two-shock."""
    p_pv = max(0.0, 0.5 * (pl + pr) - 0.125 * (ur - ul) * (rl + rr) * (cl + cr))  # eq. 9.28
    p_min, p_max = min(pl, pr), max(pl, pr)
    if p_max / p_min <= 2.0 and p_min <= p_pv <= p_max:
        return p_pv
    if p_pv < p_min:  # two-rarefaction approximation, eq. 9.32
        z = (g - 1.0) / (2.0 * g)
        num = cl + cr - 0.5 * (g - 1.0) * (ur - ul)
        return (num / (cl / pl**z + cr / pr**z)) ** (1.0 / z)
    # two-shock approximation, eq. 9.42
    gl = np.sqrt(2.0 / ((g + 1.0) * rl) / (p_pv + (g - 1.0) / (g + 1.0) * pl))
    gr = np.sqrt(2.0 / ((g + 1.0) * rr) / (p_pv + (g - 1.0) / (g + 1.0) * pr))
    return (gl * pl + gr * pr - (ur - ul)) / (gl + gr)


def _star_density(p: float, rho: float, pk: float, g: float) -> float:
    """Density behind the left or right wave (Toro eqs. 4.50, 4.53 / 4.57, 4.60)."""
    if p > pk:
        r = p / pk
        gm = (g - 1.0) / (g + 1.0)
        return rho * (r + gm) / (gm * r + 1.0)
    return rho * (p / pk) ** (1.0 / g)


def solve(
    rho_l: float,
    u_l: float,
    p_l: float,
    rho_r: float,
    u_r: float,
    p_r: float,
    gamma: float,
    tol: float = 1e-12,
    max_iter: int = 100,
) -> RiemannSolution:
    """Star state and wave speeds by Newton iteration on f_L(p) + f_R(p) + du = 0 (Toro 4.5).

    Raises ValueError when the data generate vacuum (pressure positivity, Toro eq. 4.40).
    """
    g = gamma
    if min(rho_l, p_l, rho_r, p_r) <= 0.0:
        raise ValueError("densities and pressures must be positive")
    cl, cr = np.sqrt(g * p_l / rho_l), np.sqrt(g * p_r / rho_r)
    du = u_r - u_l
    if 2.0 / (g - 1.0) * (cl + cr) <= du:
        raise ValueError("initial data generate vacuum")
    p = max(_guess_pressure(rho_l, u_l, p_l, cl, rho_r, u_r, p_r, cr, g), tol)
    for _ in range(max_iter):
        fl, dfl = _pressure_function(p, rho_l, p_l, cl, g)
        fr, dfr = _pressure_function(p, rho_r, p_r, cr, g)
        p_new = max(p - (fl + fr + du) / (dfl + dfr), tol * p)
        converged = 2.0 * abs(p_new - p) / (p_new + p) < tol
        p = p_new
        if converged:
            break
    else:
        raise RuntimeError("exact Riemann solver: Newton iteration did not converge")
    fl, _ = _pressure_function(p, rho_l, p_l, cl, g)
    fr, _ = _pressure_function(p, rho_r, p_r, cr, g)
    u = 0.5 * (u_l + u_r) + 0.5 * (fr - fl)  # Toro eq. 4.9
    rsl, rsr = _star_density(p, rho_l, p_l, g), _star_density(p, rho_r, p_r, g)
    speeds = _speeds(p, u, rsl, rsr, g, (u_l, p_l, cl), (u_r, p_r, cr))
    star = (float(v) for v in (p, u, rsl, rsr))
    return RiemannSolution(*star, bool(p > p_l), bool(p > p_r), *(float(v) for v in speeds))


def _speeds(p, u, rsl, rsr, g, left_state, right_state) -> tuple[float, float, float, float]:
    """(left head, left tail, right tail, right head) wave speeds (Toro eqs. 4.52, 4.55, 4.59).

    left_state, right_state: (u_K, p_K, c_K) of the initial data.
    """
    (u_l, p_l, cl), (u_r, p_r, cr) = left_state, right_state
    q = (g + 1.0) / (2.0 * g)
    if p > p_l:
        sl = u_l - cl * np.sqrt(q * p / p_l + (g - 1.0) / (2.0 * g))
        left = (sl, sl)
    else:
        left = (u_l - cl, u - np.sqrt(g * p / rsl))
    if p > p_r:
        sr = u_r + cr * np.sqrt(q * p / p_r + (g - 1.0) / (2.0 * g))
        right = (sr, sr)
    else:
        right = (u + np.sqrt(g * p / rsr), u_r + cr)
    return (*left, *right)


def star_state(
    rho_l: float, u_l: float, p_l: float, rho_r: float, u_r: float, p_r: float, gamma: float
) -> tuple[float, float, float, float]:
    """(p_star, u_star, rho_star_l, rho_star_r) of the Riemann problem."""
    s = solve(rho_l, u_l, p_l, rho_r, u_r, p_r, gamma)
    return s.p_star, s.u_star, s.rho_star_l, s.rho_star_r


def _fan(xi: np.ndarray, rho: float, u: float, c: float, g: float, sign: float):
    """State inside a rarefaction fan (Toro eqs. 4.56 left, sign = +1; 4.63 right, sign = -1)."""
    f = 2.0 / (g + 1.0) + sign * (g - 1.0) / ((g + 1.0) * c) * (u - xi)
    rho_f = rho * f ** (2.0 / (g - 1.0))
    u_f = 2.0 / (g + 1.0) * (sign * c + 0.5 * (g - 1.0) * u + xi)
    return rho_f, u_f, f ** (2.0 * g / (g - 1.0))


def exact_riemann(
    rho_l: float,
    u_l: float,
    p_l: float,
    rho_r: float,
    u_r: float,
    p_r: float,
    gamma: float,
    x: ArrayLike,
    t: float,
    x0: float = 0.0,
    p_inf: float = 0.0,
) -> dict[str, np.ndarray]:
    """Exact solution rho, u, p, e at positions x and time t > 0, diaphragm at x0; a
    stiffened gas with p_inf > 0 (module docstring)."""
    if t <= 0.0:
        raise ValueError("t must be > 0")
    g = gamma
    p_l, p_r = p_l + p_inf, p_r + p_inf  # the equivalent ideal gas
    s = solve(rho_l, u_l, p_l, rho_r, u_r, p_r, g)
    xi = (np.atleast_1d(np.asarray(x, dtype=float)) - x0) / t
    cl, cr = np.sqrt(g * p_l / rho_l), np.sqrt(g * p_r / rho_r)
    rho = np.where(xi < s.u_star, s.rho_star_l, s.rho_star_r)
    u = np.full_like(xi, s.u_star)
    p = np.full_like(xi, s.p_star)
    for side in ("left", "right"):
        left = side == "left"
        head = s.left_head if left else s.right_head
        tail = s.left_tail if left else s.right_tail
        rk, uk, pk, ck = (rho_l, u_l, p_l, cl) if left else (rho_r, u_r, p_r, cr)
        outside = xi < head if left else xi > head
        rho[outside], u[outside], p[outside] = rk, uk, pk
        fan = (xi >= head) & (xi < tail) if left else (xi > tail) & (xi <= head)
        if np.any(fan):
            rf, uf, pf = _fan(xi[fan], rk, uk, ck, g, 1.0 if left else -1.0)
            rho[fan], u[fan], p[fan] = rf, uf, pk * pf
    return {"rho": rho, "u": u, "p": p - p_inf, "e": p / ((g - 1.0) * rho) + p_inf / rho}


def exact_vacuum(
    rho_l: float, u_l: float, p_l: float, gamma: float, x: ArrayLike, t: float, x0: float = 0.0
) -> dict[str, np.ndarray]:
    """Gas on the left of x0 expanding into vacuum on the right (Toro 2009, §4.6.1): the left
    state up to the fan's head u_l - c_l, the fan (eq. 4.56) up to the vacuum front
    u_l + 2 c_l / (gamma - 1), vacuum (rho = p = 0, u = the front's speed) beyond."""
    if t <= 0.0:
        raise ValueError("t must be > 0")
    g = gamma
    cl = np.sqrt(g * p_l / rho_l)
    front = u_l + 2.0 * cl / (g - 1.0)
    xi = (np.atleast_1d(np.asarray(x, dtype=float)) - x0) / t
    rho = np.full_like(xi, rho_l)
    u = np.full_like(xi, u_l)
    p = np.full_like(xi, p_l)
    fan = (xi > u_l - cl) & (xi < front)
    rf, uf, pf = _fan(xi[fan], rho_l, u_l, cl, g, 1.0)
    rho[fan], u[fan], p[fan] = rf, uf, p_l * pf
    beyond = xi >= front
    rho[beyond], u[beyond], p[beyond] = 0.0, front, 0.0
    e = np.divide(p, (g - 1.0) * rho, out=np.zeros_like(p), where=rho > 0.0)
    return {"rho": rho, "u": u, "p": p, "e": e}
