"""Mirror ghost particles for symmetry planes through the origin (DESIGN §4.2).

A ghost is the image of a real particle under a reflection t (bit b of t flips axis axes[b]):
position and normal velocity reflected, scalars copied. With several planes the images of
images fill the corners. Only images within 2 max(h_i, h_s) of some real particle i are made
(`neighbors.gather_pairs` finds them); ghosts are rebuilt every step and never written out.
"""

from numba import njit, prange


@njit(cache=True)
def reflection_signs(t, axes):
    """(s0, s1, s2): -1.0 on the axes reflection t flips, else 1.0."""
    s0 = s1 = s2 = 1.0
    for b in range(axes.shape[0]):
        if t & (1 << b):
            if axes[b] == 0:
                s0 = -1.0
            elif axes[b] == 1:
                s1 = -1.0
            else:
                s2 = -1.0
    return s0, s1, s2


@njit(cache=True, parallel=True)
def fill_ghosts(n_real, n_ghost, ghost_src, ghost_refl, axes, x, v, scalars):
    """Write ghost rows n_real ... n_real + n_ghost - 1 of x, v and of every row of `scalars`
    (a 2D array, one quantity per row) from their source particles."""
    for g in prange(n_ghost):
        s = ghost_src[g]
        t = n_real + g
        s0, s1, s2 = reflection_signs(ghost_refl[g], axes)
        x[t, 0] = s0 * x[s, 0]
        x[t, 1] = s1 * x[s, 1]
        x[t, 2] = s2 * x[s, 2]
        v[t, 0] = s0 * v[s, 0]
        v[t, 1] = s1 * v[s, 1]
        v[t, 2] = s2 * v[s, 2]
        for k in range(scalars.shape[0]):
            scalars[k, t] = scalars[k, s]
