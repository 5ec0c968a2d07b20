import numpy as np
import pytest
from neighbor_reference import find_neighbors, find_neighbors_brute, sorted_tree


def _same(a, b, n_real):
    (s1, i1), (s2, i2) = a, b
    assert np.array_equal(s1, s2)
    for k in range(n_real):
        assert np.array_equal(np.sort(i1[s1[k] : s1[k + 1]]), i2[s2[k] : s2[k + 1]])


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_tree_search_matches_brute_force_with_varying_h(dim):
    rng = np.random.default_rng(dim)
    n_all, n_real = 1500, 1200  # the last 300 play the role of ghosts (searched, not searching)
    x = np.zeros((n_all, 3))
    x[:, :dim] = rng.random((n_all, dim))
    spacing = n_all ** (-1.0 / dim)
    h = spacing * (0.8 + 3.0 * rng.random(n_all) ** 4)  # a few particles with several-fold h
    got = find_neighbors(x, h, n_real, n_all, dim)
    want = find_neighbors_brute(x, h, n_real, n_all, dim)
    _same(got, want, n_real)
    assert got[1].shape[0] > 3 * n_real  # the test is not vacuous


def test_far_spread_particles_still_match():
    # products expanding into vacuum spread particles far apart, with very different h
    rng = np.random.default_rng(7)
    x = np.zeros((400, 3))
    x[:300, 0] = rng.random(300) * 0.1
    x[300:, 0] = -rng.random(100) * 50.0
    h = np.full(400, 0.0015)
    h[300:] = 0.5
    _same(find_neighbors(x, h, 400, 400, 1), find_neighbors_brute(x, h, 400, 400, 1), 400)


def test_pairs_use_the_larger_h():
    x = np.zeros((2, 3))
    x[1, 0] = 1.5
    h = np.array([1.0, 0.5])  # 1.5 < 2 max(h) = 2 but > 2 * 0.5
    start, idx = find_neighbors(x, h, 2, 2, 1)
    assert list(idx) == [1, 0]


# (dimension, particles, symmetry planes, walls): one leaf, a part-filled group, many
# groups, two symmetry planes (four images), a tilted wall (an image whose box is not the
# box's mirror) with a symmetry plane normal to it; none (the search without images' code)
LAYOUTS = [
    (3, 1500, (), ()),
    (3, 5, ("x",), ()),
    (2, 37, ("x", "y"), ()),
    (3, 3001, ("x", "y"), ()),
    (2, 2000, ("x",), (((0.0, -0.3, 0.0), (0.0, 0.6, 0.8)),)),
    (3, 1999, ("x",), (((0.0, 0.0, -0.2), (0.0, 0.6, 0.8)),)),
]


@pytest.mark.parametrize(("dim", "n", "symmetry", "walls"), LAYOUTS)
def test_walk_per_group_gives_the_lists_of_the_walk_per_particle(monkeypatch, dim, n, symmetry,
                                                                 walls):  # fmt: skip
    """The search with one tree walk per group of particles (and per image a group is near)
    finds every list of the walk per particle, in the same order: the results are bit for
    bit those of the older search. h spread 30-fold; with a candidate buffer of 3 leaves as
    well, which every group fills and tests in the middle of its walk."""
    from fvsph_cli.geometry.domain import Geometry
    from fvsph_cli.neighbors import gather_pairs, gather_pairs_per_particle

    rng = np.random.default_rng(n)
    x = np.zeros((n, 3))
    x[:, :dim] = rng.random((n, dim))
    if walls:  # keep every particle on the material side of the wall
        point, normal = (np.array(v) for v in walls[0])
        side = (x - point) @ normal
        x[side < 0] -= 2.0 * np.outer(side[side < 0], normal)
        x[:, dim:] = 0.0
        x = x[(x - point) @ normal >= 0]
        n = x.shape[0]
    spacing = n ** (-1.0 / dim)
    h = spacing * (0.6 + 30.0 * rng.random(n) ** 8)
    geometry = Geometry(dim, symmetry, walls=walls)
    normals, offsets = geometry.planes
    rot, shift, ok = geometry.images()
    _, xs, hs, leaves, lo, hi, hmax = sorted_tree(x, h, dim)
    cap = n * ok.shape[0]
    got, got_counts = np.zeros((n, cap), np.int32), np.zeros(n, np.int64)
    want, want_counts = np.zeros((n, cap), np.int32), np.zeros(n, np.int64)
    args = (xs, hs, n, leaves, lo, hi, hmax, normals, offsets, rot, shift, ok, cap)
    worst = gather_pairs_per_particle(*args, want, want_counts)
    assert ok.shape[0] == 1 or np.any(want >= n)  # images found: the test is not vacuous
    for leaf_room in (512, 3):
        got[:], got_counts[:] = -1, 0
        assert gather_pairs(*args, got, got_counts, leaf_room) == worst
        assert np.array_equal(got_counts, want_counts)
        for i in range(n):
            assert np.array_equal(got[i, : got_counts[i]], want[i, : want_counts[i]]), i
    _assert_upper_lists_make_the_whole(monkeypatch, args, n, want, want_counts)
    if ok.shape[0] == 1:  # no mirrors: the specialisation without the images' code too
        got[:], got_counts[:] = -1, 0
        gather_pairs(xs, hs, n, leaves, lo, hi, hmax, None, *args[8:], got, got_counts)
        assert np.array_equal(got_counts, want_counts)
        for i in range(n):
            assert np.array_equal(got[i, : got_counts[i]], want[i, : want_counts[i]]), i


def _assert_upper_lists_make_the_whole(monkeypatch, args, n, want, want_counts):
    """The search for j > i only (each pair of reals tested once), made whole by
    `lower_counts` and `full_rows`, gives the lists `want`, pair for pair and in order: the
    serial and the parallel code (`jit.py`), with a candidate buffer of 3 leaves too."""
    from fvsph_cli import threads
    from fvsph_cli.neighbors import full_rows, gather_pairs, lower_counts

    for twin, running in (("serial", 1), ("parallel", 2)):
        monkeypatch.setattr(threads, "_running", running)
        for leaf_room in (512, 3):
            half, half_counts = np.full_like(want, -1), np.zeros(n, np.int64)
            getattr(gather_pairs, twin)(*args, half, half_counts, leaf_room, 0, -1, True)
            assert half_counts.sum() < want_counts.sum()  # not the whole lists already
            half_start = np.concatenate([[0], np.cumsum(half_counts)])
            half_idx = np.concatenate([half[i, : half_counts[i]] for i in range(n)])
            for n_blocks in (1, 3):  # the threads' blocks of the transposition: any number
                lower, blocks = np.zeros(n, np.int64), np.zeros((n_blocks, n), np.int64)
                lower_counts(n, half_start, half_idx.astype(np.int32), blocks, lower)
                start = np.zeros(n + 1, np.int64)
                idx = np.full(int(want_counts.sum()), -1, np.int32)
                whole = lower + half_counts
                full_rows(n, half_start, half_idx.astype(np.int32), lower, whole, blocks, start,
                          idx)  # fmt: skip
                assert np.array_equal(np.diff(start), want_counts)
                for i in range(n):
                    row = idx[start[i] : start[i + 1]]
                    assert np.array_equal(row, want[i, : want_counts[i]]), (twin, i)


def test_walk_per_group_counts_past_a_full_scratch():
    """A list longer than the scratch's room is counted on (the caller enlarges it): the
    first `cap` entries are the list's first ones."""
    from fvsph_cli.neighbors import gather_pairs, gather_pairs_per_particle

    rng = np.random.default_rng(3)
    n = 500
    x = rng.random((n, 3))
    h = np.full(n, 0.15)
    _, xs, hs, leaves, lo, hi, hmax = sorted_tree(x, h, 3)
    none = (np.zeros((0, 3)), np.zeros(0), np.zeros((1, 3, 3)), np.zeros((1, 3)))
    ok = np.ones(1, np.int64)
    full, counts = np.zeros((n, n), np.int32), np.zeros(n, np.int64)
    gather_pairs_per_particle(xs, hs, n, leaves, lo, hi, hmax, *none, ok, n, full, counts)
    cap = 10
    short, short_counts = np.zeros((n, cap), np.int32), np.zeros(n, np.int64)
    worst = gather_pairs(xs, hs, n, leaves, lo, hi, hmax, *none, ok, cap, short, short_counts)
    assert worst == counts.max() > cap
    assert np.array_equal(short_counts, counts)
    assert np.array_equal(short, full[:, :cap])


# (particles, layout): random on [0, 1); in clumps with coincident positions and equal keys
# (a 1D Morton cell holds several particles, in input order); spread far apart with h 300
# times larger on the far ones (products expanding into vacuum)
LINES = [(1, "random"), (9, "random"), (1000, "random"), (600, "clumps"), (400, "spread")]


def _line(n, layout):
    rng = np.random.default_rng(n)
    x = np.zeros((n, 3))
    h = (0.6 + 30.0 * rng.random(n) ** 8) / n
    if layout == "random":
        x[:, 0] = rng.random(n)
    elif layout == "clumps":  # 60 positions, each 10 times, some 1e-13 apart (one cell)
        x[:, 0] = np.repeat(rng.random(60), 10) + 1e-13 * rng.integers(0, 2, n)
        rng.shuffle(x[:, 0])
        h = np.full(n, 0.01)
    else:
        x[:300, 0] = rng.random(300) * 0.1
        x[300:, 0] = -rng.random(n - 300) * 50.0
        h = np.where(np.arange(n) < 300, 0.0015, 0.5)
    return x, h


@pytest.mark.parametrize(("n", "layout"), LINES)
def test_line_sweep_gives_the_tree_walks_lists(monkeypatch, n, layout):
    """`gather_pairs_line` (1D without mirrors) finds what the tree's walk finds, in the same
    order, whole and upper lists, by chunks, and counting on past a small scratch: the
    serial and the parallel code."""
    from fvsph_cli import threads
    from fvsph_cli.neighbors import gather_pairs, gather_pairs_line

    x, h = _line(n, layout)
    _, xs, hs, leaves, lo, hi, hmax = sorted_tree(x, h, 1)
    ok = np.ones(1, np.int64)
    none = (None, np.zeros(0), np.zeros((1, 3, 3)), np.zeros((1, 3)), ok)
    for upper in (False, True):
        want, want_counts = np.full((n, n), -1, np.int32), np.zeros(n, np.int64)
        worst = gather_pairs(xs, hs, n, leaves, lo, hi, hmax, *none, n, want, want_counts, 512,
                             0, -1, upper)  # fmt: skip
        assert n < 9 or want_counts.sum() > 2 * n  # not vacuous
        for twin, running in (("serial", 1), ("parallel", 2)):
            monkeypatch.setattr(threads, "_running", running)
            for cap, chunk in ((n, n), (3, 7)):
                got, got_counts = np.full((n, cap), -1, np.int32), np.zeros(n, np.int64)
                search = getattr(gather_pairs_line, twin)
                longest = 0
                for first in range(0, n, chunk):
                    last = min(first + chunk, n)
                    rows = got[first:last]
                    longest = max(longest, search(xs, hs, n, cap, rows, got_counts, first, last,
                                                  upper))  # fmt: skip
                assert longest == worst
                assert np.array_equal(got_counts, want_counts), (twin, cap, upper)
                for i in range(n):
                    kept = min(cap, want_counts[i])
                    assert np.array_equal(got[i, :kept], want[i, :kept]), (twin, cap, upper, i)
