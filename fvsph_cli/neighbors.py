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
def _scan(i, x, h, dim, lo, ncell, cell_size, cell_start, order, out, write_at):
    """Count (out is None-like: write_at < 0) or store the neighbours of i; returns the count."""
    ci = np.zeros(3, dtype=np.int64)
    for a in range(dim):
        ci[a] = _cell_coord(x, i, a, lo, cell_size, ncell)
    reach = np.zeros(3, dtype=np.int64)
    for a in range(dim):
        reach[a] = 1
    count = 0
    for dz in range(-reach[2], reach[2] + 1):
        cz = ci[2] + dz
        if cz < 0 or cz >= ncell[2]:
            continue
        for dy in range(-reach[1], reach[1] + 1):
            cy = ci[1] + dy
            if cy < 0 or cy >= ncell[1]:
                continue
            for dx in range(-reach[0], reach[0] + 1):
                cx = ci[0] + dx
                if cx < 0 or cx >= ncell[0]:
                    continue
                c = (cz * ncell[1] + cy) * ncell[0] + cx
                for k in range(cell_start[c], cell_start[c + 1]):
                    j = order[k]
                    if j == i:
                        continue
                    r2 = 0.0
                    for a in range(dim):
                        d = x[i, a] - x[j, a]
                        r2 += d * d
                    rad = SUPPORT * max(h[i], h[j])
                    if r2 < rad * rad:
                        if write_at >= 0:
                            out[write_at + count] = j
                        count += 1
    return count


@njit(cache=True, parallel=True)
def find_neighbors(x, h, n_real, n_all, dim):
    """CSR neighbour lists (start, idx) of the n_real real particles among n_all particles."""
    h_max = h[:n_all].max()
    lo, ncell, cell_size = _grid(x, n_all, dim, SUPPORT * h_max)
    cell_start, order = _bin(x, n_all, dim, lo, ncell, cell_size)
    counts = np.zeros(n_real, dtype=np.int64)
    dummy = np.empty(0, dtype=np.int64)
    for i in prange(n_real):
        counts[i] = _scan(i, x, h, dim, lo, ncell, cell_size, cell_start, order, dummy, -1)
    start = np.zeros(n_real + 1, dtype=np.int64)
    start[1:] = np.cumsum(counts)
    idx = np.empty(start[n_real], dtype=np.int64)
    for i in prange(n_real):
        _scan(i, x, h, dim, lo, ncell, cell_size, cell_start, order, idx, start[i])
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
