"""SPH with fully variable smoothing length (Qiang, Wang & Gao 2009: the seed's eqs. 11-15).

Two forms (``solver.fvsph.form``):
  consistent  the seed's idea with consistent h: the pressure terms and f_i use the kernel at
              h_i (resp. h_j), which makes eqs. 11 + 14 solvable in closed form,
              drho_i/dt = f_i sum_j m_j v_ij . grad W(h_i), and the energy rate the exact
              partner of the momentum rate (total energy conserved to time-step error);
  literal     the seed's eqs. 11-15 as printed: a coupled rho/h iteration with h_ij kernels,
              f_i from the kernel at h_i, energy rate (p_i/rho_i^2) drho_i/dt.
h follows rho by eq. 14, dh/dt = -h/(d rho) drho/dt (solver/evaluate.py).
"""

import numpy as np
from numba import njit, prange

from fvsph_cli.case.keys import FLOAT, INT, STR, Key, Table
from fvsph_cli.jit import threaded_jit
from fvsph_cli.kernels import kernel_dwdh
from fvsph_cli.methods import pairs
from fvsph_cli.methods.base import Method
from fvsph_cli.methods.pairs import pair_distance

PARAMETERS = Table(
    "fvsph",
    "Fully variable smoothing length (method = 'fvsph').",
    keys=(
        Key(
            "form",
            STR,
            "consistent",
            choices=("consistent", "literal"),
            doc="'literal' = the seed paper's eqs. 11-15 as printed",
        ),
        Key(
            "tolerance",
            FLOAT,
            1e-8,
            bounds="(0, 1e-2]",
            doc="relative tolerance of the coupled rho/h iteration",
        ),
        Key(
            "max_iterations",
            INT,
            100,
            bounds="[1, 1000]",
            doc="iteration cap of the rho/h iteration",
        ),
        Key(
            "sparse_f",
            STR,
            "bound",
            choices=("bound", "one"),
            doc="f where the sums are too sparse for it (f > 2 or < 0): 'bound' f = 2 in the "
            "area form (r-z, continuity = 'volume') and no bound in the mass form, as before; "
            "'one' f = 1 there, no correction, in both (docs/lined-charge.md: a copper-products "
            "interface rang at f = 2 in r-z; past its pole f failed the 3D quarter)",
        ),
    ),
)


@njit(cache=True, parallel=True)
def _coupled_sweep(dim, n_real, x, rho, h, m, start, idx, d0, hdot, d_new):
    """One Jacobi sweep of seed eq. 11 with eq. 14 substituted:

    drho_i = d0_i + sum_j m_j (hdot_i + hdot_j)/2 dW_ij/dh + m_i hdot_i dW(0, h_i)/dh,
    hdot_i = a_i drho_i, a_i = -h_i/(d rho_i). The terms in hdot_i are taken implicitly (they
    are i's own unknown), the hdot_j of the neighbours from the previous sweep: the same fixed
    point as plain substitution, but it converges where substitution diverges (contacts).
    """
    for i in prange(n_real):
        a_i = -h[i] / (dim * rho[i])
        own = m[i] * kernel_dwdh(0.0, h[i], dim)  # self pair: h_ii = h_i
        others = 0.0
        for k in range(np.uint64(start[i]), np.uint64(start[i + 1])):  # unsigned: pairs.py
            j = np.uint64(idx[k])
            w_h = m[j] * 0.5 * kernel_dwdh(pair_distance(x, i, j, dim), 0.5 * (h[i] + h[j]), dim)
            own += w_h
            others += w_h * hdot[j]
        d_new[i] = (d0[i] + others) / (1.0 - a_i * own)


@threaded_jit
def solve_coupled_density(
    dim, n_real, x, rho, h, m, start, idx, d0, ghost_src, tol, max_iter, drho, hdot, d, d_new
):
    """Solve seed eqs. 11 and 14 together by iteration, starting from the standard estimate.

    hdot (n_all), d and d_new (n_real) are work arrays. Returns (iterations, relative change at
    the last sweep, particle of the largest change). Converged when
    max|d_new - d| <= tol * max|d|.
    """
    for i in range(n_real):
        d[i] = d0[i]
    change = 0.0
    it = 0
    worst = 0
    for it in range(1, max_iter + 1):  # noqa: B007 (the count is returned)
        for i in range(n_real):
            hdot[i] = -h[i] * d[i] / (dim * rho[i])  # seed eq. 14
        pairs.copy_to_ghosts(hdot, n_real, ghost_src)
        _coupled_sweep(dim, n_real, x, rho, h, m, start, idx, d0, hdot, d_new)
        scale = 0.0
        diff = 0.0
        for i in range(n_real):
            scale = max(scale, abs(d_new[i]))
            if abs(d_new[i] - d[i]) > diff:
                diff = abs(d_new[i] - d[i])
                worst = i
            d[i] = d_new[i]
        change = diff / scale if scale > 0.0 else 0.0
        if change <= tol:
            break
    for i in range(n_real):
        drho[i] = d[i]
    return it, change, worst


@njit(cache=True)
def close_consistent(n_real, f, g_own, drho):
    """eqs. 11 + 14 with the kernel at h_i close in one step: drho_i = f_i g_own_i."""
    for i in range(n_real):
        drho[i] = f[i] * g_own[i]


def consistent_rates(dim: int, n: int, arrays: dict, nbr, coefficients) -> dict:
    """The consistent form's rates (also gradh's, whose f_i is Price's 1/Omega_i)."""
    pairs.continuity(True, dim, n, arrays, nbr)
    close_consistent(n, arrays["f"], arrays["g_own"], arrays["drho"])
    pairs.forces(pairs.OWN_H, dim, n, arrays, nbr, coefficients)
    return {"iterations": 1, "change": 0.0, "worst": 0}


class FVSPH(Method):
    name = "fvsph"
    curvilinear = True  # the consistent form, in the area form of methods/rings.py
    parameters = PARAMETERS
    work = ("hdot", "d_iter", "d_new")  # the literal form's coupled rho/h iteration
    iteration = "solver.fvsph"

    def __init__(self, solver) -> None:
        super().__init__(solver)
        self.form = solver.fvsph.form

    def label(self) -> str:
        return self.name if self.form == "consistent" else f"{self.name}-{self.form}"

    def description(self) -> str:
        return f"{self.name} ({self.form})"

    def rates(self, dim: int, n: int, arrays: dict, nbr) -> dict:
        if self.form == "consistent":
            return consistent_rates(dim, n, arrays, nbr, self.coefficients)
        a = arrays
        pairs.continuity(True, dim, n, a, nbr)
        it, change, worst = solve_coupled_density(
            dim, n, a["x"], a["rho"], a["h"], a["m"], nbr[0], nbr[1], a["d0"], a["ghost_src"],
            self.tolerance, self.max_iterations, a["drho"], a["hdot"], a["d_iter"], a["d_new"],
        )  # fmt: skip
        pairs.forces(pairs.MEAN_H_WEIGHTED, dim, n, a, nbr, self.coefficients)
        return {"iterations": it, "change": change, "worst": worst}
