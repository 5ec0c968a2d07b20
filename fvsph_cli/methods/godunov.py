"""Godunov SPH: each pair exchanges momentum and energy through the solution of a Riemann
problem along its axis instead of through artificial viscosity (methods 'godunov' and 'gsph').

The pair terms are those of the contact SPH of Parshikov & Medin (2002, J. Comput. Phys. 180,
358):

    drho_i/dt = 2 rho_i sum_j V_j (v_i - v*_ij) . grad_i W_ij
    dv_i/dt   = -2 sum_j m_j p*_ij / (rho_i rho_j) grad_i W_ij
    du_i/dt   = 2 sum_j m_j p*_ij / (rho_i rho_j) (v_i - v*_ij) . grad_i W_ij

with V_j = m_j / rho_j and W at h_ij. p*_ij and the contact speed u*_ij along
e_ij = (x_j - x_i)/r solve the pair's Riemann problem; momentum and total energy are conserved
pair by pair because p* and the vector v* = u* e_ij + (tangential mean) are the same for
(i, j) and (j, i) (u* along e_ji = -e_ij changes sign with it). With p* and u* the pair
means the rates are SPH's without viscosity; the Riemann solution adds the dissipation a shock
needs and no more.

- 'godunov' integrates rho with the first rate (h by eq. 14, as fvsph and standard SPH do);
- 'gsph' sums rho and h as gradh does (Price 2012's Newton iteration, `solver.gradh`'s
  tolerance), in the spirit of Inutsuka's (2002) Godunov SPH (which interpolates the volumes
  differently); the density rate is then unused.

The Riemann solver is the linearised (acoustic) one of Toro (2009, *Riemann Solvers and
Numerical Methods for Fluid Dynamics*, 3rd ed., section 9.3) with the impedances rho c of the
two sides: it needs p, rho and c from the EOS only, so it serves ideal gas, stiffened gas and
JWL alike. Its left and right states are the particles' own values (reconstruction =
"first_order") or, by default, values reconstructed to the pair's midpoint from each
particle's SPH gradient, limited against the pair difference by van Leer's limiter (MUSCL,
van Leer 1979; Inutsuka 2002 and Puri & Ramachandran 2014 reconstruct likewise): second order
in smooth flow, first order at a shock. On Sod (450 particles, 'godunov') van Leer's limiter
gave L1(rho) 0.0100, minmod 0.0141, MC 0.0096, first order 0.0475.
"""

import math

import numpy as np
from numba import njit, prange

from fvsph_cli.case.keys import STR, Key, Table
from fvsph_cli.jit import threaded_jit
from fvsph_cli.kernels import kernel_dwdr
from fvsph_cli.methods.base import ITERATION_NONE, Method
from fvsph_cli.methods.gradh import GradH
from fvsph_cli.methods.pairs import fill_value, pair_distance
from fvsph_cli.solver.ghosts import fill_ghosts

PARAMETERS = Table(
    "godunov",
    "Riemann-solver SPH (method = 'godunov'; Parshikov & Medin 2002).",
    keys=(
        Key(
            "reconstruction",
            STR,
            "muscl",
            choices=("muscl", "first_order"),
            doc="pair states: 'muscl' = reconstructed to the midpoint, van Leer limiter; "
            "'first_order' = the particles' own values (more diffusive)",
        ),
    ),
)

NO_AFFINE = np.zeros(1, dtype=np.int64)  # gradients map as vectors / tensors, never as points


@njit(cache=True)
def van_leer(a, b):
    """van Leer's (1974) harmonic-mean limiter of two slopes: 0 where they differ in sign."""
    if a * b <= 0.0:
        return 0.0
    return 2.0 * a * b / (a + b)


@njit(cache=True)
def acoustic_riemann(p_l, u_l, z_l, p_r, u_r, z_r):
    """(p*, u*) of the linearised Riemann problem between a left state (p_l, u_l, impedance
    z_l = rho c) and a right one (Toro 2009, eq. 9.28 with rho c on each side)."""
    z = z_l + z_r
    if z <= 0.0:
        return 0.5 * (p_l + p_r), 0.5 * (u_l + u_r)
    p_star = (z_r * p_l + z_l * p_r + z_l * z_r * (u_l - u_r)) / z
    u_star = (z_l * u_l + z_r * u_r + p_l - p_r) / z
    return p_star, u_star


@threaded_jit
def gradient_pass(dim, n_real, x, v, rho, h, m, p, start, idx, grad_p, grad_v):
    """SPH difference gradients of p and v (grad_v row-major, [a, b] = d v_a / d x_b):
    grad q_i = sum_j V_j (q_j - q_i) grad_i W_ij."""
    for i in prange(n_real):  # each particle sums into its own rows (no allocation)
        for b in range(3):
            grad_p[i, b] = 0.0
        for c in range(9):
            grad_v[i, c] = 0.0
        for k in range(np.uint64(start[i]), np.uint64(start[i + 1])):  # unsigned: pairs.py
            j = np.uint64(idx[k])
            r = pair_distance(x, i, j, dim)
            if r == 0.0:
                continue
            g = m[j] / rho[j] * kernel_dwdr(r, 0.5 * (h[i] + h[j]), dim) / r
            for b in range(dim):
                w_b = g * (x[i, b] - x[j, b])  # V_j d W_ij / d x_i,b
                grad_p[i, b] += (p[j] - p[i]) * w_b
                for a in range(dim):
                    grad_v[i, 3 * a + b] += (v[j, a] - v[i, a]) * w_b


@threaded_jit
def riemann_pass(
    muscl, dim, n_real, x, v, rho, h, m, p, cs, grad_p, grad_v, start, idx, acc, drho, du, mu_max
):
    """The rates of the module docstring; mu_max_i = the fastest approach u_i - u_j of a
    neighbour (the time step's signal speed adds it, `time_step_coefficients`)."""
    for i in prange(n_real):
        ax = ay = az = 0.0
        s_rho = 0.0
        s_u = 0.0
        z_i = rho[i] * cs[i]
        approach = 0.0
        for k in range(np.uint64(start[i]), np.uint64(start[i + 1])):  # unsigned: pairs.py
            j = np.uint64(idx[k])
            e0 = x[j, 0] - x[i, 0]
            e1 = x[j, 1] - x[i, 1]
            e2 = x[j, 2] - x[i, 2]
            r = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2)  # unused axes are zero
            if r == 0.0:
                continue
            e0 /= r
            e1 /= r
            e2 /= r
            # grad_i W_ij = g e_ij with g = -dW/dr >= 0 (e_ij points from i to j)
            g = -kernel_dwdr(r, 0.5 * (h[i] + h[j]), dim)
            u_i = v[i, 0] * e0 + v[i, 1] * e1 + v[i, 2] * e2
            u_j = v[j, 0] * e0 + v[j, 1] * e1 + v[j, 2] * e2
            approach = max(approach, u_i - u_j)
            p_l, u_l, p_r, u_r = p[i], u_i, p[j], u_j
            if muscl:
                # slopes over the pair distance from each particle's gradient, limited by the
                # pair difference: half of it to the midpoint from each side
                sp_i = r * (grad_p[i, 0] * e0 + grad_p[i, 1] * e1 + grad_p[i, 2] * e2)
                sp_j = r * (grad_p[j, 0] * e0 + grad_p[j, 1] * e1 + grad_p[j, 2] * e2)
                su_i = su_j = 0.0
                for a in range(3):
                    ea = e0 if a == 0 else (e1 if a == 1 else e2)
                    su_i += ea * (grad_v[i, 3 * a] * e0 + grad_v[i, 3 * a + 1] * e1
                                  + grad_v[i, 3 * a + 2] * e2)  # fmt: skip
                    su_j += ea * (grad_v[j, 3 * a] * e0 + grad_v[j, 3 * a + 1] * e1
                                  + grad_v[j, 3 * a + 2] * e2)  # fmt: skip
                dp = p[j] - p[i]
                dv = u_j - u_i
                p_l += 0.5 * van_leer(sp_i, dp)
                p_r -= 0.5 * van_leer(sp_j, dp)
                u_l += 0.5 * van_leer(r * su_i, dv)
                u_r -= 0.5 * van_leer(r * su_j, dv)
            p_star, u_star = acoustic_riemann(p_l, u_l, z_i, p_r, u_r, rho[j] * cs[j])
            coef = 2.0 * m[j] / (rho[i] * rho[j]) * g
            ax -= coef * p_star * e0
            ay -= coef * p_star * e1
            az -= coef * p_star * e2
            closing = u_i - u_star  # (v_i - v*_ij) . e_ij
            s_rho += coef * closing
            s_u += coef * p_star * closing
        acc[i, 0] = ax
        acc[i, 1] = ay
        acc[i, 2] = az
        drho[i] = rho[i] * rho[i] * s_rho  # 2 rho_i sum_j V_j ... = rho_i^2 sum_j coef ...
        du[i] = s_u
        mu_max[i] = approach


def _gradients_to_ghosts(n: int, arrays: dict) -> None:
    """The ghosts' gradients: R grad p and R grad v R^T of their sources."""
    a = arrays
    n_ghost = a["ghost_src"].shape[0]
    if n_ghost == 0:
        return
    for name, rank in (("grad_p", 1), ("grad_v", 2)):
        block = a[name].reshape(1, a[name].shape[0], a[name].shape[1])
        fill_ghosts(n, n_ghost, a["ghost_src"], a["ghost_refl"], a["image_rot"],
                    a["image_shift"], block, rank, NO_AFFINE)  # fmt: skip


class Godunov(Method):
    name = "godunov"
    parameters = PARAMETERS
    work = (("grad_p", 3), ("grad_v", 9))
    # the time step's signal speed c + |v| + 1.2 (alpha c + beta mu_max), with the pairs'
    # fastest approach as mu_max and alpha = beta = 1: about the viscous methods' steps. With
    # alpha = 0 the TNT slab at 126 took 371 steps and lost 8e-4 of its energy; with 1, 657
    # steps and 1.4e-4 (fvsph: 647 steps, 8e-5)
    time_step_coefficients = (1.0, 1.0)

    def __init__(self, solver) -> None:
        super().__init__(solver)
        self.muscl = solver.godunov.reconstruction == "muscl"

    def label(self) -> str:
        return self.name if self.muscl else f"{self.name}-first-order"

    def description(self) -> str:
        return f"{self.name} ({'MUSCL' if self.muscl else 'first order'})"

    def rates(self, dim: int, n: int, arrays: dict, nbr) -> dict:
        a = arrays
        fill_value(a["f"].shape[0], a["f"], 1.0)
        if self.muscl:
            gradient_pass(dim, n, a["x"], a["v"], a["rho"], a["h"], a["m"], a["p"], nbr[0],
                          nbr[1], a["grad_p"], a["grad_v"])  # fmt: skip
            _gradients_to_ghosts(n, a)
        riemann_pass(self.muscl, dim, n, a["x"], a["v"], a["rho"], a["h"], a["m"], a["p"],
                     a["cs"], a["grad_p"], a["grad_v"], nbr[0], nbr[1], a["acc"], a["drho"],
                     a["du"], a["mu_max"])  # fmt: skip
        return dict(ITERATION_NONE)


class GSPH(GradH):
    name = "gsph"
    parameters = None  # [solver.godunov] and [solver.gradh] hold its keys
    work = Godunov.work
    time_step_coefficients = Godunov.time_step_coefficients

    def __init__(self, solver) -> None:
        super().__init__(solver)
        self.muscl = solver.godunov.reconstruction == "muscl"

    label = Godunov.label
    description = Godunov.description
    rates = Godunov.rates
