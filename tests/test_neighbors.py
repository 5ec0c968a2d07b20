import numpy as np
import pytest
from neighbor_reference import find_neighbors, find_neighbors_brute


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
