"""The pair terms every SPH method here shares (DESIGN §4.2): the continuity sum, the momentum
and energy sums with Monaghan's viscosity and artificial heat, over CSR neighbour lists.

All sums run over the lists of the real particles; j indexes real particles and mirror ghosts
(arrays are of length n_all, ghosts after the reals). Per-particle quantities a pair needs
from j (divergence, f) are copied to the ghosts from their source particle.

A method picks how its pressure term takes the kernel (the `form` of `force_pass`):
  MEAN_H           (p_i/rho_i^2 + p_j/rho_j^2) grad W(h_ij): traditional SPH;
  MEAN_H_WEIGHTED  (f_i p_i/rho_i^2 + f_j p_j/rho_j^2) grad W(h_ij): the seed's eq. 12;
  OWN_H            f_i p_i/rho_i^2 grad W(h_i) + f_j p_j/rho_j^2 grad W(h_j): the grad-h form.
The viscous and heat terms always use W(h_ij).
"""

import math

import numpy as np
from numba import njit, prange

from fvsph_cli.jit import threaded_jit, threaded_variant
from fvsph_cli.kernels import (
    dwdh_inverse,
    dwdr_inverse,
    inverse_power,
    inverse_powers,
    kernel_dwdr,
    kernel_w,
    pair_dwdr_inverse,
)

MEAN_H, MEAN_H_WEIGHTED, OWN_H = 0, 1, 2

# The pair loops index with unsigned integers (np.uint64 of k and j): Numba checks every
# signed index for a negative one to wrap around, a compare and add per array access, and
# the continuity pass was 1.17 times as fast without them (the same bits). Unsigned and
# signed integers mix to float64 in Numba: only indexing, no arithmetic, on them.


@njit(cache=True)
def pair_distance(x, i, j, dim):
    """|x_i - x_j| over the first `dim` axes."""
    r2 = 0.0
    for a in range(dim):
        dx = x[i, a] - x[j, a]
        r2 += dx * dx
    return math.sqrt(r2)


@njit(cache=True)
def copy_to_ghosts(arr, n_real, ghost_src):
    for g in range(ghost_src.shape[0]):
        arr[n_real + g] = arr[ghost_src[g]]


def to_ghosts(arr, n_real: int, ghost_src) -> None:
    """`copy_to_ghosts` from Python: not called (nor compiled) without ghosts."""
    if ghost_src.shape[0]:
        copy_to_ghosts(arr, n_real, ghost_src)


@njit(cache=True)
def copy_values(n, src, dst):
    for i in range(n):
        dst[i] = src[i]


@njit(cache=True)
def fill_value(n, arr, value):
    for i in range(n):
        arr[i] = value


@njit(cache=True, inline="always")
def viscosity_pi(vr, h_ij, c_ij, inverse_gap, inverse_rho_ij, alpha, beta):
    """Monaghan (1992) artificial viscosity Pi_ij and mu_ij, for approaching pairs only
    (computed for every pair and selected: no branch, see kernels.py); inverse_gap =
    1 / (r^2 + 0.01 h_ij^2), inverse_rho_ij = 1 / rho_ij (products, not divisions)."""
    mu = h_ij * vr * inverse_gap
    pi = (-alpha * c_ij * mu + beta * mu * mu) * inverse_rho_ij
    approaching = vr < 0.0
    return (pi if approaching else 0.0), (mu if approaching else 0.0)


@njit(cache=True, inline="always")
def inverse_distance(r):
    """1 / r; 1 for coincident particles, whose kernel gradient is 0 (dW/dr(0) = 0)."""
    return 1.0 / r if r > 0.0 else 1.0


# The pair loops run in three steps over each chunk of a row (PAIR_CHUNK pairs): the
# partners' values gathered into a buffer, the pair terms computed over it, then summed in
# list order. The middle loop has no indirect load and no sum, so LLVM vectorises it (4 pairs
# at a time with AVX2), given three things. No branch: Numba's default error model checks
# every float division for a zero divisor, so the term functions use error_model="numpy"
# (their divisors, h_i + h_j, rho_i + rho_j, r^2 + 0.01 h^2 and r > 0, are never zero). Few
# overlap checks: the buffer's rows lie at constant offsets (a flat array), so that LLVM
# checks it against each other array once, not row by row ("too many memory checks" kept the
# force pass scalar with 2D buffers). No call: the kernels inline at Numba's level
# (kernels.py; "call instruction cannot be vectorized" otherwise). Each lane does the scalar
# loop's operations in its order and the sums run in list order: the same bits (the
# regression matrix). On one thread at the quarter charge's end, the continuity pass took
# 12 ms against 21, the force pass (OWN_H) 14 against 24.
PAIR_CHUNK = 64
PASS_BLOCK = 64  # particles per parallel task (one set of buffers each)
# The partners' values are read from one row per particle (`partners`, 16 columns, filled
# once per evaluation): the gather then touches 2 cache lines per pair, not 15 (one per
# array); the force pass, bound by its gather, took 0.8 times as long with it.
PX0, PX1, PX2, PV0, PV1, PV2, PH, PM = range(8)  # x, v, h, m (the continuity pass's m)
PRHO, PCS, PFP, PHEAT, PU, PINVH, PMAT, PSWITCH = range(8, 16)  # f p/rho^2 (p/rho^2: MEAN_H)
PARTNER_COLUMNS = 16
# rows of the gathered buffer, PAIR_CHUNK values each: j's values for the pairs of a chunk
DX0, DX1, DX2, DV0, DV1, DV2 = (row * PAIR_CHUNK for row in range(6))  # x_i - x_j, v_i - v_j
H_J, M_J, RHO_J, CS_J, FP_J, SWITCH_J = (row * PAIR_CHUNK for row in range(6, 12))
HEAT_J, U_J, INV_H_J, SAME = (row * PAIR_CHUNK for row in range(12, 16))
GATHERED = 16  # rows: the continuity pass gathers the first 8 (to M_J)
# rows of the terms buffer: the continuity pass's three sums, the force pass's six
D0_TERM, DWDH_TERM, OWN_TERM = (row * PAIR_CHUNK for row in range(3))
AX_TERM, AY_TERM, AZ_TERM, VISC_TERM, HEAT_TERM, MU_TERM = (row * PAIR_CHUNK for row in range(6))


@njit(cache=True)
def fill_geometry(n_all, x, v, h, m, partners):
    """The partner rows' x, v, h and m (the continuity pass's masses), reals and ghosts."""
    for i in range(n_all):
        partners[i, PX0] = x[i, 0]
        partners[i, PX1] = x[i, 1]
        partners[i, PX2] = x[i, 2]
        partners[i, PV0] = v[i, 0]
        partners[i, PV1] = v[i, 1]
        partners[i, PV2] = v[i, 2]
        partners[i, PH] = h[i]
        partners[i, PM] = m[i]


@njit(cache=True)
def fill_partners(n_all, form, switched, rho, cs, f, pressure_term, heat_coefficient, u,
                  inverse_h, material, switch, partners):  # fmt: skip
    """The partner rows' columns for the force pass beyond the geometry, which `continuity`
    filled (`fill_geometry`; its masses are m in the mass form, the one that comes here):
    f p/rho^2 (MEAN_H: p/rho^2; the product a pair made), the switch factor (1 without the
    switch) and the material."""
    for i in range(n_all):
        partners[i, PRHO] = rho[i]
        partners[i, PCS] = cs[i]
        partners[i, PFP] = pressure_term[i] if form == MEAN_H else f[i] * pressure_term[i]
        partners[i, PHEAT] = heat_coefficient[i]
        partners[i, PU] = u[i]
        partners[i, PINVH] = inverse_h[i]
        partners[i, PMAT] = material[i]
        partners[i, PSWITCH] = switch[i] if switched else 1.0


@njit(cache=True, inline="always")
def _gather_pair_geometry(c, j, x0, x1, x2, v0, v1, v2, partners, work):
    """Pair c's x_i - x_j, v_i - v_j, h_j and m_j, j's from its partner row."""
    work[DX0 + c] = x0 - partners[j, PX0]
    work[DX1 + c] = x1 - partners[j, PX1]
    work[DX2 + c] = x2 - partners[j, PX2]
    work[DV0 + c] = v0 - partners[j, PV0]
    work[DV1 + c] = v1 - partners[j, PV1]
    work[DV2 + c] = v2 - partners[j, PV2]
    work[H_J + c] = partners[j, PH]
    work[M_J + c] = partners[j, PM]


@njit(cache=True, inline="always")
def _gather_geometry(x0, x1, x2, v0, v1, v2, partners, idx, k0, n, work):
    """The geometry rows of the n pairs from k0."""
    for c in range(n):
        j = np.uint64(idx[k0 + np.uint64(c)])  # unsigned: the note above
        _gather_pair_geometry(c, j, x0, x1, x2, v0, v1, v2, partners, work)


@njit(cache=True, error_model="numpy")
def _continuity_terms(n, dim, flat, grad_h, h_i, inverse_h_i, inverse_hp_i, work, terms,
                      pair_kernel, own_kernel):  # fmt: skip
    """Each pair's (dW/dr) / r at h_ij (pair_kernel) and with grad_h at h_i (own_kernel), and
    the terms of the sums: m_j v_ij . grad W, m_j dW/dh(h_i), m_j v_ij . grad W(h_i)."""
    for c in range(n):
        dx0 = work[DX0 + c]
        dx1 = work[DX1 + c]
        dx2 = work[DX2 + c]
        r2 = dx0 * dx0 + dx1 * dx1 + dx2 * dx2  # unused axes are zero: the same bits
        vr = work[DV0 + c] * dx0 + work[DV1 + c] * dx1 + work[DV2 + c] * dx2
        r = math.sqrt(r2)
        inverse_r = inverse_distance(r)
        # v_ij . grad_i W = (v_ij . r_ij) (dW/dr) / r
        gradient_ij = pair_dwdr_inverse(r, 2.0 / (h_i + work[H_J + c]), dim, flat) * inverse_r
        pair_kernel[c] = gradient_ij
        m_j = work[M_J + c]
        terms[D0_TERM + c] = m_j * vr * gradient_ij
        if grad_h:
            gradient_i = dwdr_inverse(r, inverse_h_i, inverse_hp_i, dim) * inverse_r
            own_kernel[c] = gradient_i
            terms[DWDH_TERM + c] = m_j * dwdh_inverse(r, inverse_h_i, inverse_hp_i, dim)
            terms[OWN_TERM + c] = m_j * vr * gradient_i


@threaded_jit
def continuity_pass(grad_h, dim, n_real, x, v, rho, h, m, start, idx, d0, divv, f, g_own,
                    f_max, f_sparse, flat, inverse_h, inverse_h_power, pair_kernel,
                    own_kernel, partners, store_kernels):  # fmt: skip
    """drho/dt with the h_ij kernel (d0), velocity divergence, and with grad_h also the seed's
    f_i (eq. 15; where f_max > 0 and f_i would pass it or be negative, f_sparse) and the own-h
    continuity sum
    g_own_i = sum_j m_j v_ij . grad W(r_ij, h_i). `flat`: d0 with the force pass's
    flattened gradient (solver.kernel_gradient), its energy partner. inverse_h and
    inverse_h_power: each particle's 1/h and 1/h^(d+1) (`kernels.inverse_powers`). Each
    pair's (dW/dr) / r at h_ij (and, with grad_h, at h_i) goes to pair_kernel[k]
    (own_kernel[k]) with `store_kernels`, for the area form's force pass (`rings`): grad_i W
    = (x_i - x_j) times it (the Cartesian force pass computes them again). Each row in
    chunks: gathered (from `partners`: `fill_geometry`), computed (vectorised), summed in list
    order (the note above)."""
    n_blocks = (n_real + PASS_BLOCK - 1) // PASS_BLOCK
    for block in prange(n_blocks):
        work = np.empty(GATHERED * PAIR_CHUNK)
        terms = np.empty(3 * PAIR_CHUNK)
        chunk_kernels = np.empty((2, PAIR_CHUNK))  # where they are not kept
        for i in range(block * PASS_BLOCK, min((block + 1) * PASS_BLOCK, n_real)):
            s_d0 = 0.0
            inverse_h_i = inverse_h[i]
            inverse_hp_i = inverse_h_power[i]
            # self term: dW(0, h)/dh != 0
            s_dwdh = m[i] * dwdh_inverse(0.0, inverse_h_i, inverse_hp_i, dim)
            s_own = 0.0
            x0, x1, x2 = x[i, 0], x[i, 1], x[i, 2]
            v0, v1, v2 = v[i, 0], v[i, 1], v[i, 2]
            k0 = np.uint64(start[i])  # unsigned: the note above
            k_end = np.uint64(start[i + 1])
            while k0 < k_end:
                k1 = min(k0 + np.uint64(PAIR_CHUNK), k_end)
                n = np.int64(k1 - k0)
                _gather_geometry(x0, x1, x2, v0, v1, v2, partners, idx, k0, n, work)
                if store_kernels:
                    pk, ok = pair_kernel[k0:k1], own_kernel[k0:k1]
                else:
                    pk, ok = chunk_kernels[0, :n], chunk_kernels[1, :n]
                _continuity_terms(n, dim, flat, grad_h, h[i], inverse_h_i, inverse_hp_i, work,
                                  terms, pk, ok)  # fmt: skip
                for c in range(n):  # in list order: the bits of the loop over pairs
                    s_d0 += terms[D0_TERM + c]
                if grad_h:
                    for c in range(n):
                        s_dwdh += terms[DWDH_TERM + c]
                        s_own += terms[OWN_TERM + c]
                k0 = k1
            d0[i] = s_d0
            divv[i] = -s_d0 / rho[i]
            if grad_h:
                denominator = 1.0 + h[i] * s_dwdh / (dim * rho[i])  # seed eq. 15: f = 1 / it
                if f_max > 0.0 and denominator * f_max < 1.0:
                    # below 1 / f_max, or past the pole to negative: too sparse a sum for it
                    f[i] = f_sparse
                else:
                    f[i] = 1.0 / denominator
                g_own[i] = s_own


@njit(cache=True, inline="always")
def _gather_force(x0, x1, x2, v0, v1, v2, material_i, partners, idx, k0, n, work):
    """The force pass's rows of the n pairs from k0, from the partner rows: the geometry,
    then j's rho, c, f p/rho^2, switch factor, heat coefficient, u, 1/h and whether i and j
    are of one material (1 or 0)."""
    for c in range(n):
        j = np.uint64(idx[k0 + np.uint64(c)])  # unsigned: the note above
        _gather_pair_geometry(c, j, x0, x1, x2, v0, v1, v2, partners, work)
        work[RHO_J + c] = partners[j, PRHO]
        work[CS_J + c] = partners[j, PCS]
        work[FP_J + c] = partners[j, PFP]
        work[SWITCH_J + c] = partners[j, PSWITCH]
        work[HEAT_J + c] = partners[j, PHEAT]
        work[U_J + c] = partners[j, PU]
        work[INV_H_J + c] = partners[j, PINVH]
        work[SAME + c] = 1.0 if partners[j, PMAT] == material_i else 0.0


@njit(cache=True, inline="always")
def _pair_viscosity(c, work, dim, flat, h_i, rho_i, cs_i, switch_i, alpha, beta):
    """The pair's r^2, r, 1 / r, v_ij . r_ij, 1 / (r^2 + 0.01 h_ij^2), 1 / rho_ij,
    (dW/dr) / r at h_ij (the continuity pass's value: the same arithmetic), Pi_ij (times the
    pair's mean switch factor, 1 without the switch: the same bits) and mu_ij."""
    dx0 = work[DX0 + c]
    dx1 = work[DX1 + c]
    dx2 = work[DX2 + c]
    r2 = dx0 * dx0 + dx1 * dx1 + dx2 * dx2  # unused axes are zero
    vr = work[DV0 + c] * dx0 + work[DV1 + c] * dx1 + work[DV2 + c] * dx2
    h_ij = 0.5 * (h_i + work[H_J + c])
    inverse_gap = 1.0 / (r2 + 0.01 * h_ij * h_ij)
    inverse_rho_ij = 2.0 / (rho_i + work[RHO_J + c])
    r = math.sqrt(r2)
    inverse_r = inverse_distance(r)
    gradient_ij = pair_dwdr_inverse(r, 2.0 / (h_i + work[H_J + c]), dim, flat) * inverse_r
    pi_ij, mu = viscosity_pi(vr, h_ij, 0.5 * (cs_i + work[CS_J + c]), inverse_gap,
                             inverse_rho_ij, alpha, beta)  # fmt: skip
    pi_ij *= 0.5 * (switch_i + work[SWITCH_J + c])  # solver.viscosity.switch: Balsara's
    return r2, r, inverse_r, vr, inverse_gap, inverse_rho_ij, gradient_ij, pi_ij, mu


@njit(cache=True, inline="always")
def _store_force_terms(c, work, terms, coef, r2, vr, inverse_gap, inverse_rho_ij, gradient_ij,
                       pi_ij, mu, q_i, u_i):  # fmt: skip
    """The pair's acceleration terms, viscous work, heat (kept within a material only, when
    summed) and |mu|."""
    m_j = work[M_J + c]
    terms[AX_TERM + c] = coef * work[DX0 + c]
    terms[AY_TERM + c] = coef * work[DX1 + c]
    terms[AZ_TERM + c] = coef * work[DX2 + c]
    terms[VISC_TERM + c] = 0.5 * m_j * pi_ij * vr * gradient_ij
    # 2 * q_bar = q_i + q_j; r dW/dr = r^2 (dW/dr) / r
    terms[HEAT_TERM + c] = (
        m_j * (q_i + work[HEAT_J + c]) * (u_i - work[U_J + c]) * r2 * gradient_ij
        * inverse_rho_ij * inverse_gap
    )  # fmt: skip
    terms[MU_TERM + c] = abs(mu)


@njit(cache=True, error_model="numpy")
def _own_h_terms(n, dim, flat, alpha, beta, h_i, inverse_h_i, inverse_hp_i, rho_i, cs_i, P_i,
                 switch_i, f_i, q_i, u_i, work, terms):  # fmt: skip
    """Each pair's terms of the force pass's sums in the OWN_H form, with no branch. The kernel
    gradients at h_ij and h_i are the continuity pass's, computed again: in the vectorised
    loop that took less time than storing them there and loading them here (16 bytes a
    pair: 73 MB a step for the full charge)."""
    for c in range(n):
        r2, r, inverse_r, vr, inverse_gap, inverse_rho_ij, gradient_ij, pi_ij, mu = _pair_viscosity(
            c, work, dim, flat, h_i, rho_i, cs_i, switch_i, alpha, beta
        )
        gradient_i = dwdr_inverse(r, inverse_h_i, inverse_hp_i, dim) * inverse_r
        inverse_h_j = work[INV_H_J + c]  # 1/h_j^(d+1) as `kernels.inverse_powers` makes it
        gradient_j = dwdr_inverse(r, inverse_h_j, inverse_power(inverse_h_j, dim), dim)
        coef = work[M_J + c] * (
            f_i * P_i * gradient_i + work[FP_J + c] * gradient_j * inverse_r + pi_ij * gradient_ij
        )
        _store_force_terms(c, work, terms, coef, r2, vr, inverse_gap, inverse_rho_ij,
                           gradient_ij, pi_ij, mu, q_i, u_i)  # fmt: skip


@njit(cache=True, error_model="numpy")
def _mean_h_terms(n, dim, flat, alpha, beta, h_i, inverse_h_i, inverse_hp_i, rho_i, cs_i, P_i,
                  switch_i, f_i, q_i, u_i, work, terms):  # fmt: skip
    """`_own_h_terms` in the MEAN_H and MEAN_H_WEIGHTED forms (MEAN_H is MEAN_H_WEIGHTED with
    f = 1: the same bits, as is the switch factor 1)."""
    for c in range(n):
        r2, r, inverse_r, vr, inverse_gap, inverse_rho_ij, gradient_ij, pi_ij, mu = _pair_viscosity(
            c, work, dim, flat, h_i, rho_i, cs_i, switch_i, alpha, beta
        )
        coef = work[M_J + c] * (f_i * P_i + work[FP_J + c] + pi_ij)
        coef *= gradient_ij
        _store_force_terms(c, work, terms, coef, r2, vr, inverse_gap, inverse_rho_ij,
                           gradient_ij, pi_ij, mu, q_i, u_i)  # fmt: skip


# A run uses one pressure form: each force pass variant compiles one term loop
# (`force_pass`; the slab's first run compiled about 0.6 s less).
_force_terms = None  # bound per variant: _own_h_terms or _mean_h_terms


def _force_pass(
    form,
    dim,
    n_real,
    x,
    v,
    rho,
    u,
    h,
    cs,
    f,
    start,
    idx,
    alpha,
    beta,
    drho_energy,
    acc,
    du,
    mu_max,
    switched,
    switch,
    flat,
    pressure_term,
    heat_coefficient,
    inverse_h,
    inverse_h_power,
    partners,
):
    """Momentum and energy rates with viscosity and artificial heat; mu_max for the time step.
    `form` is MEAN_H, MEAN_H_WEIGHTED or OWN_H; the energy rate is (p_i/rho_i^2)
    drho_energy_i plus the viscous work and the heat. The heat flows only between particles
    of the same material: across materials u is not on one scale (an unlit explosive's holds
    its detonation energy, a metal's starts at 0), and conduction would carry an explosive's
    chemical energy into its neighbour before the burn arrives. `flat`: the pair gradient
    held at its steepest inside q < 2/3 (solver.kernel_gradient = "thomas_couchman"; MEAN_H
    only, the continuity pass's d0 the same). pressure_term (p / rho^2), heat_coefficient,
    inverse_h and inverse_h_power: each particle's, from `particle_terms` and
    `kernels.inverse_powers`, computed once, not once per pair. Each row in chunks: gathered
    (from `partners`: `fill_partners`), computed (vectorised), summed in list order (the
    note above)."""
    n_blocks = (n_real + PASS_BLOCK - 1) // PASS_BLOCK
    for block in prange(n_blocks):
        work = np.empty(GATHERED * PAIR_CHUNK)
        terms = np.empty(6 * PAIR_CHUNK)
        for i in range(block * PASS_BLOCK, min((block + 1) * PASS_BLOCK, n_real)):
            P_i = pressure_term[i]
            x0, x1, x2 = x[i, 0], x[i, 1], x[i, 2]
            v0, v1, v2 = v[i, 0], v[i, 1], v[i, 2]
            switch_i = switch[i] if switched else 1.0
            f_i = 1.0 if form == MEAN_H else f[i]
            ax = 0.0
            ay = 0.0
            az = 0.0
            visc_work = 0.0
            heat = 0.0
            mu_i = 0.0
            k0 = np.uint64(start[i])  # unsigned: the note above
            k_end = np.uint64(start[i + 1])
            while k0 < k_end:
                k1 = min(k0 + np.uint64(PAIR_CHUNK), k_end)
                n = np.int64(k1 - k0)
                _gather_force(x0, x1, x2, v0, v1, v2, partners[i, PMAT], partners, idx, k0, n,
                              work)  # fmt: skip
                _force_terms(n, dim, flat, alpha, beta, h[i], inverse_h[i],
                             inverse_h_power[i], rho[i], cs[i], P_i, switch_i, f_i,
                             heat_coefficient[i], u[i], work, terms)  # fmt: skip
                for c in range(n):  # in list order: the bits of the loop over pairs
                    mu_i = max(mu_i, terms[MU_TERM + c])
                    ax -= terms[AX_TERM + c]
                    ay -= terms[AY_TERM + c]
                    az -= terms[AZ_TERM + c]
                    visc_work += terms[VISC_TERM + c]
                    if work[SAME + c] != 0.0:
                        heat += terms[HEAT_TERM + c]
                k0 = k1
            acc[i, 0] = ax
            acc[i, 1] = ay
            acc[i, 2] = az
            du[i] = P_i * drho_energy[i] + visc_work + heat
            mu_max[i] = mu_i


_FORCE_PASSES = (  # by form == OWN_H
    threaded_variant(_force_pass, "mean_h", _force_terms=_mean_h_terms),
    threaded_variant(_force_pass, "own_h", _force_terms=_own_h_terms),
)


def force_pass(form: int, *args) -> None:
    """`_force_pass` (its arguments after `form`) in the variant for `form`: each compiles
    the term loop of its forms only."""
    _FORCE_PASSES[form == OWN_H](form, *args)


def continuity(grad_h: bool, dim: int, n_real: int, arrays: dict, nbr) -> None:
    """The continuity pass over the extended arrays; divv (and f with grad_h) to the ghosts."""
    a = arrays  # "density" and "masses": rho and m, or 1 and the areas in curvilinear geometry
    inverse_powers(a["h"].shape[0], dim, a["h"], a["inverse_h"], a["inverse_h_power"])
    fill_geometry(a["h"].shape[0], a["x"], a["v"], a["h"], a["masses"], a["partners"])
    continuity_pass(grad_h, dim, n_real, a["x"], a["v"], a["density"], a["h"], a["masses"],
                    nbr[0], nbr[1], a["d0"], a["divv"], a["f"], a["g_own"],
                    a.get("f_max", 0.0), a.get("f_sparse", 0.0),
                    a.get("flat_gradient", False), a["inverse_h"], a["inverse_h_power"],
                    a["pair_kernel"], a["own_kernel"], a["partners"],
                    a["area_form"])  # fmt: skip
    to_ghosts(a["divv"], n_real, a["ghost_src"])


_NO_SWITCH = np.ones(1)


def viscosity_switch(arrays: dict) -> tuple:
    """(switched, per-particle factor) for the force passes: solver.viscosity.switch's
    factors where the evaluator set them (arrays["switched"]), else (False, a dummy)."""
    if arrays.get("switched", False):
        return True, arrays["viscosity_switch"]
    return False, _NO_SWITCH


def forces(form: int, dim: int, n_real: int, arrays: dict, nbr, coefficients) -> None:
    """The force pass over the extended arrays (f copied to the ghosts first), with the energy
    rate built on arrays["drho"]; `coefficients` = (alpha, beta, g1, g2). In curvilinear
    geometry, or with solver.continuity = "volume" (arrays["area_form"]), the area form of
    `methods/rings.py` (curvature 0 in Cartesian coordinates: the volume form)."""
    a = arrays
    if a["area_form"]:
        from fvsph_cli.methods import rings

        rings.forces(form, a["curvature"], dim, n_real, a, nbr, coefficients)
        return
    to_ghosts(a["f"], n_real, a["ghost_src"])
    particle_terms(a["h"].shape[0], a["p"], a["rho"], a["h"], a["cs"], a["divv"],
                   *coefficients[2:], a["pressure_term"], a["heat_coefficient"])  # fmt: skip
    switched, switch = viscosity_switch(a)
    fill_partners(a["h"].shape[0], form, switched, a["rho"], a["cs"], a["f"],
                  a["pressure_term"], a["heat_coefficient"], a["u"], a["inverse_h"],
                  a["material"], switch, a["partners"])  # fmt: skip
    force_pass(form, dim, n_real, a["x"], a["v"], a["rho"], a["u"], a["h"], a["cs"], a["f"],
               nbr[0], nbr[1], *coefficients[:2], a["drho"], a["acc"], a["du"], a["mu_max"],
               switched, switch, a.get("flat_gradient", False), a["pressure_term"],
               a["heat_coefficient"], a["inverse_h"], a["inverse_h_power"],
               a["partners"])  # fmt: skip


@njit(cache=True)
def particle_terms(n_all, p, rho, h, cs, divv, g1, g2, pressure_term, heat_coefficient):
    """Each particle's p / rho^2 and artificial heat coefficient q = g1 h c + g2 h^2
    (|div v| - div v) (Monaghan 1992 / Fulk 1994), reals and ghosts: the force passes
    read them per pair."""
    for i in range(n_all):
        pressure_term[i] = p[i] / (rho[i] * rho[i])
        heat_coefficient[i] = g1 * h[i] * cs[i] + g2 * h[i] * h[i] * (abs(divv[i]) - divv[i])


@njit(cache=True)
def _inverse_divergence(dim, M, G):
    """tr(G M^-1): the velocity divergence from G_ab = sum_j V_j v_ji,a dW/dx_b and the
    kernel moment M_ab = sum_j V_j x_ji,a dW/dx_b (M = I in a full neighbourhood). An
    ill-conditioned M (a particle with neighbours on a line or plane in 2D/3D) is normalised
    by its mean diagonal only."""
    if dim == 1:
        return G[0, 0] / M[0, 0] if M[0, 0] > 0.0 else 0.0
    trace = 0.0
    for a in range(dim):
        trace += M[a, a]
    if trace <= 0.0:
        return 0.0
    scale = trace / dim
    if dim == 2:
        det = M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]
        if det > 1e-2 * scale * scale:
            # tr(G M^-1) with M^-1 = [[M11, -M01], [-M10, M00]] / det
            return (G[0, 0] * M[1, 1] - G[0, 1] * M[1, 0] - G[1, 0] * M[0, 1]
                    + G[1, 1] * M[0, 0]) / det  # fmt: skip
    else:
        c00 = M[1, 1] * M[2, 2] - M[1, 2] * M[2, 1]
        c01 = M[1, 2] * M[2, 0] - M[1, 0] * M[2, 2]
        c02 = M[1, 0] * M[2, 1] - M[1, 1] * M[2, 0]
        det = M[0, 0] * c00 + M[0, 1] * c01 + M[0, 2] * c02
        if det > 1e-2 * scale * scale * scale:
            # adjugate: inv_ba = cof_ab / det; div = sum_a sum_b G_ab inv_ba, in that order
            inv01 = M[0, 2] * M[2, 1] - M[0, 1] * M[2, 2]
            inv11 = M[0, 0] * M[2, 2] - M[0, 2] * M[2, 0]
            inv21 = M[0, 1] * M[2, 0] - M[0, 0] * M[2, 1]
            inv02 = M[0, 1] * M[1, 2] - M[0, 2] * M[1, 1]
            inv12 = M[0, 2] * M[1, 0] - M[0, 0] * M[1, 2]
            inv22 = M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]
            div = 0.0
            div += G[0, 0] * c00
            div += G[0, 1] * c01
            div += G[0, 2] * c02
            div += G[1, 0] * inv01
            div += G[1, 1] * inv11
            div += G[1, 2] * inv21
            div += G[2, 0] * inv02
            div += G[2, 1] * inv12
            div += G[2, 2] * inv22
            return div / det
    div = 0.0
    for a in range(dim):
        div += G[a, a]
    return div / scale


@threaded_jit
def normalised_divergence_pass(dim, n_real, x, v, rho, h, m, start, idx, divv, shepard,
                               moments):  # fmt: skip
    """The first-order-consistent velocity divergence (Randles & Libersky 1996; Bonet & Lok
    1999: grad v = G M^-1, exact for a linear velocity field whatever the neighbourhood) and
    the Shepard sum S_i = sum_j V_j W_ij with the self term (1 in a full neighbourhood, about
    0.73 on a lattice's surface row), with V_j = m_j / rho_j and the h_ij kernel. `moments`:
    an (n, 18) scratch, each particle's row its M and G (no allocation in the loop)."""
    for i in prange(n_real):
        M = moments[i, :9].reshape((3, 3))
        G = moments[i, 9:].reshape((3, 3))
        for c in range(3):
            for d in range(3):
                M[c, d] = 0.0
                G[c, d] = 0.0
        s = m[i] / rho[i] * kernel_w(0.0, h[i], dim)
        for k in range(np.uint64(start[i]), np.uint64(start[i + 1])):  # unsigned: the note above
            j = np.uint64(idx[k])
            r = pair_distance(x, i, j, dim)
            if r == 0.0:
                continue
            h_ij = 0.5 * (h[i] + h[j])
            vol = m[j] / rho[j]
            s += vol * kernel_w(r, h_ij, dim)
            g = vol * kernel_dwdr(r, h_ij, dim) / r  # grad_i W_ij = g (x_i - x_j) / vol
            for b in range(dim):
                grad_b = g * (x[i, b] - x[j, b])
                for a in range(dim):
                    M[a, b] += (x[j, a] - x[i, a]) * grad_b
                    G[a, b] += (v[j, a] - v[i, a]) * grad_b
        divv[i] = _inverse_divergence(dim, M, G)
        shepard[i] = s


#: a Shepard sum below this marks a deficient neighbourhood (1 inside a body; on a lattice
#: with h = 1.5 spacings 0.72-0.74 on the surface row in 1D-3D, 0.97-0.98 one spacing in)
SHEPARD_DEFICIENT = 0.95
NORMALISED_GAIN = 2.0


@njit(cache=True)
def normalise_free_surface(n_real, rho, divv_norm, shepard, drho):
    """drho_i = -rho_i div_i (the normalised divergence) where the neighbourhood is deficient,
    if it has the plain rate's sign, and at most NORMALISED_GAIN times the plain rate: the
    plain sum sees about half the expansion there, so a free surface kept its density."""
    for i in range(n_real):
        if shepard[i] < SHEPARD_DEFICIENT:
            plain = drho[i]
            normalised = -rho[i] * divv_norm[i]
            # a deficient neighbourhood sees at least about half the kernel: the plain sum is
            # at most NORMALISED_GAIN times too small; a larger or opposite correction is the
            # noise of a few scattered neighbours (a jet's spray in 3D), not a free surface
            if normalised * plain > 0.0:
                drho[i] = plain * min(normalised / plain, NORMALISED_GAIN)


def free_surface(dim: int, n_real: int, arrays: dict, nbr) -> None:
    """solver.free_surface = "normalised": after the rates (the energy rate keeps the plain
    sum, the exact partner of the momentum rate), the density rate at deficient particles."""
    a = arrays
    normalised_divergence_pass(dim, n_real, a["x"], a["v"], a["density"], a["h"], a["masses"],
                               nbr[0], nbr[1], a["divv_norm"], a["shepard"],
                               a["moments"])  # fmt: skip
    normalise_free_surface(n_real, a["density"], a["divv_norm"], a["shepard"], a["drho"])


@threaded_jit
def summed_density_pass(dim, n_real, x, h, rho, weight, material, start, idx, ratio, offset):
    """ratio_i = sum_j weight_j W(r_ij, h_ij) / rho_i over i's own material, with the self
    term weight_i W(0, h_i): the density the particles' positions give over the integrated
    one (weight = m in the mass and volume forms, m / (A_k |r|^k) on rings; 1 in a full
    neighbourhood, about 0.73 on a free surface or a material interface, far above 1 where
    the integrated density has drifted below the positions': solver.density_bound).
    offset_i = |sum_j V_j (x_j - x_i) W_ij| / (h_i sum_j V_j W_ij), V_j = weight_j / rho_j:
    how far off centre the neighbourhood's kernel-weighted centroid lies, in units of h (a
    few 0.01 in a full one, about 0.3 on a free surface: solver.density_bound_below)."""
    for i in prange(n_real):
        s = weight[i] * kernel_w(0.0, h[i], dim)
        shepard = s / rho[i]
        c0 = 0.0
        c1 = 0.0
        c2 = 0.0
        for k in range(np.uint64(start[i]), np.uint64(start[i + 1])):  # unsigned: the note above
            j = np.uint64(idx[k])
            if material[j] != material[i]:
                continue  # a denser material next to it is no deficit of its own
            r = pair_distance(x, i, j, dim)
            w = kernel_w(r, 0.5 * (h[i] + h[j]), dim)
            s += weight[j] * w
            vw = weight[j] / rho[j] * w
            shepard += vw
            c0 += vw * (x[j, 0] - x[i, 0])
            c1 += vw * (x[j, 1] - x[i, 1])
            c2 += vw * (x[j, 2] - x[i, 2])
        ratio[i] = s / rho[i]
        offset[i] = math.sqrt(c0 * c0 + c1 * c1 + c2 * c2) / (h[i] * shepard)
