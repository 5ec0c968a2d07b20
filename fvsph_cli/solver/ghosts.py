"""Mirror ghost particles for symmetry planes through the origin and rigid walls anywhere
(DESIGN §4.2; `geometry.domain.Geometry.images`).

A ghost is the image of a real particle under a mirror image t: x -> R_t x + d_t, R_t a
product of reflections I - 2 n n^T across planes n . x = c. Its fields are its source's,
transformed as the field table says (`fvsph_cli.fields`): scalars copied, a point (the
position) mapped to R_t x + d_t, a vector to R_t v (a rigid free-slip wall: the normal
velocity reversed, the tangential kept), a tensor to R_t T R_t^T. For a plane x_a = 0 that is
the sign flip of component a (and T_bc times s_b s_c). With several orthogonal planes the
images of images fill the corners. Only images
within 2 max(h_i, h_s) of some real particle i are made (`neighbors.gather_pairs` finds them);
ghosts are rebuilt every step and never written out.
"""

from numba import njit, prange

from fvsph_cli.jit import threaded_jit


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


@threaded_jit
def fill_ghosts(n_real, n_ghost, ghost_src, ghost_refl, rot, shift, block, rank, affine):
    """Write ghost rows n_real ... n_real + n_ghost - 1 of every field of `block`
    (fields, rows, components) of one rank from their source particles under their image
    t = ghost_refl[g] (rot[t], shift[t]): rank 0 copies; rank 1 (3 components) maps v to
    R v, or x to R x + d where affine[k] (a point); rank 2 (9 components, row-major 3 x 3)
    maps T to R T R^T. Zero entries of R are skipped: an axis plane only flips signs, bit for
    bit as negation."""
    for g in prange(n_ghost):
        s = ghost_src[g]
        t = n_real + g
        m = ghost_refl[g]
        for k in range(block.shape[0]):
            if rank == 0:
                block[k, t, 0] = block[k, s, 0]
            elif rank == 1:
                for a in range(3):
                    value = shift[m, a] if affine[k] else 0.0
                    for b in range(3):
                        if rot[m, a, b] != 0.0:
                            value += rot[m, a, b] * block[k, s, b]
                    block[k, t, a] = value
            else:
                for a in range(3):
                    for b in range(3):
                        value = 0.0
                        for c in range(3):
                            if rot[m, a, c] == 0.0:
                                continue
                            for d in range(3):
                                if rot[m, b, d] != 0.0:
                                    value += rot[m, a, c] * block[k, s, 3 * c + d] * rot[m, b, d]
                        block[k, t, 3 * a + b] = value
