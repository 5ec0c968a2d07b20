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
