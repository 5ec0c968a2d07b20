from pathlib import Path

import numpy as np
import pytest
from neighbor_reference import find_neighbors_brute, sorted_tree

from fvsph_cli.case import load_case
from fvsph_cli.geometry.domain import Geometry
from fvsph_cli.neighbors import (
    gather_pairs,
    ghost_indices,
    number_ghosts,
    pack_rows,
)
from fvsph_cli.solver.evaluate import Evaluator
from fvsph_cli.solver.ghosts import reflection_signs
from fvsph_cli.solver.state import build_state

CASES = Path(__file__).resolve().parents[2] / "cases"


def _images(axes, dim):
    return Geometry(dim, tuple("xyz"[a] for a in axes))


def _tree_pairs(x, h, axes, dim, geometry=None):
    """The solver's pipeline on bare arrays: sort, tree, pairs with images, ghosts, CSR."""
    geometry = geometry or _images(axes, dim)  # the planes of `axes` through the origin
    normals, offsets = geometry.planes
    rot, shift, ok = geometry.images()
    n = x.shape[0]
    perm, xs, hs, leaves, lo, hi, hmax = sorted_tree(x, h, dim)
    n_images = ok.shape[0]
    cap = n * n_images
    scratch, counts = np.empty((n, cap), np.int32), np.empty(n, np.int64)
    gather_pairs(xs, hs, n, leaves, lo, hi, hmax, normals, offsets, rot, shift, ok, cap, scratch,
                 counts)  # fmt: skip
    m = (n_images - 1) * n
    ghost_id, src, refl = np.empty(m, np.int64), np.empty(m, np.int64), np.empty(m, np.int64)
    start, idx = np.zeros(n + 1, np.int64), np.empty(int(counts.sum()), np.int32)
    pack_rows(0, n, scratch, counts, start, idx)
    n_ghost = number_ghosts(n, n_images, start, idx, ghost_id, src, refl)
    ghost_indices(n, start, idx, ghost_id)
    return perm, start, idx, src[:n_ghost], refl[:n_ghost]


def _as_images(perm, start, idx, src, refl):
    """Every list as the set of (reflection, original source) in the caller's indexing."""
    n = perm.shape[0]
    lists = {}
    for i in range(n):
        row = idx[start[i] : start[i + 1]]
        assert np.all(np.diff(row) > 0)  # sorted by extended index, no duplicates
        lists[int(perm[i])] = {
            (0, int(perm[j])) if j < n else (int(refl[j - n]), int(perm[src[j - n]])) for j in row
        }
    return lists


def test_ghosts_of_two_planes_fill_the_corner():
    x = np.array([[0.1, 0.15, 0.0], [0.1, 5.0, 0.0], [3.0, 3.0, 0.0]])
    h = np.full(3, 0.2)
    perm, start, idx, src, refl = _tree_pairs(x, h, np.array([0, 1]), 2)
    # particle 0 is within 2h = 0.4 of both planes: images across x (t=1), y (t=2) and the
    # corner (t=3); particle 1 is near x = 0 only, particle 2 near neither
    images = sorted((int(t), int(perm[s])) for s, t in zip(src, refl, strict=True))
    assert images == [(1, 0), (1, 1), (2, 0), (3, 0)]
    assert [reflection_signs(t, np.array([0, 1]))[:2] for t, _ in images] == [
        (-1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)
    ]  # fmt: skip


@pytest.mark.parametrize(("dim", "planes"), [(1, "x"), (2, "xy"), (3, "xz"), (3, "xyz")])
def test_mirror_images_match_brute_force_over_explicit_mirror_particles(dim, planes):
    rng = np.random.default_rng(11 * dim + len(planes))
    n = 700
    x = np.zeros((n, 3))
    x[:, :dim] = rng.random((n, dim))
    h = n ** (-1.0 / dim) * (0.8 + 2.5 * rng.random(n) ** 4)
    axes = np.array(["xyz".index(a) for a in planes], np.int64)
    got = _as_images(*_tree_pairs(x, h, axes, dim))
    # brute force: all 2^k images of all particles appended as ordinary particles
    images = [(t, s) for t in range(1 << axes.shape[0]) for s in range(n)]
    x_all = np.array([np.array(reflection_signs(t, axes)) * x[s] for t, s in images])
    h_all = np.array([h[s] for _, s in images])
    start, idx = find_neighbors_brute(x_all, h_all, n, x_all.shape[0], dim)
    want = {i: {images[j] for j in idx[start[i] : start[i + 1]]} for i in range(n)}
    assert got == want
    # not vacuous: every reflection, corners included, supplies some neighbour
    assert {t for row in got.values() for t, _ in row} == set(range(1 << axes.shape[0]))


def test_extended_arrays_reflect_position_and_normal_velocity():
    case = load_case(CASES / "tnt_slab_1d.toml", ['domain.symmetry=["x"]'])
    state = build_state(case)
    state.v[:, 0] = np.linspace(-100.0, 100.0, state.n)
    ev = Evaluator(case)
    arrays, _, perm = ev.extended(state)
    src = perm[arrays["ghost_src"]]  # ghost sources in state order
    assert src.shape[0] > 0
    assert np.all(arrays["ghost_refl"] == 1)
    g = slice(state.n, None)
    assert np.array_equal(arrays["x"][: state.n], state.x[perm])
    assert np.allclose(arrays["x"][g, 0], -state.x[src, 0])
    assert np.allclose(arrays["v"][g, 0], -state.v[src, 0])
    assert np.allclose(arrays["rho"][g], state.rho[src])
    assert np.all(state.x[src, 0] < 2.0 * state.h.max())


S = 0.5**0.5
# a corner (symmetry x = 0 and a plate at y = 1) and an oblique wall x + y = 0 through the
# origin's corner of the unit square: images across x, the plate, both (the corner) and the
# oblique wall alone; the oblique wall is not orthogonal to the others, so no image pairs it
PLATE = ((0.0, 1.0, 0.0), (0.0, -1.0, 0.0))
OBLIQUE = ((0.0, 0.0, 0.0), (S, S, 0.0))
WALLED = Geometry(2, ("x",), walls=(PLATE, OBLIQUE))


def test_images_are_reflections_across_orthogonal_planes_only():
    rot, shift, ok = WALLED.images()
    assert ok.tolist() == [1, 1, 1, 1, 1, 0, 0, 0]
    for t in np.flatnonzero(ok):
        assert np.allclose(rot[t] @ rot[t], np.eye(3)) and np.allclose(rot[t] @ shift[t], -shift[t])
    on_plate, on_oblique = np.array([0.3, 1.0, 0.0]), np.array([0.2, -0.2, 0.0])
    assert np.allclose(rot[2] @ on_plate + shift[2], on_plate)
    assert np.allclose(rot[4] @ on_oblique + shift[4], on_oblique)
    assert np.allclose(rot[3] @ [0.2, 0.9, 0.0] + shift[3], [-0.2, 1.1, 0.0])  # the corner
    assert np.allclose(rot[4] @ [0.3, 0.1, 0.0] + shift[4], [-0.1, -0.3, 0.0])


def test_wall_images_match_brute_force_over_explicit_mirror_particles():
    rng = np.random.default_rng(5)
    n = 600
    x = np.zeros((n, 3))
    x[:, :2] = rng.random((n, 2))
    h = n ** (-0.5) * (0.8 + 2.5 * rng.random(n) ** 4)
    got = _as_images(*_tree_pairs(x, h, None, 2, WALLED))
    rot, shift, ok = WALLED.images()
    images = [(t, s) for t in np.flatnonzero(ok) for s in range(n)]
    x_all = np.array([rot[t] @ x[s] + shift[t] for t, s in images])
    h_all = np.array([h[s] for _, s in images])
    start, idx = find_neighbors_brute(x_all, h_all, n, x_all.shape[0], 2)
    want = {i: {images[j] for j in idx[start[i] : start[i + 1]]} for i in range(n)}
    assert got == want
    assert {t for row in got.values() for t, _ in row} == {0, 1, 2, 3, 4}


def test_wall_ghosts_reflect_position_and_normal_velocity():
    wall = "walls=[{point = [0.1], normal = [-1.0]}]"
    case = load_case(CASES / "tnt_slab_1d.toml", [wall])
    state = build_state(case)
    state.v[:, 0] = np.linspace(-100.0, 100.0, state.n)
    arrays, _, perm = Evaluator(case).extended(state)
    src = perm[arrays["ghost_src"]]
    g = slice(state.n, None)
    assert src.shape[0] > 0 and np.all(state.x[src, 0] > 0.1 - 2.0 * state.h.max())
    assert np.allclose(arrays["x"][g, 0], 0.2 - state.x[src, 0], rtol=0, atol=1e-15)
    assert np.array_equal(arrays["v"][g, 0], -state.v[src, 0])
    assert np.array_equal(arrays["rho"][g], state.rho[src])
