"""Exact 1D planar detonation lit at one end: the self-similar Taylor wave on the CJ isentrope.

A detonation lit at x = 0, t = 0 runs at the CJ speed D into explosive at rest at x > 0
(rho0, e0, p = 0). Behind it the products form a centred simple wave, x/t = u + c, on which the
C- Riemann invariant u - Phi(rho) is constant (fixed by the CJ state), with
Phi(rho) = int_0^rho c/rho' drho' along the CJ isentrope de = (p/rho^2) drho (DESIGN 5).

* wall=True: rigid wall at x = 0. The fan ends where u = 0; a stagnant core fills
  0 <= x <= c_core t.
* wall=False: free lit end into vacuum. The fan runs to the escape front x = u_escape t where
  rho -> 0, u_escape = u_CJ - Phi(rho_CJ) + Phi(0) < 0.

The explosive is taken semi-infinite (valid until the front reaches the far end). SI units.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq

from .cj import JWL, CJState, cj_jwl, jwl_pressure, jwl_sound_speed

_RHO_MIN_FRACTION = 1e-6  # isentrope integrated down to 1e-6 rho0, polytropic tail below
_N_TABLE = 4001


class TaylorWave:
    """Taylor wave behind a CJ detonation lit at x = 0, t = 0 (see module docstring).

    Attributes (SI): front_speed (= cj.D), rear_speed (x/t of the fan's rear end), and
    core_rho, core_p, core_c, core_e (wall case; nan otherwise), u_escape (free case; nan
    otherwise).
    """

    def __init__(self, jwl: JWL, wall: bool, cj: CJState | None = None) -> None:
        self.jwl = jwl
        self.wall = bool(wall)
        self.cj = cj_jwl(jwl) if cj is None else cj
        self.front_speed = self.cj.D
        self._check_sonic()
        self._build_isentrope()
        # C- invariant u - Phi(rho), Phi(0) = 0
        self._J = self.cj.u - float(self._phi(self._s_cj))
        self.core_rho = self.core_p = self.core_c = self.core_e = np.nan
        self.u_escape = np.nan
        if self.wall:
            self._build_core()
            self.rear_speed = self.core_c
        else:
            self.u_escape = self._J  # u at rho -> 0, where Phi = 0 and c = 0
            self.rear_speed = self.u_escape

    # --- construction ------------------------------------------------------------------
    def _check_sonic(self) -> None:
        """A Taylor wave needs a CJ (sonic) front: u + c = D on the JWL at the CJ point."""
        e_cj = self._energy_from_pressure(self.cj.rho, self.cj.p)
        c = float(jwl_sound_speed(self.jwl, self.cj.rho, e_cj))
        if abs(self.cj.u + c - self.cj.D) > 1e-5 * self.cj.D:
            raise ValueError("cj is not a sonic (CJ) state of this JWL: u + c != D")

    def _energy_from_pressure(self, rho: float, p: float) -> float:
        """Invert the JWL (linear in e) for e [J/kg] at (rho, p)."""
        p_ref = float(jwl_pressure(self.jwl, rho, 0.0))
        return (p - p_ref) / (self.jwl.omega * rho)

    def _rhs(self, s: float, y: np.ndarray) -> np.ndarray:
        """d/ds of (e, Phi) along the isentrope, s = ln rho: de/ds = p/rho, dPhi/ds = c."""
        rho = np.exp(s)
        p = jwl_pressure(self.jwl, rho, y[0])
        c = jwl_sound_speed(self.jwl, rho, y[0])
        return np.array([p / rho, c])

    def _build_isentrope(self) -> None:
        """Integrate e(s), Phi(s) from the CJ point down to rho_min and tabulate as splines."""
        jwl = self.jwl
        self._s_cj = float(np.log(self.cj.rho))
        self._s_min = float(np.log(_RHO_MIN_FRACTION * jwl.rho0))
        e_cj = self._energy_from_pressure(self.cj.rho, self.cj.p)
        s = np.linspace(self._s_min, self._s_cj, _N_TABLE)
        sol = solve_ivp(
            self._rhs,
            (self._s_cj, self._s_min),
            [e_cj, 0.0],
            method="DOP853",
            t_eval=s[::-1],
            rtol=1e-12,
            atol=[1e-9 * e_cj, 1e-9],
        )
        if not sol.success:
            raise RuntimeError(f"CJ isentrope integration failed: {sol.message}")
        e = sol.y[0][::-1]
        phi = sol.y[1][::-1]
        rho = np.exp(s)
        c = jwl_sound_speed(jwl, rho, e)
        # Below rho_min the exponential JWL terms vanish: polytropic gas, gamma = 1 + omega,
        # e ~ rho^omega, c ~ rho^(omega/2), so int_0^rho_min c/rho drho = 2 c_min / omega.
        self._e_min, self._c_min = float(e[0]), float(c[0])
        phi = phi - phi[0] + 2.0 * self._c_min / jwl.omega  # now Phi(0) = 0
        self._e = CubicSpline(s, e)
        self._phi = CubicSpline(s, phi)
        self._xi_table = None  # built lazily after J is known

    def _build_core(self) -> None:
        """Stagnant core state (wall case): the isentrope point where u = J + Phi = 0."""
        if self._J >= 0.0:
            raise RuntimeError("fan does not reach u = 0; no stagnant core")
        s_core = brentq(
            lambda s: self._J + float(self._phi(s)), self._s_min, self._s_cj, xtol=1e-14
        )
        self.core_rho = float(np.exp(s_core))
        self.core_e = float(self._e(s_core))
        self.core_p = float(jwl_pressure(self.jwl, self.core_rho, self.core_e))
        self.core_c = float(jwl_sound_speed(self.jwl, self.core_rho, self.core_e))

    # --- isentrope ---------------------------------------------------------------------
    def isentrope(self, rho: ArrayLike) -> dict[str, np.ndarray]:
        """CJ-isentrope state at densities 0 < rho <= rho_CJ [kg/m^3].

        Returns e [J/kg], p [Pa], c [m/s], phi = int_0^rho c/rho drho [m/s], and u [m/s] (the
        fan velocity at that density, u = u_CJ - Phi(rho_CJ) + Phi(rho)).
        """
        rho = np.atleast_1d(np.asarray(rho, dtype=float))
        s = np.log(rho)
        tail = s < self._s_min
        s_c = np.clip(s, self._s_min, self._s_cj)
        e = np.where(tail, self._e_min * np.exp(self.jwl.omega * (s - self._s_min)), self._e(s_c))
        c = jwl_sound_speed(self.jwl, rho, e)
        phi = np.where(tail, 2.0 * c / self.jwl.omega, self._phi(s_c))
        return {"e": e, "p": jwl_pressure(self.jwl, rho, e), "c": c, "phi": phi, "u": self._J + phi}

    # --- fan inversion -----------------------------------------------------------------
    def _xi_spline(self) -> CubicSpline:
        """x/t = u + c on the fan as a spline in s = ln rho (monotone increasing)."""
        if self._xi_table is None:
            s = self._phi.x
            c = jwl_sound_speed(self.jwl, np.exp(s), self._e(s))
            self._xi_table = CubicSpline(s, self._J + self._phi(s) + c)
        return self._xi_table

    def _fan_density(self, xi: np.ndarray) -> np.ndarray:
        """Density [kg/m^3] on the fan at similarity coordinate xi = x/t [m/s]."""
        spl = self._xi_spline()
        xi_min = float(spl(self._s_min))
        s = np.interp(xi, spl(spl.x), spl.x)  # initial guess, then Newton on the spline
        for _ in range(4):
            s = np.clip(s - (spl(s) - xi) / spl(s, 1), self._s_min, self._s_cj)
        rho = np.exp(s)
        # polytropic tail (free end only): xi = u_escape + (1 + 2/omega) c, c ~ rho^(omega/2)
        tail = xi < xi_min
        if np.any(tail):
            w = self.jwl.omega
            c = np.maximum(xi[tail] - self._J, 0.0) / (1.0 + 2.0 / w)
            rho[tail] = np.exp(self._s_min) * (c / self._c_min) ** (2.0 / w)
        return rho

    # --- public profile ----------------------------------------------------------------
    def profile(self, x: ArrayLike, t: float) -> dict[str, np.ndarray]:
        """Exact rho [kg/m^3], u [m/s], p [Pa], e [J/kg] at positions x [m], time t [s] > 0.

        Ahead of the front (x > D t): unreacted explosive (rho0, u = 0, p = 0, e = e0).
        Wall case: x < 0 is outside the domain (all nan). Free case: beyond the escape front
        (x < u_escape t) is vacuum, reported as rho = p = 0 and u = e = 0.
        """
        if t <= 0.0:
            raise ValueError("t must be > 0")
        x = np.atleast_1d(np.asarray(x, dtype=float))
        xi = x / t
        jwl = self.jwl
        rho = np.full_like(xi, jwl.rho0)
        u = np.zeros_like(xi)
        p = np.zeros_like(xi)
        e = np.full_like(xi, jwl.e0)
        # region tests on x against speed * t, so that x = D t itself is products
        x_rear, x_front = self.rear_speed * t, self.front_speed * t
        fan = (x > x_rear) & (x <= x_front)
        if self.wall:
            fan |= x == x_rear
        if np.any(fan):
            xi_f = np.clip(xi[fan], self.rear_speed, self.front_speed)
            rho_f = self._fan_density(xi_f)
            st = self.isentrope(rho_f)
            rho[fan], u[fan], p[fan], e[fan] = rho_f, st["u"], st["p"], st["e"]
        if self.wall:
            core = (x >= 0.0) & (x < x_rear)
            rho[core], u[core], p[core], e[core] = self.core_rho, 0.0, self.core_p, self.core_e
            for a in (rho, u, p, e):
                a[x < 0.0] = np.nan
        else:
            vac = x <= x_rear
            rho[vac], u[vac], p[vac], e[vac] = 0.0, 0.0, 0.0, 0.0
        return {"rho": rho, "u": u, "p": p, "e": e}
