"""Mirror ghost particles for symmetry planes through the origin (DESIGN §4.2).

A ghost is the image of a particle close to a plane x_a = 0: position and normal velocity
reflected, scalars copied. With several planes the images of images fill the corners. Ghosts are
rebuilt every step and are never written as particles.
"""

import numpy as np
from numba import njit

from fvsph_cli.kernels import SUPPORT


@njit(cache=True)
def ghost_sources(x, h, n_real, axes):
    """Indices of the source particle and the reflection mask of every ghost.

    A particle within 2 h_max of a plane gets an image across it. Returns (src, flip) with
    flip[g, a] = -1.0 where ghost g is reflected across axis a, else 1.0.
    """
    reach = SUPPORT * h[:n_real].max()
    n_axes = axes.shape[0]
    # images of images: each plane doubles the candidate set
    src = np.arange(n_real)
    flip = np.ones((n_real, 3))
    n_ghost_start = n_real
    all_src = src
    all_flip = flip
    for k in range(n_axes):
        a = axes[k]
        cnt = 0
        n_now = all_src.shape[0]
        for g in range(n_now):
            if abs(x[all_src[g], a]) < reach:
                cnt += 1
        new_src = np.empty(n_now + cnt, dtype=np.int64)
        new_flip = np.empty((n_now + cnt, 3))
        new_src[:n_now] = all_src
        new_flip[:n_now] = all_flip
        w = n_now
        for g in range(n_now):
            if abs(x[all_src[g], a]) < reach:
                new_src[w] = all_src[g]
                new_flip[w] = all_flip[g]
                new_flip[w, a] = -1.0
                w += 1
        all_src = new_src
        all_flip = new_flip
    return all_src[n_ghost_start:].copy(), all_flip[n_ghost_start:].copy()


@njit(cache=True)
def fill_ghosts(n_real, src, flip, x, v, scalars):
    """Write ghost entries (rows n_real...) of x, v and every scalar array in `scalars` (2D)."""
    for g in range(src.shape[0]):
        s = src[g]
        t = n_real + g
        for a in range(3):
            x[t, a] = flip[g, a] * x[s, a]
            v[t, a] = flip[g, a] * v[s, a]
        for k in range(scalars.shape[0]):
            scalars[k, t] = scalars[k, s]
