"""The evaluation pipeline: results independent of the thread count, state order kept, and no
buffer allocated once the run is warm."""

from pathlib import Path

import numba
import numpy as np
import pytest

from fvsph_cli.case import load_case
from fvsph_cli.solver.evaluate import Evaluator
from fvsph_cli.solver.integrate import leapfrog_step
from fvsph_cli.solver.run import next_dt
from fvsph_cli.solver.state import build_state

CASES = Path(__file__).resolve().parents[2] / "cases"
RATES = ("acc", "drho", "du", "dh", "f", "mu_max")


def _sedov_octant():
    """The Sedov octant, coarse: three mirror planes, so edges and the corner have ghosts."""
    case = load_case(CASES / "sedov_3d.toml", ["bodies.0.spacing=0.05"])
    state = build_state(case)
    rng = np.random.default_rng(5)
    state.v[:] = rng.normal(0.0, 0.1, state.v.shape)  # every pair term non-zero
    return case, state


def _evaluated(ev: Evaluator, s):
    """Evaluate s: (its neighbour lists' start and idx, its rates), copied."""
    ev(s)
    start = ev.ws.get("nb_start", s.n + 1, np.int64).copy()
    idx = ev.ws.get("nb_idx", int(start[-1]), np.int32).copy()
    return start, idx, {k: getattr(s, k).copy() for k in RATES}


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs 2 threads")
def test_rates_are_bit_identical_on_one_and_two_threads():
    case, state = _sedov_octant()
    got = {}
    before = numba.get_num_threads()
    try:
        for threads in (1, 2):
            numba.set_num_threads(threads)
            s = build_state(case)
            s.v[:] = state.v
            Evaluator(case)(s)
            got[threads] = {k: getattr(s, k).copy() for k in RATES}
    finally:
        numba.set_num_threads(before)
    for k in RATES:
        assert np.array_equal(got[1][k], got[2][k]), k
    assert np.abs(got[1]["acc"]).max() > 0.0


def test_evaluation_keeps_the_state_order():
    case, state = _sedov_octant()
    x, ids = state.x.copy(), state.ids.copy()
    perm = np.random.default_rng(1).permutation(state.n)  # any input order: same physics
    shuffled = build_state(case)
    for name, value in vars(state).items():
        if isinstance(value, np.ndarray) and value.shape[:1] == (state.n,):
            setattr(shuffled, name, value[perm].copy())
    Evaluator(case)(state)
    Evaluator(case)(shuffled)
    assert np.array_equal(state.x, x) and np.array_equal(state.ids, ids)
    for k in RATES:
        assert np.allclose(getattr(shuffled, k), getattr(state, k)[perm], rtol=1e-12, atol=0.0)


def test_no_buffer_is_allocated_once_warm():
    case, state = _sedov_octant()
    ev = Evaluator(case)
    ev(state)
    dt, _ = next_dt(state, case)
    for _ in range(3):
        leapfrog_step(state, dt, ev)
    allocations, nbytes = ev.ws.allocations, ev.ws.nbytes
    for _ in range(10):
        leapfrog_step(state, dt, ev)
    assert ev.ws.allocations == allocations
    assert ev.ws.nbytes == nbytes


@pytest.mark.parametrize("chunk", [16, 48])
def test_search_by_chunks_gives_the_lists_of_one_pass(monkeypatch, chunk):
    """The search fills its scratch a chunk of particles at a time (SEARCH_CHUNK) and packs
    it into the CSR lists: the lists, ghosts and rates are those of one chunk for all, and
    the scratch is a chunk's rows, not n."""
    from fvsph_cli.solver import evaluate

    case, state = _sedov_octant()
    results = {}
    for size in (10**9, chunk):
        monkeypatch.setattr(evaluate, "SEARCH_CHUNK", size)
        s = build_state(case)
        s.v[:] = state.v
        ev = Evaluator(case)
        start, idx, rates = _evaluated(ev, s)
        results[size] = (start, idx, rates)
        assert ev.ws._buffers["nb_scratch"].shape[0] <= int(1.25 * min(size, s.n)) + 16
    (start1, idx1, rates1), (start2, idx2, rates2) = results.values()
    assert state.n > 10 * chunk  # many chunks
    assert np.array_equal(start1, start2) and np.array_equal(idx1, idx2)
    assert np.any(idx1 >= state.n)  # ghosts in the lists
    for k in RATES:
        assert np.array_equal(rates1[k], rates2[k]), k


def test_runaway_names_the_same_particle_whatever_the_chunk(monkeypatch):
    """A runaway h (a list past the limit) fails the evaluation naming the particle with the
    longest list, whichever chunk it is in."""
    from fvsph_cli.solver import evaluate
    from fvsph_cli.solver.failures import Failure

    case, state = _sedov_octant()
    k = state.n - 3  # late in state order; somewhere in Morton order
    state.h[k] *= 6.0
    reasons = {}
    for size in (10**9, 16):
        monkeypatch.setattr(evaluate, "SEARCH_CHUNK", size)
        ev = Evaluator(case)
        ev.neighbour_limit = 100
        monkeypatch.setattr(evaluate, "SCRATCH_BYTES", 0)
        with pytest.raises(Failure) as err:
            ev(state)
        reasons[size] = (err.value.code, str(err.value), tuple(err.value.ids))
    assert reasons[10**9] == reasons[16]
    assert reasons[16][0] == "h_runaway" and reasons[16][2] == (state.ids[k],)


def test_runaway_of_a_whole_list_whose_half_is_short(monkeypatch):
    """The search finds each pair once (j > i) and makes the lists whole: a list past the
    limit whose half is not (the longest half under the limit, the longest whole list over
    it) fails the evaluation too, naming the particle with the longest whole list; under the
    limit the room `cap` grows to 1.2 times the longest whole list, as before the halves."""
    from fvsph_cli.solver import evaluate
    from fvsph_cli.solver.failures import Failure

    case, state = _sedov_octant()
    k = state.n - 3
    state.h[k] *= 2.0
    monkeypatch.setattr(evaluate, "SCRATCH_BYTES", 0)
    ev = Evaluator(case)
    ev(state)
    whole = ev.ws.get("nb_whole_counts", state.n, np.int64).copy()
    half = ev.ws.get("nb_counts", state.n, np.int64).copy()
    assert ev.cap == int(1.2 * whole.max()) + 8
    limit = (int(half.max()) + int(whole.max())) // 2
    assert half.max() < limit < whole.max()
    ev = Evaluator(case)
    ev.neighbour_limit = limit
    with pytest.raises(Failure) as err:
        ev(state)
    perm = ev.ws.get("perm", state.n, np.int64)
    assert err.value.code == "h_runaway"
    assert tuple(err.value.ids) == (state.ids[perm[int(np.argmax(whole))]],)


def _slab():
    """The 1D slab, its velocities random: no mirrors, so the search is the line's sweep."""
    case = load_case(CASES / "tnt_slab_1d.toml", [])
    state = build_state(case)
    state.v[:, 0] = np.random.default_rng(2).normal(0.0, 100.0, state.n)
    return case, state


def test_a_line_gets_the_tree_walks_lists_and_failures(monkeypatch):
    """1D without mirrors: the sweep's whole lists (no halves, no tree) are those of the tree
    walk made whole, and so are the rates and a runaway's failure, by chunks too."""
    from fvsph_cli.solver import evaluate
    from fvsph_cli.solver.failures import Failure

    case, state = _slab()
    got = {}
    for line in (True, False):
        monkeypatch.setattr(Evaluator, "_on_a_line", lambda self, s, line=line: line)
        for size in (10**9, 16):
            monkeypatch.setattr(evaluate, "SEARCH_CHUNK", size)
            monkeypatch.setattr(evaluate, "SCRATCH_BYTES", 1 << 40)
            s = build_state(case)
            s.v[:] = state.v
            ev = Evaluator(case)
            start, idx, rates = _evaluated(ev, s)
            assert ("node_lo" in ev.ws._buffers) is not line  # the line builds no tree
            s.h[s.n // 3] *= 8.0  # a runaway: its list past the limit and the room
            ev.neighbour_limit = 20
            monkeypatch.setattr(evaluate, "SCRATCH_BYTES", 0)
            with pytest.raises(Failure) as err:
                ev(s)
            failure = (err.value.code, str(err.value), tuple(err.value.ids))
            got[line, size] = (start, idx, rates, failure)
    want = got[False, 10**9]
    assert want[3][0] == "h_runaway" and want[3][2] == (state.ids[state.n // 3],)
    assert want[0][-1] > 4 * state.n  # not vacuous
    for key, (start, idx, rates, failure) in got.items():
        assert np.array_equal(start, want[0]) and np.array_equal(idx, want[1]), key
        assert all(np.array_equal(rates[k], want[2][k]) for k in RATES), key
        assert failure == want[3], key
