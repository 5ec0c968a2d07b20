"""Reference neighbour searches for the tests: the solver's tree queried particle by particle
in the caller's indexing, and its O(N^2) brute-force twin."""

import numpy as np
from numba import njit

from fvsph_cli.kernels import SUPPORT
from fvsph_cli.neighbors import (
    RADIX_BUCKETS,
    _query,
    build_tree,
    morton_keys,
    radix_argsort,
    tree_leaves,
)


def sorted_tree(x, h, dim):
    """The solver's Morton sort and tree of the given particles: (perm, sorted x, sorted h,
    leaf count, node boxes lo and hi, node largest h)."""
    n = x.shape[0]
    keys, perm = np.empty(n, np.int64), np.empty(n, np.int64)
    morton_keys(x, n, dim, keys)
    radix_argsort(keys, n, perm, np.empty(n, np.int64), np.empty(RADIX_BUCKETS + 1, np.int64))
    xs, hs = x[perm].copy(), h[perm].copy()
    leaves = tree_leaves(n)
    lo, hi, hmax = np.empty((2 * leaves, 3)), np.empty((2 * leaves, 3)), np.empty(2 * leaves)
    build_tree(xs, hs, n, leaves, lo, hi, hmax)
    return perm, xs, hs, leaves, lo, hi, hmax


def find_neighbors(x, h, n_real, n_all, dim):
    """CSR neighbour lists (start, idx) of the first n_real of n_all given particles (the rest
    are searched, not searching), in the given indexing. The solver uses the sorted,
    workspace-based path in `solver.evaluate`."""
    n_all = int(n_all)
    perm, xs, hs, leaves, lo, hi, hmax = sorted_tree(x[:n_all], h[:n_all], dim)
    rank = np.empty(n_all, np.int64)
    rank[perm] = np.arange(n_all)
    queries = rank[:n_real]
    return _lists_for(xs, hs, n_all, leaves, lo, hi, hmax, queries, perm)


@njit(cache=True)
def _lists_for(xs, hs, n, n_leaves, lo, hi, hmax, queries, perm):
    nq = queries.shape[0]
    counts = np.zeros(nq, np.int64)
    buf = np.empty(n, np.int64)
    lists = []
    for q in range(nq):
        i = queries[q]
        c = _query(xs[i, 0], xs[i, 1], xs[i, 2], hs[i], i, 0, xs, hs, n, n_leaves, lo, hi,
                   hmax, buf, 0, n)  # fmt: skip
        counts[q] = c
        lists.append(np.sort(perm[buf[:c]]))
    start = np.zeros(nq + 1, np.int64)
    start[1:] = np.cumsum(counts)
    idx = np.empty(start[nq], np.int64)
    for q in range(nq):
        idx[start[q] : start[q + 1]] = lists[q]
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
