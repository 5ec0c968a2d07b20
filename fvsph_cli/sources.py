"""Energy deposited into particles at t = 0 (`[[deposits]]`, e.g. the Sedov blast).

A deposit of energy E at position P over radius R gives particle i the share

    m_i du_i = E m_i W_i / sum_j m_j W_j,   W_i = W(|x_i - P|, R / 2)

of the energy (cubic spline, support 2 (R / 2) = R), so that sum_i m_i du_i = E exactly and the
specific energy added, du_i, is a kernel-smoothed point source. R = 0 (the default) means one
kernel support, 2 h0, of the particle nearest to P. If no particle lies strictly inside R, the
nearest particle takes all of E.

With symmetry planes the modelled particles are one 2^k-th of the whole problem: the weights sum
the kernel over the mirror images of P (so the deposit is symmetric across each plane) and the
modelled particles receive E, i.e. the unfolded problem holds 2^k E.
"""

from __future__ import annotations

from itertools import product
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from fvsph_cli.solver.state import State

AXES = {"x": 0, "y": 1, "z": 2}


def _spline_shape(q: np.ndarray) -> np.ndarray:
    """Dimensionless cubic-spline shape f(q) (support q < 2); normalisation cancels here."""
    f = np.zeros_like(q)
    inner = q < 1.0
    outer = (q >= 1.0) & (q < 2.0)
    f[inner] = 1.0 - 1.5 * q[inner] ** 2 + 0.75 * q[inner] ** 3
    f[outer] = 0.25 * (2.0 - q[outer]) ** 3
    return f


def mirror_images(position: np.ndarray, symmetry: list[str]) -> np.ndarray:
    """(2^k, 3) images of a point under the k mirror planes (duplicates kept: a point on a
    plane is its own image, and equal weight on every copy leaves the shares unchanged)."""
    axes = [AXES[a] for a in symmetry]
    images = []
    for signs in product((1.0, -1.0), repeat=len(axes)):
        image = position.copy()
        for axis, sign in zip(axes, signs, strict=True):
            image[axis] *= sign
        images.append(image)
    return np.array(images)


def deposit_shares(
    x: np.ndarray,
    m: np.ndarray,
    h: np.ndarray,
    position,
    energy: float,
    radius: float = 0.0,
    symmetry: list[str] = (),
) -> tuple[np.ndarray, float]:
    """Energy (J) given to each particle by one deposit, and the radius actually used (m)."""
    pos = np.zeros(3)
    pos[: len(position)] = position
    images = mirror_images(pos, list(symmetry))
    # distance of every particle to every image: (N, 2^k)
    dist = np.sqrt(((x[:, None, :] - images[None, :, :]) ** 2).sum(axis=2))
    nearest = int(np.argmin(dist.min(axis=1)))
    if radius <= 0.0:
        radius = 2.0 * float(h[nearest])
    weight = m * _spline_shape(dist / (0.5 * radius)).sum(axis=1)
    shares = np.zeros(x.shape[0])
    total = weight.sum()
    if total > 0.0:
        shares[:] = energy * weight / total
    else:
        shares[nearest] = energy
    return shares, radius


def apply_deposits(state: State, params) -> None:
    """Add each deposit of the typed case `params` to the internal energy of the particles
    it covers."""
    for deposit in params.deposits:
        shares, _ = deposit_shares(
            state.x,
            state.m,
            state.h,
            deposit.position,
            float(deposit.energy),
            float(deposit.radius),
            state.geometry.symmetry,
        )
        state.u += shares / state.m
