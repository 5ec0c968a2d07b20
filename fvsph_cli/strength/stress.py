"""The solid's terms: deviatoric stress in the momentum and energy rates, its Jaumann rate,
radial return onto the yield surface, artificial stress, spall and the elastic sound speed.

Total stress sigma = -p I + S (S the deviatoric stress, 3 x 3 row-major in 9 columns whatever
the dimension: in 1D and 2D S_yy, S_zz are those of uniaxial and plane strain). With
grad_i W_ij = g (x_i - x_j), g = W'(r, h_ij) / r (Libersky & Petschek 1991; Gray, Monaghan &
Swift 2001, eqs. 4-8):

    dv_i/dt += sum_j m_j (S_i/rho_i^2 + S_j/rho_j^2 + f_ij^n (R_i + R_j)) . grad_i W_ij
    du_i/dt -= sum_j m_j (S_i/rho_i^2 + f_ij^n (R_i + R_j) / 2) : (v_i - v_j) grad_i W_ij
    dS_i/dt  = 2 G (D_i - tr(D_i) I / 3) + Omega_i S_i - S_i Omega_i         (Jaumann)

with L_i = sum_j (m_j/rho_j)(v_j - v_i) grad_i W_ij, D its symmetric part, Omega its skew one.
With solver.continuity = "volume" the pair weights follow the pressure's volume form: S_i/rho_i^2
+ S_j/rho_j^2 becomes (S_i + S_j)/(rho_i rho_j), and S_i/rho_i^2 in the energy term
S_i/(rho_i rho_j) (its exact partner again), so a heavy neighbour across a material interface
weighs by its volume, not its mass.
The energy term is the exact partner of the momentum term (summed over pairs they cancel), so
the stress power, plastic work included, goes into u and the total energy is conserved; the
radial return then only turns elastic shear energy into heat. R_i: the artificial stress,
-epsilon sigma_k / rho_i^2 along each tensile principal direction k of sigma_i (Monaghan
2000; Gray et al. 2001, eq. 21), f_ij = W(r, h_ij) / W(spacing_ij, h_ij).
"""

import math

import numpy as np
from numba import njit, prange

from fvsph_cli.jit import threaded_jit
from fvsph_cli.kernels import kernel_w, pair_dwdr
from fvsph_cli.strength.flow import FAILURE_STRAIN, MODEL, SHEAR, SPALL, flow_stress, temperature

JACOBI_SWEEPS = 12  # a symmetric 3 x 3 converges to round-off in 4-6


@njit(cache=True)
def symmetric_eigen(a, q):
    """Eigen-decomposition of the symmetric 3 x 3 `a` in place (cyclic Jacobi): on return its
    diagonal holds the eigenvalues and the columns of `q` the eigenvectors."""
    for r in range(3):
        for c in range(3):
            q[r, c] = 1.0 if r == c else 0.0
    for _ in range(JACOBI_SWEEPS):
        off = a[0, 1] * a[0, 1] + a[0, 2] * a[0, 2] + a[1, 2] * a[1, 2]
        scale = a[0, 0] * a[0, 0] + a[1, 1] * a[1, 1] + a[2, 2] * a[2, 2]
        if off <= 1e-30 * scale or off == 0.0:
            return
        for p in range(2):
            for s in range(p + 1, 3):
                if a[p, s] == 0.0:
                    continue
                theta = (a[s, s] - a[p, p]) / (2.0 * a[p, s])
                t = math.copysign(1.0, theta) / (abs(theta) + math.sqrt(theta * theta + 1.0))
                c = 1.0 / math.sqrt(t * t + 1.0)
                sn = t * c
                for k in range(3):  # a <- J^T a J, J the rotation in the (p, s) plane
                    akp, aks = a[k, p], a[k, s]
                    a[k, p] = c * akp - sn * aks
                    a[k, s] = sn * akp + c * aks
                for k in range(3):
                    apk, ask = a[p, k], a[s, k]
                    a[p, k] = c * apk - sn * ask
                    a[s, k] = sn * apk + c * ask
                for k in range(3):
                    qkp, qks = q[k, p], q[k, s]
                    q[k, p] = c * qkp - sn * qks
                    q[k, s] = sn * qkp + c * qks


@njit(cache=True)
def von_mises(S, i):
    """sqrt(3/2 S:S) of row i of an (n, 9) deviatoric stress."""
    s2 = 0.0
    for c in range(9):
        s2 += S[i, c] * S[i, c]
    return math.sqrt(1.5 * s2)


@threaded_jit
def solid_after_eos(n, material, table, rho, u, p, cs, damage, temp):
    """After the EOS, for the particles of solid materials: the temperature; spall (damage
    = 1 where p < -spall_pressure); no tension once damaged; and the sound speed of the
    longitudinal wave, c_L^2 = c^2 + 4 G / (3 rho), for the time step and the viscosity."""
    for i in prange(n):
        row = table[material[i]]
        if row[MODEL] == 0.0:
            continue
        temp[i] = temperature(row, u[i])
        if damage[i] == 0.0 and row[SPALL] > 0.0 and p[i] < -row[SPALL]:
            damage[i] = 1.0
        if damage[i] > 0.0:
            p[i] = max(p[i], 0.0)
        else:
            cs[i] = math.sqrt(cs[i] * cs[i] + 4.0 * row[SHEAR] / (3.0 * rho[i]))


@threaded_jit
def artificial_stress(n_all, material, table, rho, p, S, epsilon, R, scratch):
    """R_i (n_all, 9): -epsilon sigma_k / rho_i^2 along each principal direction of
    sigma_i = -p_i I + S_i where sigma_k > 0 (tension), else 0; fluids and damaged particles
    have no deviatoric stress and no tension, so 0. `scratch`: (n_all, 18)."""
    for i in prange(n_all):
        for c in range(9):
            R[i, c] = 0.0
        if epsilon == 0.0 or table[material[i], MODEL] == 0.0:
            continue
        a = scratch[i, :9].reshape((3, 3))
        q = scratch[i, 9:].reshape((3, 3))
        tensile = False
        for r in range(3):
            for c in range(3):
                a[r, c] = S[i, 3 * r + c] - (p[i] if r == c else 0.0)
            tensile = tensile or a[r, r] > 0.0
        if not tensile and a[0, 1] == 0.0 and a[0, 2] == 0.0 and a[1, 2] == 0.0:
            continue  # diagonal and compressive: no tensile principal stress
        symmetric_eigen(a, q)
        for k in range(3):
            lam = a[k, k]
            if lam <= 0.0:
                continue
            coef = -epsilon * lam / (rho[i] * rho[i])
            for r in range(3):
                for c in range(3):
                    R[i, 3 * r + c] += coef * q[r, k] * q[c, k]


@njit(cache=True)
def artificial_weight(r, h_ij, spacing_ij, dim, exponent):
    """f^n = (W(r) / W(spacing))^n of the artificial stress's pair (Monaghan 2000); 0 when it
    is off (exponent 0) or the spacing is outside the kernel."""
    if exponent <= 0.0:
        return 0.0
    w_spacing = kernel_w(spacing_ij, h_ij, dim)
    if w_spacing <= 0.0:
        return 0.0
    return (kernel_w(r, h_ij, dim) / w_spacing) ** exponent


@threaded_jit
def stress_pass(dim, n_real, x, v, rho, h, m, S, R, spacing, material, table, start, idx,
                exponent, volume, corrected, acc, du, dS, strain_rate, grad, flat):  # fmt: skip
    """The deviatoric stress's (and the artificial stress's) momentum and energy rates added
    to acc and du, and for the solids the Jaumann rate dS and the equivalent strain rate
    sqrt(2/3 D':D') (module docstring; `volume`: the volume form's weights; `corrected`: L
    times the inverse kernel moment, `correct_gradient`). `grad`: (n_real, 18) scratch for
    L_i and the moment M_i. `flat`: the force pass's flattened pair gradient
    (solver.kernel_gradient), in the momentum, energy, L and M alike."""
    for i in prange(n_real):
        L = grad[i, :9].reshape((3, 3))
        moment = grad[i, 9:].reshape((3, 3))
        for c in range(18):
            grad[i, c] = 0.0
        inv2_i = 1.0 / (rho[i] * rho[i])
        ax = 0.0
        ay = 0.0
        az = 0.0
        work = 0.0
        for k in range(np.uint64(start[i]), np.uint64(start[i + 1])):  # unsigned: pairs.py
            j = np.uint64(idx[k])
            d0 = x[i, 0] - x[j, 0]
            d1 = x[i, 1] - x[j, 1]
            d2 = x[i, 2] - x[j, 2]
            r = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
            if r == 0.0:
                continue
            h_ij = 0.5 * (h[i] + h[j])
            g = pair_dwdr(r, h_ij, dim, flat) / r
            grad_w = (g * d0, g * d1, g * d2)
            fn = artificial_weight(r, h_ij, 0.5 * (spacing[i] + spacing[j]), dim, exponent)
            if volume:
                w_i = w_j = 1.0 / (rho[i] * rho[j])
            else:
                w_i, w_j = inv2_i, 1.0 / (rho[j] * rho[j])
            vol_j = m[j] / rho[j]
            for a in range(3):
                dv_a = v[i, a] - v[j, a]
                pull = 0.0
                for b in range(3):
                    ab = 3 * a + b
                    artificial = fn * (R[i, ab] + R[j, ab])
                    pull += (S[i, ab] * w_i + S[j, ab] * w_j + artificial) * grad_w[b]
                    work -= m[j] * (S[i, ab] * w_i + 0.5 * artificial) * dv_a * grad_w[b]
                    L[a, b] -= vol_j * dv_a * grad_w[b]
                    moment[a, b] -= vol_j * (d0 if a == 0 else d1 if a == 1 else d2) * grad_w[b]
                if a == 0:
                    ax += m[j] * pull
                elif a == 1:
                    ay += m[j] * pull
                else:
                    az += m[j] * pull
        acc[i, 0] += ax
        acc[i, 1] += ay
        acc[i, 2] += az
        du[i] += work
        if corrected:
            correct_gradient(dim, L, moment)
        _jaumann(i, L, S, table[material[i]], dS, strain_rate)


@njit(cache=True)
def correct_gradient(dim, L, M):
    """L <- L M^-1 over the first `dim` axes: the velocity gradient exact for a linear velocity
    field whatever the neighbourhood (Randles & Libersky 1996; Bonet & Lok 1999), with the
    kernel moment M_ab = sum_j V_j (x_j - x_i)_a dW/dx_b (the identity in a full neighbourhood
    of a fine lattice). Where M is ill-conditioned (neighbours on a line or a plane), L is
    divided by M's mean diagonal only. The energy term keeps the plain sums (the momentum's
    exact partner): the stress rate sees the true strain rate at a free surface, where the
    plain sum sees about half of it, and the energy stays conserved. M is overwritten with
    its inverse (no allocation)."""
    trace = 0.0
    for a in range(dim):
        trace += M[a, a]
    if trace <= 0.0:
        return
    scale = trace / dim
    ok = False
    if dim == 1:
        M[0, 0] = 1.0 / M[0, 0]
        ok = True
    elif dim == 2:
        det = M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]
        if det > 1e-2 * scale * scale:
            m00, m01, m10, m11 = M[0, 0], M[0, 1], M[1, 0], M[1, 1]
            M[0, 0], M[0, 1] = m11 / det, -m01 / det
            M[1, 0], M[1, 1] = -m10 / det, m00 / det
            ok = True
    else:
        c00 = M[1, 1] * M[2, 2] - M[1, 2] * M[2, 1]
        c01 = M[1, 2] * M[2, 0] - M[1, 0] * M[2, 2]
        c02 = M[1, 0] * M[2, 1] - M[1, 1] * M[2, 0]
        det = M[0, 0] * c00 + M[0, 1] * c01 + M[0, 2] * c02
        if det > 1e-2 * scale * scale * scale:
            # the adjugate: inv_ab = cofactor_ba / det
            i01 = (M[0, 2] * M[2, 1] - M[0, 1] * M[2, 2]) / det
            i02 = (M[0, 1] * M[1, 2] - M[0, 2] * M[1, 1]) / det
            i11 = (M[0, 0] * M[2, 2] - M[0, 2] * M[2, 0]) / det
            i12 = (M[0, 2] * M[1, 0] - M[0, 0] * M[1, 2]) / det
            i21 = (M[0, 1] * M[2, 0] - M[0, 0] * M[2, 1]) / det
            i22 = (M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]) / det
            M[0, 0], M[0, 1], M[0, 2] = c00 / det, i01, i02
            M[1, 0], M[1, 1], M[1, 2] = c01 / det, i11, i12
            M[2, 0], M[2, 1], M[2, 2] = c02 / det, i21, i22
            ok = True
    if not ok:
        for a in range(dim):
            for b in range(dim):
                M[a, b] = 1.0 / scale if a == b else 0.0
    for a in range(dim):
        r0 = r1 = r2 = 0.0
        for c in range(dim):
            r0 += L[a, c] * M[c, 0]
            if dim > 1:
                r1 += L[a, c] * M[c, 1]
            if dim > 2:
                r2 += L[a, c] * M[c, 2]
        L[a, 0] = r0
        if dim > 1:
            L[a, 1] = r1
        if dim > 2:
            L[a, 2] = r2


@njit(cache=True)
def _jaumann(i, L, S, row, dS, strain_rate):
    """dS_i = 2 G dev(D) + Omega S - S Omega, and sqrt(2/3 dev(D):dev(D)); 0 for a fluid."""
    if row[MODEL] == 0.0:
        for c in range(9):
            dS[i, c] = 0.0
        strain_rate[i] = 0.0
        return
    g2 = 2.0 * row[SHEAR]
    trace = (L[0, 0] + L[1, 1] + L[2, 2]) / 3.0
    dd = 0.0
    for a in range(3):
        for b in range(3):
            d_ab = 0.5 * (L[a, b] + L[b, a]) - (trace if a == b else 0.0)
            dd += d_ab * d_ab
            spin = 0.0
            for c in range(3):
                omega_ac = 0.5 * (L[a, c] - L[c, a])
                omega_cb = 0.5 * (L[c, b] - L[b, c])
                spin += omega_ac * S[i, 3 * c + b] - S[i, 3 * a + c] * omega_cb
            dS[i, 3 * a + b] = g2 * d_ab + spin
    strain_rate[i] = math.sqrt(2.0 / 3.0 * dd)


@threaded_jit
def clip_to_yield(n, material, table, S, eps_p, strain_rate, temp, damage):
    """The predicted stress of an evaluation onto the yield surface (no plastic strain
    booked: the step's return does that, `radial_return`)."""
    for i in prange(n):
        row = table[material[i]]
        if row[MODEL] == 0.0:
            continue
        _return(i, row, S, eps_p, strain_rate, temp, damage, False)


@threaded_jit
def radial_return(n, material, table, S, eps_p, strain_rate, temp, damage):
    """After the step: S onto the yield surface (Wilkins 1964), the plastic strain increment
    (sqrt(3/2 S:S) - Y) / (3 G), and failure where it reaches failure_strain. The count of
    particles that yielded."""
    count = 0
    for i in prange(n):
        row = table[material[i]]
        if row[MODEL] == 0.0:
            continue
        count += _return(i, row, S, eps_p, strain_rate, temp, damage, True)
    return count


@njit(cache=True)
def _return(i, row, S, eps_p, strain_rate, temp, damage, book):
    """Radial return of particle i (1 if it yielded); a damaged particle holds no stress."""
    if damage[i] > 0.0:
        for c in range(9):
            S[i, c] = 0.0
        return 0
    y = flow_stress(row, eps_p[i], strain_rate[i], temp[i])
    j2 = von_mises(S, i)
    if j2 <= y:
        return 0
    scale = y / j2
    for c in range(9):
        S[i, c] *= scale
    if book:
        eps_p[i] += (j2 - y) / (3.0 * row[SHEAR])
        if row[FAILURE_STRAIN] > 0.0 and eps_p[i] >= row[FAILURE_STRAIN]:
            damage[i] = 1.0
            for c in range(9):
                S[i, c] = 0.0
    return 1


@threaded_jit
def balsara_factors(n, perm, material, table, grad, cs, h, out):
    """solver.viscosity.switch = "balsara": out_i = |div v| / (|div v| + |curl v| + 1e-4
    c/h) (Balsara 1995) of each solid from the evaluation's velocity gradient (`grad[:, :9]`,
    L_ab = dv_a/dx_b in Morton order, perm to state order: corrected, with the hoop rates),
    1 for a fluid. Plastic flow is shear at nearly no divergence: the factor takes the
    viscosity out of it and leaves it in a shock (docs/solids.md: the Taylor bar)."""
    for k in prange(n):
        i = perm[k]
        if table[material[i], MODEL] == 0.0:
            out[i] = 1.0
            continue
        div = abs(grad[k, 0] + grad[k, 4] + grad[k, 8])
        curl = math.sqrt((grad[k, 7] - grad[k, 5]) ** 2 + (grad[k, 2] - grad[k, 6]) ** 2
                         + (grad[k, 3] - grad[k, 1]) ** 2)  # fmt: skip
        out[i] = div / (div + curl + 1e-4 * cs[i] / h[i])


@threaded_jit
def gradient_density_rate(n_real, material, table, rho, grad, rho_rate):
    """solver.solid_density = "gradient": the solids' density rate -rho_i tr(L_i), L_i the
    step's velocity gradient (`grad[:, :9]`, corrected and with its hoop rates as the stress
    pass left it); the fluids' rate stays the continuity sums'."""
    for i in prange(n_real):
        if table[material[i], MODEL] == 0.0:
            continue
        rho_rate[i] = -rho[i] * (grad[i, 0] + grad[i, 4] + grad[i, 8])
