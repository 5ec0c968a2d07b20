"""The solid's stress terms in curvilinear geometry (``domain.geometry``): r-z, and the 1D
cylindrical and spherical radius, in the area form of `methods/rings.py` (docs/solids.md).

Axes: 0 the radius r, 1 the axis z (r-z and cylindrical) or a hoop direction (spherical),
2 the hoop direction theta; S is 3 x 3 over them (S_r theta = S_z theta = 0 by symmetry). The
hoop axes are HOOP[k]: 2 for k = 1, 1 and 2 for k = 2. As the pressure's terms with sigma =
-p I + S, from rho dv/dt = (1/r^k) div(r^k sigma) - (sum of the hoop components)/r e_r:

    dv_i/dt += 1/(r_i^k rho_i) sum_j a_j (r_i^k S_i + r_j^k S_j) . grad W_ij
               - S_hoop,i/(rho_i r_i) e_r
    du_i/dt -= 1/rho_i sum_j a_j S_i : (v_i - v_j) grad W_ij - ... + S_hoop,i v_r,i/(rho_i r_i)
    L_i      = -sum_j a_j (v_i - v_j) grad W_ij  (meridian),  L_hoop = v_r / r

(a_j the meridian area, `methods/rings.ring_areas`). The energy terms are the momentum
terms' exact partners (summed over pairs and the hoop terms they cancel).

The artificial stress (R = -epsilon sigma_k / rho^2 along each tensile principal direction,
`stress.artificial_stress`) acts in the meridian plane only, as the Cartesian mass form's
pair a_j rho_j f^n (R_i + R_j) . grad W_ij, with no r^k weights and no hoop term: it is there
against the pairing of particles, which the hoop direction has no particles for, and a
uniform R has no pair sum inside a body. Two r^k-weighted forms were tried and failed on the
Taylor bar: (r_i^k R_i + r_j^k R_j) with no hoop term leaves a uniform R's pair sum,
R Q_i / r_i^k (Q_i about a quarter of k r_i^(k-1)), which pulled a tensile state next to the
axis inwards; with a hoop term -R_hoop Q_i/(k r_i^k) that cancels it the hoop term acts on
a uniform hoop tension as a real stress would, and the bar blew up within 16-19 us. The
pair's force A_k a_i a_j rho_i rho_j f^n (R_i + R_j) . grad W is antisymmetric in the
meridian plane but the two rings' masses differ (r_i^k != r_j^k), so z-momentum is not
exactly kept by this term (the difference is of order h/r of its force); its power
A_k a_i a_j X_ij . (r_i^k v_i - r_j^k v_j) goes into u half to each side, so total energy
is exact. Ghosts across the axis (r_j < 0) carry R S R^T (S_rz reversed) and the signed
r_j^k, so r^k S extends smoothly across the axis, as r^k p does; each such pair's power,
which no partner cancels (the same from either side, as for the pressure), goes back into
u (`axis_work`): total energy stays conserved.
"""

import math

from numba import njit, prange

from fvsph_cli.jit import threaded_jit
from fvsph_cli.kernels import kernel_dwdr
from fvsph_cli.methods.rings import signed_power
from fvsph_cli.strength.stress import _jaumann, artificial_weight, correct_gradient


@njit(cache=True)
def hoop_stress(curvature, S, i):
    """The sum of the hoop components of S_i: S_theta theta (k = 1), + S_phi phi (k = 2)."""
    if curvature == 1:
        return S[i, 8]
    return S[i, 4] + S[i, 8]


@threaded_jit
def ring_stress_pass(curvature, dim, n_real, x, v, rho, h, area, S, R, spacing, material,
                     table, start, idx, exponent, corrected, acc, du, dS, strain_rate,
                     grad):  # fmt: skip
    """The deviatoric (and artificial) stress's momentum and energy rates added to acc and
    du, with the hoop terms, and for the solids the Jaumann rate dS and the equivalent strain
    rate (module docstring). R: `stress.artificial_stress` (per rho_i^2). `grad`: (n_real,
    18) scratch for L_i and the kernel moment."""
    k = curvature
    for i in prange(n_real):
        L = grad[i, :9].reshape((3, 3))
        moment = grad[i, 9:].reshape((3, 3))
        for c in range(18):
            grad[i, c] = 0.0
        rk_i = signed_power(x[i, 0], k)
        inv = 1.0 / (rk_i * rho[i])
        ax = 0.0
        ay = 0.0
        az = 0.0
        work = 0.0
        axis_work = 0.0
        for kk in range(start[i], start[i + 1]):
            j = idx[kk]
            d0 = x[i, 0] - x[j, 0]
            d1 = x[i, 1] - x[j, 1]
            d2 = x[i, 2] - x[j, 2]
            r = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
            if r == 0.0:
                continue
            h_ij = 0.5 * (h[i] + h[j])
            g = kernel_dwdr(r, h_ij, dim) / r
            grad_w = (g * d0, g * d1, g * d2)
            fn = artificial_weight(r, h_ij, 0.5 * (spacing[i] + spacing[j]), dim, exponent)
            rk_j = signed_power(x[j, 0], k)  # < 0 on a ghost across the axis for k = 1
            art_ij = fn * rho[i] * rho[j]  # the artificial pair in the meridian plane
            pair_work = 0.0
            p0 = 0.0
            p1 = 0.0
            p2 = 0.0
            art_power = 0.0
            for a in range(3):
                dv_a = v[i, a] - v[j, a]
                pull = 0.0
                art_a = 0.0
                for b in range(3):
                    ab = 3 * a + b
                    pull += (rk_i * S[i, ab] + rk_j * S[j, ab]) * grad_w[b]
                    art_a += art_ij * (R[i, ab] + R[j, ab]) * grad_w[b]
                    pair_work -= rk_i * S[i, ab] * dv_a * grad_w[b]
                    L[a, b] -= area[j] * dv_a * grad_w[b]
                    moment[a, b] -= area[j] * (d0 if a == 0 else d1 if a == 1 else d2) * grad_w[b]
                art_power += art_a * (rk_i * v[i, a] - rk_j * v[j, a])
                pa = area[j] * (inv * pull + art_a / rho[i])
                if a == 0:
                    p0 = pa
                elif a == 1:
                    p1 = pa
                else:
                    p2 = pa
            pair_work = area[j] * inv * (pair_work - 0.5 * art_power)
            ax += p0
            ay += p1
            az += p2
            work += pair_work
            if rk_j < 0.0:  # across the axis: the pair's power back into u (module docstring)
                axis_work -= v[i, 0] * p0 + v[i, 1] * p1 + v[i, 2] * p2 + pair_work
        # the hoop terms: -S_hoop/(rho r) e_r and its partner S_hoop v_r/(rho r)
        hoop = hoop_stress(k, S, i) / (rho[i] * x[i, 0])
        acc[i, 0] += ax - hoop
        acc[i, 1] += ay
        acc[i, 2] += az
        du[i] += work + axis_work + hoop * v[i, 0]
        if corrected:
            correct_gradient(dim, L, moment)
        hoop_rate = v[i, 0] / x[i, 0]
        L[2, 2] = hoop_rate
        if k == 2:
            L[1, 1] = hoop_rate
        _jaumann(i, L, S, table[material[i]], dS, strain_rate)
