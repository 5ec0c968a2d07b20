"""grad-h SPH with summation density (method = 'gradh'; Price 2012, J. Comput. Phys. 231, 759).

Each particle's density and smoothing length satisfy together

    rho_i = sum_j m_j W(r_ij, h_i)            (self term j = i included)
    h_i   = eta_i (m_i / rho_i)^(1/d),

solved per particle by Newton-Raphson on F(h) = sum_j m_j W(r_ij, h) - m_i (eta_i / h)^d, with
F'(h) = sum_j m_j dW/dh + d rho_h / h = (d rho_h / h) Omega (Price 2012 eq. 4.3 ff.). eta_i is
fixed by the initial state: eta_i = h_initial_i (rho0_i / m_i)^(1/d), i.e. solver.h_factor on
a lattice. The rates are then those of fvsph's consistent form, whose f_i = 1 / Omega_i (the
seed's eq. 15 is Price's grad-h term); what differs is that rho and h are summed, not
integrated: the leapfrog's second kick leaves them as the evaluation summed them.
"""

import math

import numpy as np
from numba import njit, prange

from fvsph_cli.case.keys import FLOAT, INT, Key, Table
from fvsph_cli.jit import threaded_jit
from fvsph_cli.kernels import SUPPORT, kernel_dwdh, kernel_w
from fvsph_cli.methods.base import Method
from fvsph_cli.methods.fvsph import consistent_rates
from fvsph_cli.methods.pairs import pair_distance

PARAMETERS = Table(
    "gradh",
    "Summation density with h from rho by Newton-Raphson (method = 'gradh'; Price 2012).",
    keys=(
        Key(
            "tolerance",
            FLOAT,
            1e-6,
            bounds="(0, 1e-2]",
            doc="relative change of h at which a particle's Newton iteration stops",
        ),
        Key(
            "max_iterations",
            INT,
            30,
            bounds="[1, 1000]",
            doc="Newton iteration cap per particle",
        ),
    ),
)
SEARCH_MARGIN = 1.1  # the search reaches 2 * 1.1 h: room for h to grow in its iteration
SEARCH_ROUNDS = 6  # searches per evaluation before the iteration counts as failed

MAX_STEP = 0.2  # a Newton step changes h by at most this fraction (keeps it in the search)


@njit(cache=True)
def _density_sum(i, hi, dim, x, m, start, idx):
    """(sum_j m_j W(r_ij, hi), sum_j m_j dW/dh(r_ij, hi)) with the self term."""
    s = m[i] * kernel_w(0.0, hi, dim)
    ds = m[i] * kernel_dwdh(0.0, hi, dim)
    for k in range(np.uint64(start[i]), np.uint64(start[i + 1])):  # unsigned: pairs.py
        j = np.uint64(idx[k])
        r = pair_distance(x, i, j, dim)
        s += m[j] * kernel_w(r, hi, dim)
        ds += m[j] * kernel_dwdh(r, hi, dim)
    return s, ds


@njit(cache=True)
def _newton_h(i, h_guess, eta, dim, x, m, start, idx, tol, max_iter):
    """(h, iterations, last relative change) of particle i."""
    hi = h_guess
    change = 0.0
    for it in range(1, max_iter + 1):
        s, ds = _density_sum(i, hi, dim, x, m, start, idx)
        rho_h = m[i] * (eta / hi) ** dim
        slope = ds + dim * rho_h / hi
        if slope > 0.0:
            step = -(s - rho_h) / slope
        else:  # Omega <= 0: no Newton step; fall back on the fixed point h = eta (m / rho)^(1/d)
            step = eta * (m[i] / s) ** (1.0 / dim) - hi
        step = min(max(step, -MAX_STEP * hi), MAX_STEP * hi)
        change = abs(step) / hi
        hi += step
        if change <= tol:
            return hi, it, change
    return hi, max_iter, change


@threaded_jit
def summation_density(
    dim, n_real, x, m, h, eta, h_search, start, idx, tol, max_iter, rho, h_new, iterations,
    changes,
):  # fmt: skip
    """rho and h of every real particle (sorted order) from their neighbour lists, which must
    hold every j within 2 h_search_i of i.

    eta_i = h_initial_i (rho0_i / m_i)^(1/d); h is the starting guess; rho, h_new and the
    work arrays iterations, changes are written.
    Returns (largest iteration count, largest last relative change, its particle, number of
    particles whose h grew past h_search: their lists are incomplete, search again).
    """
    for i in prange(n_real):
        hi, it, change = _newton_h(i, h[i], eta[i], dim, x, m, start, idx, tol, max_iter)
        h_new[i] = hi
        rho[i] = m[i] * (eta[i] / hi) ** dim
        iterations[i] = it
        changes[i] = change
    worst_it = 0
    worst_change = 0.0
    worst = 0
    outside = 0
    for i in range(n_real):
        worst_it = max(worst_it, int(iterations[i]))
        if changes[i] > worst_change:
            worst_change = changes[i]
            worst = i
        if h_new[i] > h_search[i]:
            outside += 1
    return worst_it, worst_change, worst, outside


@njit(cache=True)
def prune_pairs(dim, n_real, x, h, start, idx):
    """Drop, in place, the pairs the search margin added: keep j within 2 max(h_i, h_j) at the
    summed h (the pair set every method's rates use). Returns the new pair count."""
    w = 0
    begin = start[0]
    for i in range(n_real):
        end = start[i + 1]
        start[i] = w
        for k in range(begin, end):
            j = idx[k]
            r2 = 0.0
            for a in range(dim):
                dx = x[i, a] - x[j, a]
                r2 += dx * dx
            reach = SUPPORT * max(h[i], h[j])
            if r2 < reach * reach:
                idx[w] = j
                w += 1
        begin = end
    start[n_real] = w
    return w


class GradH(Method):
    name = "gradh"
    parameters = PARAMETERS
    summed = ("rho", "h")
    iteration = "solver.gradh"

    def __init__(self, solver) -> None:
        super().__init__(solver)
        self.eta = None  # h_i = eta_i (m_i / rho_i)^(1/d), fixed by the initial state

    def prepare(self, evaluator, state):
        """rho and h of every particle summed from the positions, written into the state;
        then burn, EOS, the ghosts' scalars and the pairs pruned to the summed h."""
        n, dim, ws = state.n, evaluator.dim, evaluator.ws
        if self.eta is None:
            self.eta = state.h_initial * (state.rho0 / state.m) ** (1.0 / dim)
        eta_s = ws.get("eta", n)
        rho_new, h_new = ws.get("rho_sum", n), ws.get("h_sum", n)
        its, changes = ws.get("newton_its", n), ws.get("newton_change", n)
        for _ in range(SEARCH_ROUNDS):
            arrays, nbr, perm = evaluator.extended(state, SEARCH_MARGIN)
            evaluator.gather(perm, self.eta, eta_s)
            worst_it, change, worst, outside = summation_density(
                dim, n, arrays["x"], arrays["m"], arrays["h"], eta_s, arrays["h_search"],
                nbr[0], nbr[1], self.tolerance, self.max_iterations, rho_new, h_new, its, changes,
            )  # fmt: skip
            evaluator.scatter(perm, h_new, state.h)
            if outside == 0:
                break
        else:  # h kept outgrowing its search: count it as an iteration that did not converge
            worst_it, change = self.max_iterations, math.inf
        evaluator.scatter(perm, rho_new, state.rho)
        evaluator.burn_and_eos(state)
        evaluator.refresh_scalars(state, arrays, perm)
        n_pairs = prune_pairs(dim, n, arrays["x"], arrays["h"], nbr[0], nbr[1])
        nbr = (nbr[0], nbr[1][:n_pairs])
        return arrays, nbr, perm, {"iterations": worst_it, "change": change, "worst": worst}

    def rates(self, dim: int, n: int, arrays: dict, nbr) -> dict:
        return consistent_rates(dim, n, arrays, nbr, self.coefficients)
