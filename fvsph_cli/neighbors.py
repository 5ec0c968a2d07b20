"""Neighbour search: a cell linked list (counting sort into cells) and its brute-force twin.

Pairs (i, j), i a real particle, j any particle (real or ghost), j != i, within
2 max(h_i, h_j): the support of W(r, h_ij) with h_ij = (h_i + h_j)/2 and of W(r, h_i).
Result in CSR form: the neighbours of i are idx[start[i]:start[i + 1]].
"""

import math

import numpy as np
from numba import njit, prange

from fvsph_cli.kernels import SUPPORT

MAX_CELLS_PER_PARTICLE = 4  # cap on the grid size when particles spread far (vacuum expansion)


@njit(cache=True)
def _grid(x, n_all, dim, cell_size):
    lo = np.zeros(3)
    ncell = np.ones(3, dtype=np.int64)
    for a in range(dim):
        lo[a] = x[:n_all, a].min()
        hi = x[:n_all, a].max()
        ncell[a] = max(1, int(math.floor((hi - lo[a]) / cell_size)) + 1)
    # enlarge the cells if the grid would be far larger than the particle count
    while ncell[0] * ncell[1] * ncell[2] > MAX_CELLS_PER_PARTICLE * n_all + 27:
        cell_size *= 1.5
        for a in range(dim):
            hi = x[:n_all, a].max()
            ncell[a] = max(1, int(math.floor((hi - lo[a]) / cell_size)) + 1)
    return lo, ncell, cell_size


@njit(cache=True)
def _cell_coord(x, i, a, lo, cell_size, ncell):
    c = int((x[i, a] - lo[a]) / cell_size)
    return min(max(c, 0), ncell[a] - 1)


@njit(cache=True)
def _bin(x, n_all, dim, lo, ncell, cell_size):
    n_cells = ncell[0] * ncell[1] * ncell[2]
    cell_of = np.empty(n_all, dtype=np.int64)
    counts = np.zeros(n_cells + 1, dtype=np.int64)
    for i in range(n_all):
        c = 0
        for a in range(dim - 1, -1, -1):
            c = c * ncell[a] + _cell_coord(x, i, a, lo, cell_size, ncell)
        cell_of[i] = c
        counts[c + 1] += 1
    cell_start = np.cumsum(counts)
    fill = cell_start[:-1].copy()
    order = np.empty(n_all, dtype=np.int64)
    for i in range(n_all):
        order[fill[cell_of[i]]] = i
        fill[cell_of[i]] += 1
    return cell_start, order


@njit(cache=True)
def _cell_range(x, i, a, dim, lo, cell_size, ncell, span):
    """First and last cell along axis a within `span` cells of particle i."""
    if a >= dim:
        return 0, 0
    c = _cell_coord(x, i, a, lo, cell_size, ncell)
    reach = min(int(math.ceil(span)), ncell[a])
    return max(c - reach, 0), min(c + reach, ncell[a] - 1)


@njit(cache=True)
def _gather(i, x, h, dim, lo, ncell, cell_size, cell_start, order, out, cross, write_at, n_real):
    """Count, or store from out[write_at], the j != i with r_ij < 2 h_i (i's own support).

    When storing, cross[k] = 1 marks a real j whose own support does not reach i (r >= 2 h_j):
    j needs i added to its list. The cells scanned reach 2 h_i, however large h_i is.
    """
    # cell ranges per axis (unused axes have one cell); scalars, no allocation per particle
    span = SUPPORT * h[i] / cell_size
    z0, z1 = _cell_range(x, i, 2, dim, lo, cell_size, ncell, span)
    y0, y1 = _cell_range(x, i, 1, dim, lo, cell_size, ncell, span)
    x0, x1 = _cell_range(x, i, 0, dim, lo, cell_size, ncell, span)
    rad2 = (SUPPORT * h[i]) ** 2
    count = 0
    for cz in range(z0, z1 + 1):
        for cy in range(y0, y1 + 1):
            for cx in range(x0, x1 + 1):
                c = (cz * ncell[1] + cy) * ncell[0] + cx
                for k in range(cell_start[c], cell_start[c + 1]):
                    j = order[k]
                    if j == i:
                        continue
                    r2 = 0.0
                    for a in range(dim):
                        d = x[i, a] - x[j, a]
                        r2 += d * d
                    if r2 < rad2:
                        if write_at >= 0:
                            out[write_at + count] = j
                            far = j < n_real and r2 >= (SUPPORT * h[j]) ** 2
                            cross[write_at + count] = 1 if far else 0
                        count += 1
    return count


@njit(cache=True, parallel=True)
def find_neighbors(x, h, n_real, n_all, dim):
    """CSR neighbour lists (start, idx) of the n_real real particles among n_all particles.

    Each particle gathers the particles inside its own support 2 h_i on a grid of cells sized
    by the median h (so that a few large-h particles do not make every search visit far too
    many candidates); the pair set within 2 max(h_i, h_j) is then the union of i's gather and
    of the j whose gather holds i (flagged during the gather, added in a serial pass so that
    the lists are deterministic whatever the thread count).
    """
    cell_size = SUPPORT * np.median(h[:n_all])
    lo, ncell, cell_size = _grid(x, n_all, dim, cell_size)
    cell_start, order = _bin(x, n_all, dim, lo, ncell, cell_size)
    dummy = np.empty(0, dtype=np.int64)
    no_flags = np.empty(0, dtype=np.uint8)
    g_count = np.zeros(n_all, dtype=np.int64)
    for i in prange(n_all):
        g_count[i] = _gather(
            i, x, h, dim, lo, ncell, cell_size, cell_start, order, dummy, no_flags, -1, n_real
        )
    g_start = np.zeros(n_all + 1, dtype=np.int64)
    g_start[1:] = np.cumsum(g_count)
    g_idx = np.empty(g_start[n_all], dtype=np.int64)
    cross = np.empty(g_start[n_all], dtype=np.uint8)
    for i in prange(n_all):
        _gather(
            i, x, h, dim, lo, ncell, cell_size, cell_start, order, g_idx, cross, g_start[i], n_real
        )
    # pairs that only j's support covers: j is in i's gather (flagged) but i is not in j's
    extra = np.zeros(n_real, dtype=np.int64)
    for k in range(g_start[n_all]):
        if cross[k]:
            extra[g_idx[k]] += 1
    start = np.zeros(n_real + 1, dtype=np.int64)
    start[1:] = np.cumsum(g_count[:n_real] + extra)
    idx = np.empty(start[n_real], dtype=np.int64)
    fill = np.empty(n_real, dtype=np.int64)
    for i in prange(n_real):
        n_own = g_count[i]
        idx[start[i] : start[i] + n_own] = g_idx[g_start[i] : g_start[i] + n_own]
        fill[i] = start[i] + n_own
    for i in range(n_all):
        for k in range(g_start[i], g_start[i + 1]):
            if cross[k]:
                j = g_idx[k]
                idx[fill[j]] = i
                fill[j] += 1
    return start, idx


@njit(cache=True)
def find_neighbors_brute(x, h, n_real, n_all, dim):
    """O(N^2) twin of find_neighbors, for tests; neighbours of each i in increasing j."""
    counts = np.zeros(n_real, dtype=np.int64)
    lists = np.empty(n_real * n_all, dtype=np.int64)
    for i in range(n_real):
        for j in range(n_all):
            if j == i:
                continue
            r2 = 0.0
            for a in range(dim):
                d = x[i, a] - x[j, a]
                r2 += d * d
            rad = SUPPORT * max(h[i], h[j])
            if r2 < rad * rad:
                lists[i * n_all + counts[i]] = j
                counts[i] += 1
    start = np.zeros(n_real + 1, dtype=np.int64)
    start[1:] = np.cumsum(counts)
    idx = np.empty(start[n_real], dtype=np.int64)
    for i in range(n_real):
        idx[start[i] : start[i + 1]] = lists[i * n_all : i * n_all + counts[i]]
    return start, idx
