"""Neighbour search: a bounding-volume tree over particles sorted along a Morton curve.

Pairs (i, j), i a real particle, j any particle (real or mirror image), j != i, within
2 max(h_i, h_j): the support of W(r, h_ij) with h_ij = (h_i + h_j)/2 and of W(r, h_i).

Why a tree and not a cell grid: the products of a charge span a factor 7 in h (compressed
gas beside gas expanding into vacuum); cells sized for one h make the others visit far too many
candidates. Here the particles are sorted along a Z-order (Morton) curve by a stable radix sort,
consecutive runs of LEAF_SIZE particles form the leaves of a complete binary tree in heap
layout, and every node stores its bounding box and its largest h. A query for particle i
descends into a node only if the node's box lies within 2 max(h_i, h_max(node)) of i: one
pass finds the symmetric pair set, for any spread of h, with no second gather or serial pass.

Mirror images across symmetry planes and walls are found the same way, by querying the tree at
the reflected position of i (reflecting the query is the same as reflecting the particles, a
reflection being its own inverse); only images that some real particle needs become ghosts.

On a line (1D without mirrors) a sweep along the sorted particles replaces the tree
(`gather_pairs_line`): the same lists, less code to compile.

The neighbours of i come out in increasing index of the extended array (sorted reals, then
ghosts ordered by reflection and source): a function of the state alone, whatever the thread
count, so that results are deterministic and a resumed run continues bit for bit.
"""

import numpy as np
from numba import njit, prange

from fvsph_cli.jit import threaded_jit
from fvsph_cli.kernels import SUPPORT

LEAF_SIZE = 8
KEY_BITS = 30  # Morton key bits: 10 per axis in 3D, 15 in 2D, 30 in 1D
RADIX_BITS = 10  # three stable counting-sort passes over 30-bit keys
RADIX_BUCKETS = 1 << RADIX_BITS
GROUP_LEVEL = 1  # a search group: 2^GROUP_LEVEL leaves (16 particles) share one tree walk
GROUP_BLOCK = 64  # groups per parallel task (one candidate-leaf buffer each)
LEAF_ROOM = 512  # candidate leaves a group collects before testing them (at most)


@njit(cache=True, inline="always")
def _axis_grid(x, n, a, dim, top):
    """(lowest coordinate, cells per metre) of axis a on a grid of top + 1 cells."""
    if a >= dim:
        return 0.0, 0.0
    lo = hi = x[0, a]
    for i in range(n):
        lo = min(lo, x[i, a])
        hi = max(hi, x[i, a])
    return lo, (top / (hi - lo) if hi > lo else 0.0)


@njit(cache=True)
def morton_keys(x, n, dim, keys):
    """Z-order key of each of the first n positions, on a grid over their bounding box."""
    bits = KEY_BITS // dim
    top = (1 << bits) - 1
    # np.int64(axis), not the literal: Numba compiles a callee once per literal argument
    lo0, s0 = _axis_grid(x, n, np.int64(0), dim, top)
    lo1, s1 = _axis_grid(x, n, np.int64(1), dim, top)
    lo2, s2 = _axis_grid(x, n, np.int64(2), dim, top)
    for i in range(n):
        c0 = min(int((x[i, 0] - lo0) * s0), top)
        c1 = min(int((x[i, 1] - lo1) * s1), top)
        c2 = min(int((x[i, 2] - lo2) * s2), top)
        key = 0
        for b in range(bits - 1, -1, -1):
            key = (key << 1) | ((c0 >> b) & 1)
            if dim > 1:
                key = (key << 1) | ((c1 >> b) & 1)
            if dim > 2:
                key = (key << 1) | ((c2 >> b) & 1)
        keys[i] = key


@njit(cache=True)
def radix_argsort(keys, n, perm, tmp, counts):
    """Stable argsort of n non-negative keys below 2**KEY_BITS into perm (LSD radix sort)."""
    for i in range(n):
        perm[i] = i
    for shift in range(0, KEY_BITS, RADIX_BITS):
        for b in range(RADIX_BUCKETS + 1):
            counts[b] = 0
        for i in range(n):
            counts[((keys[perm[i]] >> shift) & (RADIX_BUCKETS - 1)) + 1] += 1
        for b in range(RADIX_BUCKETS):
            counts[b + 1] += counts[b]
        for i in range(n):
            d = (keys[perm[i]] >> shift) & (RADIX_BUCKETS - 1)
            tmp[counts[d]] = perm[i]
            counts[d] += 1
        for i in range(n):
            perm[i] = tmp[i]


def tree_leaves(n: int) -> int:
    """Leaf count of the complete tree over n particles (a power of two)."""
    leaves = 1
    while leaves * LEAF_SIZE < n:
        leaves *= 2
    return leaves


@threaded_jit
def build_tree(xs, hs, n, n_leaves, node_lo, node_hi, node_hmax):
    """Boxes and largest h of the 2 n_leaves nodes (heap layout: children of k are 2k, 2k+1;
    leaf k covers the sorted particles [k LEAF_SIZE, (k+1) LEAF_SIZE)). Empty leaves get an
    inverted box, which no query reaches."""
    for k in prange(n_leaves):
        node = n_leaves + k
        hmax = 0.0
        for a in range(3):
            node_lo[node, a] = np.inf
            node_hi[node, a] = -np.inf
        for p in range(k * LEAF_SIZE, min((k + 1) * LEAF_SIZE, n)):
            hmax = max(hmax, hs[p])
            for a in range(3):
                node_lo[node, a] = min(node_lo[node, a], xs[p, a])
                node_hi[node, a] = max(node_hi[node, a], xs[p, a])
        node_hmax[node] = hmax
    for node in range(n_leaves - 1, 0, -1):
        left = 2 * node
        node_hmax[node] = max(node_hmax[left], node_hmax[left + 1])
        for a in range(3):
            node_lo[node, a] = min(node_lo[left, a], node_lo[left + 1, a])
            node_hi[node, a] = max(node_hi[left, a], node_hi[left + 1, a])


@njit(cache=True)
def _box_distance2(q0, q1, q2, node, node_lo, node_hi):
    d2 = 0.0
    q = (q0, q1, q2)
    unsigned = np.uint64(node)  # no wraparound check per access (methods/pairs.py)
    for a in range(3):
        gap = max(node_lo[unsigned, a] - q[a], q[a] - node_hi[unsigned, a], 0.0)
        d2 += gap * gap
    return d2


@njit(cache=True)
def _query(q0, q1, q2, h_q, skip, code_base, xs, hs, n, n_leaves, node_lo, node_hi, node_hmax,
           out, count, cap):  # fmt: skip
    """Append code_base + j for every sorted particle j != skip with |q - x_j| < 2 max(h_q, h_j)
    to out[count:cap] (counting on past cap); returns the new count. Depth-first, left child
    first, without a stack: the complete heap layout gives the next node arithmetically, and
    the leaves are visited in increasing particle order."""
    node = np.int64(1)  # not the literal 1: `_box_distance2` would compile for it too
    while True:
        reach = SUPPORT * max(h_q, node_hmax[node])
        if _box_distance2(q0, q1, q2, node, node_lo, node_hi) < reach * reach:
            if node < n_leaves:
                node = 2 * node
                continue
            first = (node - n_leaves) * LEAF_SIZE
            for j in range(first, min(first + LEAF_SIZE, n)):
                if j == skip:
                    continue
                d0 = q0 - xs[j, 0]
                d1 = q1 - xs[j, 1]
                d2 = q2 - xs[j, 2]
                rad = SUPPORT * max(h_q, hs[j])
                if count < cap:  # branch-free, as in _test_leaves
                    out[count] = code_base + j
                count += d0 * d0 + d1 * d1 + d2 * d2 < rad * rad
        while node & 1:  # a right child: its parent's subtree is done
            node >>= 1
        if node == 0:
            return count
        node += 1


@njit(cache=True, inline="always")
def _image_near(x0, x1, x2, t, normals, offsets, reach):
    """Whether a point lies within `reach` of every plane that image t reflects across."""
    for b in range(normals.shape[0]):
        if t & (1 << b):
            dist = normals[b, 0] * x0 + normals[b, 1] * x1 + normals[b, 2] * x2 - offsets[b]
            if not abs(dist) < reach:
                return False
    return True


@njit(cache=True, inline="always")
def image_point(x0, x1, x2, t, rot, shift):
    """R_t x + d_t: the image of a point under mirror image t (zero entries of R_t skipped, so
    that a plane through the origin normal to an axis only flips the sign of a component)."""
    x = (x0, x1, x2)
    out = [shift[t, 0], shift[t, 1], shift[t, 2]]
    for a in range(3):
        for b in range(3):
            if rot[t, a, b] != 0.0:
                out[a] += rot[t, a, b] * x[b]
    return out[0], out[1], out[2]


@njit(cache=True, inline="always")
def _box_gap2(lo0, lo1, lo2, hi0, hi1, hi2, node, node_lo, node_hi):
    """Squared distance between a box and a node's box (0 where they overlap)."""
    d2 = 0.0
    lo = (lo0, lo1, lo2)
    hi = (hi0, hi1, hi2)
    unsigned = np.uint64(node)  # no wraparound check per access (methods/pairs.py)
    for a in range(3):
        gap = max(node_lo[unsigned, a] - hi[a], lo[a] - node_hi[unsigned, a], 0.0)
        d2 += gap * gap
    return d2


@njit(cache=True, inline="always")
def _image_box(me, t, rot, shift, node_lo, node_hi):
    """The box around the image of node me's box under mirror image t (its 8 corners' images;
    t = 0, the identity: the box itself)."""
    lo = [np.inf, np.inf, np.inf]
    hi = [-np.inf, -np.inf, -np.inf]
    for corner in range(8 if t else 1):
        c0 = node_hi[me, 0] if corner & 1 else node_lo[me, 0]
        c1 = node_hi[me, 1] if corner & 2 else node_lo[me, 1]
        c2 = node_hi[me, 2] if corner & 4 else node_lo[me, 2]
        if t:
            c0, c1, c2 = image_point(c0, c1, c2, t, rot, shift)
        q = (c0, c1, c2)
        for a in range(3):
            lo[a] = min(lo[a], q[a])
            hi[a] = max(hi[a], q[a])
    if t == 0:
        for a in range(3):
            hi[a] = node_hi[me, a]
    return lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]


# A particle's tests of the candidate leaves' boxes run as one vectorised loop (the search
# 1.2 times as fast, the same lists): the boxes are first copied into rows at constant
# offsets, so that LLVM checks them against the results once (methods/pairs.py: the pair
# loops), and the test divides nothing (no zero check under error_model="numpy").
BOX_LO0, BOX_LO1, BOX_LO2, BOX_HI0, BOX_HI1, BOX_HI2, BOX_HMAX, BOX_END = (
    row * LEAF_ROOM for row in range(8)
)
BOX_ROWS = 8


@njit(cache=True, inline="always")
def _gather_boxes(leaves, n_found, n_leaves, node_lo, node_hi, node_hmax, boxes):
    """The candidate leaves' boxes, largest h and the end of their particles (as floats)."""
    for k in range(n_found):
        node = np.uint64(leaves[k])  # no wraparound check per access (methods/pairs.py)
        boxes[BOX_LO0 + k] = node_lo[node, 0]
        boxes[BOX_LO1 + k] = node_lo[node, 1]
        boxes[BOX_LO2 + k] = node_lo[node, 2]
        boxes[BOX_HI0 + k] = node_hi[node, 0]
        boxes[BOX_HI1 + k] = node_hi[node, 1]
        boxes[BOX_HI2 + k] = node_hi[node, 2]
        boxes[BOX_HMAX + k] = node_hmax[node]
        boxes[BOX_END + k] = (leaves[k] - n_leaves + 1) * LEAF_SIZE


@njit(cache=True, error_model="numpy")
def _box_tests(q0, q1, q2, h_q, lowest, n_found, boxes, passed):
    """passed[k]: leaf k's box lies within 2 max(h_q, h_max(leaf)) of q (`_box_distance2`'s
    sum, the same bits) and holds a particle from `lowest` on."""
    for k in range(n_found):
        gap0 = max(boxes[BOX_LO0 + k] - q0, q0 - boxes[BOX_HI0 + k], 0.0)
        gap1 = max(boxes[BOX_LO1 + k] - q1, q1 - boxes[BOX_HI1 + k], 0.0)
        gap2 = max(boxes[BOX_LO2 + k] - q2, q2 - boxes[BOX_HI2 + k], 0.0)
        reach = SUPPORT * max(h_q, boxes[BOX_HMAX + k])
        near = gap0 * gap0 + gap1 * gap1 + gap2 * gap2 < reach * reach
        passed[k] = near & (boxes[BOX_END + k] > lowest)


@njit(cache=True, inline="always")
def _test_leaves(first_i, last_i, t, near, leaves, n_found, xs, hs, n, n_leaves, node_lo,
                 node_hi, node_hmax, rot, shift, scratch, row0, counts, cap, upper, boxes,
                 passed):  # fmt: skip
    """Append to the list of each of the group's particles [first_i, last_i) its neighbours
    among the particles of the candidate leaves (node numbers, in increasing order): each
    leaf's box first, against the particle, then the leaf's particles one by one. t = 0: the
    reals (code j, i itself skipped; with `upper`, j > i only); t > 0: the neighbours of i's
    image under mirror image t (code t n + j), for the particles with near[i - first_i]
    only. Particle i's list is scratch row i - row0. `boxes` and `passed`: scratch for the
    leaves' boxes (`_gather_boxes`) and each particle's box tests."""
    code_base = t * n
    _gather_boxes(leaves, n_found, n_leaves, node_lo, node_hi, node_hmax, boxes)
    for i in range(first_i, last_i):
        if t:
            if not near[i - first_i]:
                continue
            q0, q1, q2 = image_point(xs[i, 0], xs[i, 1], xs[i, 2], t, rot, shift)
            skip = -1
        else:
            q0 = xs[i, 0]
            q1 = xs[i, 1]
            q2 = xs[i, 2]
            skip = i
        h_q = hs[i]
        c = counts[i]
        lowest = i + 1 if upper and t == 0 else 0
        _box_tests(q0, q1, q2, h_q, lowest, n_found, boxes, passed)
        for k in range(n_found):
            if not passed[k]:
                continue
            first = (leaves[k] - n_leaves) * LEAF_SIZE
            for j in range(max(first, lowest), min(first + LEAF_SIZE, n)):
                if j == skip:
                    continue
                unsigned = np.uint64(j)  # no wraparound check per access (methods/pairs.py)
                d0 = q0 - xs[unsigned, 0]
                d1 = q1 - xs[unsigned, 1]
                d2 = q2 - xs[unsigned, 2]
                rad = SUPPORT * max(h_q, hs[unsigned])
                # branch-free: write j, keep it by advancing c (the test is unpredictable)
                if c < cap:
                    scratch[i - row0, c] = code_base + j
                c += d0 * d0 + d1 * d1 + d2 * d2 < rad * rad
        counts[i] = c


@njit(cache=True, inline="always")
def _group_query(group, level, t, near, xs, hs, n, n_leaves, node_lo, node_hi, node_hmax,
                 rot, shift, leaves, scratch, row0, counts, cap, upper, boxes,
                 passed):  # fmt: skip
    """The neighbours of every particle of one group (the node `level` above the leaves,
    2^level leaves), or of their images under mirror image t, by one tree walk for the whole
    group: a node is entered if its box lies within 2 max(h_max(group), h_max(node)) of the
    group's box (or its image's: no pair of the two can be nearer); the leaves reached are
    collected in `leaves` (tested, by `_test_leaves`, when it is full and at the end). The
    walk visits leaves in increasing particle order, so each list comes out as `_query`'s:
    the same pairs in the same order. With `upper` (t = 0), subtrees holding no particle
    past the group's first are not entered."""
    me = (n_leaves >> level) + group
    first_i = (group << level) * LEAF_SIZE
    last_i = min(first_i + (LEAF_SIZE << level), n)
    lo0, lo1, lo2, hi0, hi1, hi2 = _image_box(me, t, rot, shift, node_lo, node_hi)
    h_group = node_hmax[me]
    room = leaves.shape[0]
    n_found = 0
    node = np.int64(1)  # not the literal 1: `_box_gap2` would compile for it too
    down = 0  # levels from node down to the leaves: its subtree ends before particle
    while n_leaves >> down > 1:  # (((node + 1) << down) - n_leaves) LEAF_SIZE
        down += 1
    lowest = first_i + 1 if upper and t == 0 else 0
    while True:
        reach = SUPPORT * max(h_group, node_hmax[np.uint64(node)])
        past = (((node + 1) << down) - n_leaves) * LEAF_SIZE > lowest
        gap2 = _box_gap2(lo0, lo1, lo2, hi0, hi1, hi2, node, node_lo, node_hi)
        if past and gap2 < reach * reach:
            if node < n_leaves:
                node = 2 * node
                down -= 1
                continue
            leaves[n_found] = node
            n_found += 1
        while node & 1:  # a right child: its parent's subtree is done
            node >>= 1
            down += 1
        done = node == 0
        if n_found == room or (done and n_found > 0):
            # one call site: Numba inlines it once (its compile time was 8.4 s with four)
            _test_leaves(first_i, last_i, t, near, leaves, n_found, xs, hs, n, n_leaves,
                         node_lo, node_hi, node_hmax, rot, shift, scratch, row0, counts,
                         cap, upper, boxes, passed)  # fmt: skip
            n_found = 0
        if done:
            return
        node += 1


@threaded_jit
def gather_pairs(xs, hs, n, n_leaves, node_lo, node_hi, node_hmax, normals, offsets, rot, shift,
                 ok, cap, scratch, counts, leaf_room=LEAF_ROOM, first=0, last=-1,
                 upper=False):  # fmt: skip
    """Neighbour codes of the sorted reals i in [first, last) (last = -1: n; first a multiple
    of the group size) into scratch[i - first, :cap]; counts[i] may exceed cap (then the caller
    enlarges cap and calls again); returns the longest. Code j < n: real j; code t n + s: the
    image of real s under mirror image t (bit b of t reflects across plane b: normals[b] . x =
    offsets[b]; x -> rot[t] x + shift[t]; ok[t] = 0: no such image). One tree walk per group
    of 16 particles for the reals and one per mirror image that some particle of the group is
    near (`_group_query`; only planes within reach of i are queried: every particle lies on
    the material side of every plane); normals None: no mirrors (the reals alone, compiled
    without the images' code: 1.3 s less compiling, serial). `leaf_room`: the candidate leaves a
    group collects before testing them (a test makes it small). `upper`: of the reals, only
    j > i (each pair of reals tested once; `lower_counts` and `full_rows` make the whole
    lists from these)."""
    n_images = ok.shape[0]
    reach_all = SUPPORT * node_hmax[1]
    level = min(GROUP_LEVEL, int(np.log2(n_leaves)))
    group_size = LEAF_SIZE << level
    last = n if last < 0 else last
    first_group = first // group_size
    n_groups = (last + group_size - 1) // group_size
    n_blocks = (n_groups - first_group + GROUP_BLOCK - 1) // GROUP_BLOCK
    for block in prange(n_blocks):
        leaves = np.empty(min(leaf_room, LEAF_ROOM), np.int64)  # (the boxes' rows hold LEAF_ROOM)
        boxes = np.empty(BOX_ROWS * LEAF_ROOM)
        passed = np.empty(LEAF_ROOM, np.bool_)
        near = np.empty(group_size, np.bool_)
        lo_group = first_group + block * GROUP_BLOCK
        for group in range(lo_group, min(lo_group + GROUP_BLOCK, n_groups)):
            first_i = group * group_size
            last_i = min(first_i + group_size, n)
            for i in range(first_i, last_i):
                counts[i] = 0
            for t in range(n_images):  # the reals (t = 0), then the images
                if t > 0:
                    if normals is None:  # no mirrors: Numba prunes the images' code
                        break
                    if ok[t] == 0:
                        continue
                    any_near = False
                    for i in range(first_i, last_i):
                        reach_i = max(SUPPORT * hs[i], reach_all)
                        near[i - first_i] = _image_near(xs[i, 0], xs[i, 1], xs[i, 2], t,
                                                        normals, offsets, reach_i)  # fmt: skip
                        any_near |= near[i - first_i]
                    if not any_near:
                        continue
                # one call site: Numba inlines the walk and its tests once
                _group_query(group, level, t, near, xs, hs, n, n_leaves, node_lo, node_hi,
                             node_hmax, rot, shift, leaves, scratch, first, counts, cap, upper,
                             boxes, passed)  # fmt: skip
    worst = 0
    for i in range(first, last):
        worst = max(worst, counts[i])
    return worst


# On a line (1D, no mirrors) the sorted particles are in order of x (a 1D Morton key is x's
# cell on a grid of 2^30 cells; a stable sort keeps a cell's particles in their input order,
# so x may step back by at most one cell), and a sweep finds each particle's neighbours
# without the tree: what `gather_pairs` finds, in the same order (increasing j), by the same
# test. The slab's first run compiles it instead of the tree and its walk (2.5 s less).
LINE_MARGIN_CELLS = 2.0  # how far past the reach a sweep goes: x steps back by one cell at most


@threaded_jit
def gather_pairs_line(xs, hs, n, cap, scratch, counts, first=0, last=-1, upper=False):
    """`gather_pairs` for particles on a line (positions on axis 0 only) with no mirror images:
    the neighbour codes (real j) of the sorted reals i in [first, last) into
    scratch[i - first, :cap], counts[i] counting on past cap; with `upper` j > i only;
    returns the longest. Each particle's sweep runs from i down, then up, while the
    coordinate gap is within 2 max(h) plus LINE_MARGIN_CELLS Morton cells (`morton_keys`'
    grid): no particle past the stop can be within reach."""
    last = n if last < 0 else last
    lo = hi = xs[0, 0]
    h_max = 0.0
    for j in range(n):
        lo = min(lo, xs[j, 0])
        hi = max(hi, xs[j, 0])
        h_max = max(h_max, hs[j])
    sweep = SUPPORT * h_max + LINE_MARGIN_CELLS * (hi - lo) / ((1 << KEY_BITS) - 1)
    for i in prange(first, last):
        q0 = xs[i, 0]
        q1 = xs[i, 1]
        q2 = xs[i, 2]
        h_q = hs[i]
        lowest = i + 1
        if not upper:
            while lowest > 0 and q0 - xs[lowest - 1, 0] <= sweep:
                lowest -= 1
        highest = i + 1
        while highest < n and xs[highest, 0] - q0 <= sweep:
            highest += 1
        c = 0
        for j in range(lowest, highest):
            if j == i:
                continue
            unsigned = np.uint64(j)  # no wraparound check per access (methods/pairs.py)
            d0 = q0 - xs[unsigned, 0]
            d1 = q1 - xs[unsigned, 1]
            d2 = q2 - xs[unsigned, 2]
            rad = SUPPORT * max(h_q, hs[unsigned])
            if c < cap:  # `_test_leaves`' test and write, the same bits
                scratch[i - first, c] = j
            c += d0 * d0 + d1 * d1 + d2 * d2 < rad * rad
        counts[i] = c
    worst = 0
    for i in range(first, last):
        worst = max(worst, counts[i])
    return worst


@njit(cache=True)  # a reference for the tests: serial, so that it compiles in half the time
def gather_pairs_per_particle(xs, hs, n, n_leaves, node_lo, node_hi, node_hmax, normals,
                              offsets, rot, shift, ok, cap, scratch, counts):  # fmt: skip
    """`gather_pairs` with one tree walk per particle and per image (the search before the
    walk per group; the reference its test compares with). Neighbour codes of every sorted
    real i into scratch[i, :cap]; counts[i] may exceed cap
    (then the caller enlarges cap and calls again). Code j < n: real j; code t n + s: the image
    of real s under mirror image t (bit b of t reflects across plane b: normals[b] . x =
    offsets[b]; x -> rot[t] x + shift[t]; ok[t] = 0: no such image). Only planes within reach
    of i are queried: every particle lies on the material side of every plane."""
    n_images = ok.shape[0]
    reach_all = SUPPORT * node_hmax[1]
    for i in range(n):
        reach_i = max(SUPPORT * hs[i], reach_all)
        c = _query(xs[i, 0], xs[i, 1], xs[i, 2], hs[i], i, 0, xs, hs, n, n_leaves,
                   node_lo, node_hi, node_hmax, scratch[i], 0, cap)  # fmt: skip
        for t in range(1, n_images):
            if ok[t] == 0 or not _image_near(xs[i, 0], xs[i, 1], xs[i, 2], t, normals, offsets,
                                             reach_i):  # fmt: skip
                continue
            q0, q1, q2 = image_point(xs[i, 0], xs[i, 1], xs[i, 2], t, rot, shift)
            c = _query(q0, q1, q2, hs[i], -1, t * n, xs, hs, n, n_leaves,
                       node_lo, node_hi, node_hmax, scratch[i], c, cap)  # fmt: skip
        counts[i] = c
    worst = 0
    for i in range(n):
        worst = max(worst, counts[i])
    return worst


def pack_rows(first, last, scratch, counts, start, idx):
    """Append the codes of the lists of [first, last) (scratch row i - first) to the CSR
    arrays: start[first] is set, start[first + 1 : last + 1] and idx from there are filled."""
    _offsets(first, last, counts, start)
    _copy_rows(first, last, scratch, counts, start, idx)


@njit(cache=True)
def _offsets(first, last, counts, start):
    for i in range(first, last):
        start[i + 1] = start[i] + counts[i]


@threaded_jit
def _copy_rows(first, last, scratch, counts, start, idx):
    for i in prange(first, last):
        s = np.uint64(start[i])  # unsigned: no wraparound check per access (methods/pairs.py)
        row = scratch[i - first]
        for k in range(np.uint64(counts[i])):
            idx[s + k] = row[k]


@threaded_jit
def lower_counts(n, start, idx, blocks, lower):
    """lower[j]: the reals k < j whose upper list (CSR start, idx from `gather_pairs` with
    `upper`) holds j; blocks[b, j]: those of the b-th of blocks.shape[0] equal ranges of k
    (one per thread: each counts its own row, no two threads write one entry)."""
    n_blocks = blocks.shape[0]
    for b in prange(n_blocks):
        row = blocks[b]
        for j in range(n):
            row[j] = 0
        for k in range(b * n // n_blocks, (b + 1) * n // n_blocks):
            for e in range(np.uint64(start[k]), np.uint64(start[k + 1])):  # unsigned: above
                j = idx[e]
                if j < n:
                    row[np.uint64(j)] += 1
    for j in prange(n):
        total = 0
        for b in range(n_blocks):
            total += blocks[b, j]
        lower[j] = total


def full_rows(n, half_start, half_idx, lower, whole, blocks, start, idx):
    """The whole lists (CSR start, idx; start filled from their lengths `whole`, lower plus
    the upper lists') from the upper ones: row i is the k < i that hold i (increasing k),
    then i's own upper list and images (as `gather_pairs` wrote them): the lists of the
    search without `upper`, pair for pair. `blocks`: `lower_counts`'s (overwritten),
    whatever its number of blocks."""
    start[0] = 0
    _offsets(0, n, whole, start)
    _copy_upper(n, half_start, half_idx, lower, start, idx)
    _block_positions(n, start, blocks)
    _copy_lower(n, half_start, half_idx, blocks, idx)


@threaded_jit
def _copy_upper(n, half_start, half_idx, lower, start, idx):
    for i in prange(n):
        s = start[i] + lower[i]
        for e in range(np.uint64(half_start[i]), np.uint64(half_start[i + 1])):  # unsigned
            idx[np.uint64(s)] = half_idx[e]
            s += 1


@threaded_jit
def _block_positions(n, start, blocks):
    """blocks[b, j]: where block b's first entry of row j goes (the blocks before it first)."""
    for j in prange(n):
        position = start[j]
        for b in range(blocks.shape[0]):
            count = blocks[b, j]
            blocks[b, j] = position
            position += count


@threaded_jit
def _copy_lower(n, half_start, half_idx, blocks, idx):
    n_blocks = blocks.shape[0]
    for b in prange(n_blocks):
        position = blocks[b]
        for k in range(b * n // n_blocks, (b + 1) * n // n_blocks):  # increasing k
            for e in range(np.uint64(half_start[k]), np.uint64(half_start[k + 1])):  # unsigned
                j = half_idx[e]
                if j < n:
                    slot = np.uint64(j)
                    idx[np.uint64(position[slot])] = k
                    position[slot] += 1


@threaded_jit
def number_ghosts(n, n_images, start, idx, ghost_id, ghost_src, ghost_refl):
    """Give every image some real particle's list holds (codes in the CSR idx) a ghost index,
    ordered by reflection then source; returns the ghost count. ghost_id[(t - 1) n + s] is
    the index of image (t, s)."""
    m = (n_images - 1) * n
    for c in range(m):
        ghost_id[c] = -1
    if m == 0:
        return 0
    for i in prange(n):
        for k in range(start[i], start[i + 1]):
            code = idx[k]
            if code >= n:
                ghost_id[code - n] = 0  # many threads may mark the same image: same value
    g = 0
    for c in range(m):
        if ghost_id[c] == 0:
            ghost_id[c] = g
            ghost_src[g] = c % n
            ghost_refl[g] = c // n + 1
            g += 1
    return g


@threaded_jit
def ghost_indices(n, start, idx, ghost_id):
    """The CSR codes of images become n + their ghost index, in place."""
    for i in prange(n):
        for k in range(start[i], start[i + 1]):
            code = idx[k]
            if code >= n:
                idx[k] = n + ghost_id[code - n]
