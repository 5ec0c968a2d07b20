"""Pair terms in curvilinear coordinates (``domain.geometry``): axisymmetric r-z, and the
cylindrical and spherical 1D radius (docs/axisymmetric.md).

A particle at radius r = x_0 >= 0 is a ring (a shell in 1D) of mass m = A_k r^k rho a: a its
area in the meridian plane (length in 1D), k the curvature (1: r-z and cylindrical, A_1 =
2 pi; 2: spherical, A_2 = 4 pi). The kernel works in the meridian plane. The sums are in the
"volume" (area) form, with each neighbour's area a_j = m_j / (A_k |r_j|^k rho_j):

    drho_i/dt = rho_i sum_j a_j v_ij . grad W_ij - k rho_i v_r,i / r_i
    dv_i/dt   = -1/(r_i^k rho_i) sum_j a_j (r_i^k p_i + r_j^k p_j) grad W_ij + k p_i/(rho_i r_i) e_r
    du_i/dt   = p_i/rho_i sum_j a_j v_ij . grad W_ij - k p_i v_r,i / (rho_i r_i)

From the Lagrangian with rho_i = m_i / (A_k r_i^k a_i): the momentum and energy rates are
exact partners (total energy conserved to time-step error; z-momentum exactly). The first
sum is the meridian divergence, which h follows (seed eq. 14 on the area: dh/dt = -h/d of it).
Near the axis this form is what keeps it stable: a ring pushed towards the axis is compressed
by the hoop term (-k rho v_r/r), where in the mass form (sums weighted by m_j, the ring's own
density eta = A_k r^k rho tending to 0 with r) its area grew without bound and it fell in.

Mirror ghosts across the axis (r_j < 0) enter the pressure sum with r_j^k signed: r^k p is
then extended oddly (k = 1) or evenly (k = 2) across the axis, as a smooth function, and the
sum is consistent up to the axis (at uniform pressure it balances the hoop term on a full
lattice; with |r_j| the ring next to the axis was pushed off it at 0.57 p/(rho dx), and with
|r_j| in the axial component only, the blast ran ahead along the axis: docs/axisymmetric.md).
For k = 1 the sign breaks the mirror symmetry that conserves energy and z-momentum across the
axis. Energy: each such pair returns half of its pair's error to internal energy
(`axis_work`), so total energy is conserved as elsewhere; z-momentum is not (measured 3.5e-4
of sum m |v_z| on the charge at 7.2 us with fvsph, 4.7e-5 with standard).
Viscosity and artificial heat take |r|: the pair weight (|r_i|^k + |r_j|^k)/2 (dissipative,
symmetric, conservative).

With k = 0 (A_0 = 1, r^0 = 1, no hoop terms) these are the Cartesian volume form of
solver.continuity = "volume" (docs/volume-form.md): the same passes serve both.

Forms: MEAN_H (standard SPH: W at h_ij) and OWN_H (fvsph consistent: f_i p_i grad W(h_i) +
f_j p_j grad W(h_j), f_i from the area sums, at most RING_F_MAX); the literal fvsph form is
not derived here.
"""

import math

import numpy as np
from numba import njit, prange

from fvsph_cli.jit import threaded_jit
from fvsph_cli.kernels import dwdr_inverse
from fvsph_cli.methods.pairs import (
    MEAN_H,
    inverse_distance,
    particle_terms,
    to_ghosts,
    viscosity_pi,
    viscosity_switch,
)

# fvsph's grad-h factor f = 1 / (1 + h/(d S) dS/dh) (S the area sum) is bounded by this in
# curvilinear geometry: at a ring expanding into vacuum (the charge's outer top corner, at 1 %
# of rho0) dS/dh tends to -d S / h and f grew 2 -> 5 -> without bound in a few steps (the
# r-z charge failed at 20.4 us at 1.96 mm); a denominator past its pole gave f = -126 and a
# negative h in the predicted state. f > 2 or f < 0 means a neighbourhood too sparse for the
# correction: f is then 2; the rates stay exact partners (energy as before).
RING_F_MAX = 2.0


@njit(cache=True)
def signed_power(r, k):
    """r^k with r's sign kept for k = 1 (odd) and lost for k = 2 (even); 1 for k = 0 (the
    volume form in Cartesian coordinates)."""
    if k == 0:
        return 1.0
    return r if k == 1 else r * r


@threaded_jit
def ring_areas(n_all, curvature, revolution, x, rho, m, area, unit):
    """a = m / (A_k |r|^k rho) over reals and ghosts (the meridian area each stands for), and
    the unit 'density' the continuity pass divides by (its sums are then area sums)."""
    for i in prange(n_all):
        r = abs(x[i, 0])
        area[i] = m[i] / (revolution * signed_power(r, curvature) * rho[i])
        unit[i] = 1.0


@threaded_jit
def ring_force_pass(
    form,
    curvature,
    dim,
    n_real,
    x,
    v,
    rho,
    u,
    h,
    area,
    p,
    cs,
    f,
    divv,
    material,
    start,
    idx,
    alpha,
    beta,
    g1,
    g2,
    drho_energy,
    acc,
    du,
    mu_max,
    switched,
    switch,
    heat_coefficient,
    inverse_h,
    inverse_h_power,
    ring_power,
    pair_kernel,
    own_kernel,
):
    """Momentum and energy rates in the area form (module docstring), with Monaghan's
    viscosity (Pi_ij as in Cartesian SPH, weighted by rho_j and the pair's mean |r|^k / r_i^k)
    and artificial heat (within a material only: pairs.force_pass); the hoop terms are added
    after (`curvilinear_terms`).
    drho_energy: the area sums' rate (the meridian divergence, with f for OWN_H).
    heat_coefficient, inverse_h, inverse_h_power and ring_power (r^k, signed): each
    particle's, computed once (`pairs.particle_terms`, `kernels.inverse_powers`,
    `ring_powers`), not once per pair; pair_kernel and own_kernel: each pair's (dW/dr) / r at
    h_ij and h_i from the continuity pass."""
    for i in prange(n_real):
        rk_i = ring_power[i]
        inv = 1.0 / (rk_i * rho[i])
        q_i = heat_coefficient[i]
        ax = 0.0
        ay = 0.0
        az = 0.0
        visc_work = 0.0
        heat = 0.0
        axis_work = 0.0
        mu_i = 0.0
        for kk in range(np.uint64(start[i]), np.uint64(start[i + 1])):  # unsigned: pairs.py
            j = np.uint64(idx[kk])
            dx0 = x[i, 0] - x[j, 0]
            dx1 = x[i, 1] - x[j, 1]
            dx2 = x[i, 2] - x[j, 2]
            r2 = dx0 * dx0 + dx1 * dx1 + dx2 * dx2
            vr = (v[i, 0] - v[j, 0]) * dx0 + (v[i, 1] - v[j, 1]) * dx1 + (v[i, 2] - v[j, 2]) * dx2
            h_ij = 0.5 * (h[i] + h[j])
            inverse_gap = 1.0 / (r2 + 0.01 * h_ij * h_ij)
            inverse_rho_ij = 2.0 / (rho[i] + rho[j])
            gradient_ij = pair_kernel[kk]  # (dW/dr) / r at h_ij
            rk_j = ring_power[j]  # < 0 on a ghost across the axis for k = 1
            weight = 0.5 * (abs(rk_i) + abs(rk_j)) / rk_i  # the pair's mean |r|^k over r_i^k
            pi_ij, mu = viscosity_pi(vr, h_ij, 0.5 * (cs[i] + cs[j]), inverse_gap,
                                     inverse_rho_ij, alpha, beta)  # fmt: skip
            if switched:  # solver.viscosity.switch: Balsara's factor, the pair's mean
                pi_ij *= 0.5 * (switch[i] + switch[j])
            mu_i = max(mu_i, abs(mu))
            if form == MEAN_H:
                own = p[i] * rk_i * gradient_ij
                other = p[j] * rk_j * gradient_ij
            else:
                own = f[i] * p[i] * rk_i * own_kernel[kk]
                r = math.sqrt(r2)
                gradient_j = dwdr_inverse(r, inverse_h[j], inverse_h_power[j], dim)
                other = f[j] * p[j] * rk_j * gradient_j * inverse_distance(r)
            visc = weight * rho[j] * pi_ij * gradient_ij
            coef = area[j] * ((own + other) * inv + visc)
            ax -= coef * dx0
            ay -= coef * dx1
            az -= coef * dx2
            if rk_j < 0.0:
                # across the axis (other < 0 here): this pair and its mirror change the total
                # energy by twice a_j (-other v_i - own v_g) . x_ig / (r r_i^k rho_i) per unit
                # mass of i (the same from either side): each takes half back
                vi_dx = v[i, 0] * dx0 + v[i, 1] * dx1 + v[i, 2] * dx2
                axis_work -= area[j] * inv * (-other * vi_dx - own * (vi_dx - vr))
            visc_work += 0.5 * area[j] * visc * vr
            if material[j] != material[i]:
                continue
            q_j = heat_coefficient[j]
            # r dW/dr = r^2 (dW/dr) / r
            heat += (
                area[j] * rho[j] * weight * (q_i + q_j) * (u[i] - u[j]) * r2 * gradient_ij
                * inverse_rho_ij * inverse_gap
            )  # fmt: skip
        acc[i, 0] = ax
        acc[i, 1] = ay
        acc[i, 2] = az
        du[i] = p[i] / rho[i] * drho_energy[i] + visc_work + heat + axis_work
        mu_max[i] = mu_i


@threaded_jit
def curvilinear_terms(n_real, curvature, x, v, rho, p, acc, drho, du, drho_physical):
    """The hoop terms: dv_r/dt += k p/(rho r), du/dt -= k p v_r/(rho r) (exact partners),
    and the density's rate rho (d_area - k v_r/r) from the area sums' rate `drho`."""
    for i in prange(n_real):
        if curvature == 0:  # the volume form in Cartesian coordinates: no hoop terms
            drho_physical[i] = rho[i] * drho[i]
            continue
        r = x[i, 0]
        hoop = curvature * p[i] / (rho[i] * r)
        acc[i, 0] += hoop
        du[i] -= hoop * v[i, 0]
        drho_physical[i] = rho[i] * (drho[i] - curvature * v[i, 0] / r)


def forces(form: int, curvature: int, dim: int, n_real: int, arrays: dict, nbr, coefficients):
    """The area-form force pass over the extended arrays (f to the ghosts first)."""
    a = arrays
    to_ghosts(a["f"], n_real, a["ghost_src"])
    n_all = a["h"].shape[0]
    particle_terms(n_all, a["p"], a["rho"], a["h"], a["cs"], a["divv"], *coefficients[2:],
                   a["pressure_term"], a["heat_coefficient"])  # fmt: skip
    ring_powers(n_all, curvature, a["x"], a["ring_power"])
    ring_force_pass(form, curvature, dim, n_real, a["x"], a["v"], a["rho"], a["u"], a["h"],
                    a["area"], a["p"], a["cs"], a["f"], a["divv"], a["material"], nbr[0], nbr[1],
                    *coefficients,
                    a["drho"], a["acc"], a["du"], a["mu_max"],
                    *viscosity_switch(a), a["heat_coefficient"], a["inverse_h"],
                    a["inverse_h_power"], a["ring_power"], a["pair_kernel"],
                    a["own_kernel"])  # fmt: skip


@njit(cache=True)
def ring_powers(n_all, curvature, x, out):
    """out_i = r_i^k, signed (`signed_power`), of every real and ghost."""
    for i in range(n_all):
        out[i] = signed_power(x[i, 0], curvature)
