"""Mirror ghost particles for symmetry planes through the origin (DESIGN §4.2).

A ghost is the image of a real particle under a reflection t (bit b of t flips axis axes[b]).
Its fields are its source's, transformed as the field table says (`fvsph_cli.fields`):
scalars copied, a vector's components along the flipped axes negated, a tensor's T_ab
multiplied by s_a s_b. With several planes the images of images fill the corners. Only images
within 2 max(h_i, h_s) of some real particle i are made (`neighbors.gather_pairs` finds them);
ghosts are rebuilt every step and never written out.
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
def fill_ghosts(n_real, n_ghost, ghost_src, ghost_refl, axes, block, rank):
    """Write ghost rows n_real ... n_real + n_ghost - 1 of every field of `block`
    (fields, rows, components) of one rank from their source particles: rank 0 copies,
    rank 1 (3 components) negates the flipped axes, rank 2 (9 components, row-major 3 x 3)
    multiplies component (a, b) by s_a s_b."""
    for g in prange(n_ghost):
        s = ghost_src[g]
        t = n_real + g
        s0, s1, s2 = reflection_signs(ghost_refl[g], axes)
        signs = (s0, s1, s2)
        for k in range(block.shape[0]):
            if rank == 0:
                block[k, t, 0] = block[k, s, 0]
            elif rank == 1:
                block[k, t, 0] = s0 * block[k, s, 0]
                block[k, t, 1] = s1 * block[k, s, 1]
                block[k, t, 2] = s2 * block[k, s, 2]
            else:
                for a in range(3):
                    for b in range(3):
                        block[k, t, 3 * a + b] = signs[a] * signs[b] * block[k, s, 3 * a + b]
