"""The shared pair terms (fvsph_cli/methods/pairs.py): fvsph's grad-h factor where the area sums
are too sparse for it."""

import numpy as np
import pytest

from fvsph_cli.case import loads_case
from fvsph_cli.case.errors import CaseError
from fvsph_cli.methods.pairs import continuity_pass
from fvsph_cli.methods.rings import RING_F_MAX
from fvsph_cli.solver.evaluate import Evaluator
from tests.methods.test_rings import GAS_RZ


def _f_of_two(f_sparse: float, far: float) -> np.ndarray:
    """f of two particles in the area form (unit density, areas as masses): a small one and,
    `far` of its h away, one with six times its area and three times its h, as a copper ring
    beside a product ring in the lined target run (docs/lined-charge.md)."""
    x = np.array([[0.01, 0.0, 0.0], [0.01 + far * 1e-3, 0.0, 0.0]])
    v = np.zeros((2, 3))
    unit = np.ones(2)
    h = np.array([1e-3, 3e-3])
    area = np.array([1e-6, 6e-6])
    start, idx = np.array([0, 1, 2]), np.array([1, 0])
    d0, divv, f, g_own = np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(2)
    continuity_pass(True, 2, 2, x, v, unit, h, area, start, idx, d0, divv, f, g_own,
                    RING_F_MAX, f_sparse, False, 1.0 / h, 1.0 / h**3, np.zeros(2),
                    np.zeros(2))  # fmt: skip
    return f


def test_a_sum_too_sparse_for_f_takes_the_fallback():
    """Half an h from a ring of six times its area, the small ring's h-derivative of its area
    sum passes the pole (f would be negative): f is the fallback, 2 ('bound') or 1 ('one').
    Two h apart, out of each other's support of the small h, f is the formula's, the same."""
    near_bound, near_one = _f_of_two(RING_F_MAX, 0.5), _f_of_two(1.0, 0.5)
    assert near_bound[0] == RING_F_MAX
    assert near_one[0] == 1.0
    assert near_bound[1] == near_one[1]  # the large ring's own sum is not too sparse
    assert 0.0 < near_one[1] < RING_F_MAX
    far_bound, far_one = _f_of_two(RING_F_MAX, 2.5), _f_of_two(1.0, 2.5)
    np.testing.assert_array_equal(far_bound, far_one)
    assert 0.0 < far_one[0] < RING_F_MAX


@pytest.mark.parametrize(("value", "expected"), [("bound", RING_F_MAX), ("one", 1.0)])
def test_the_case_key_sets_the_fallback(value, expected):
    case = loads_case(GAS_RZ, [f'solver.fvsph.sparse_f="{value}"'])
    assert Evaluator(case).f_sparse == expected


def test_an_unknown_fallback_is_refused():
    with pytest.raises(CaseError, match="sparse_f"):
        loads_case(GAS_RZ, ['solver.fvsph.sparse_f="zero"'])


@pytest.mark.parametrize(("value", "bounded"), [("bound", False), ("one", True)])
def test_the_mass_form_is_bounded_only_with_one(value, bounded):
    """In the Cartesian mass form (the r-z gas case made planar) f had no bound, and still has
    none by default; 'one' bounds it as the area form, with f = 1 past the bound."""
    case = loads_case(GAS_RZ, ['domain.geometry="cartesian"', f'solver.fvsph.sparse_f="{value}"'])
    evaluator = Evaluator(case)
    assert not evaluator.area_form
    arrays = {"rho": np.ones(4), "m": np.ones(4)}
    evaluator._continuity_weights(arrays)
    assert ("f_max" in arrays) == bounded
    if bounded:
        assert (arrays["f_max"], arrays["f_sparse"]) == (RING_F_MAX, 1.0)


@pytest.mark.slow
def test_the_3d_lined_quarter_runs_past_the_pole_with_one(run_case_file):
    """The reduced fvsph 3D quarter (5 mm, the liner at 2 mm) in the mass form failed at
    24.5 us beside the liner (non-positive density; docs/lined-charge.md); with f = 1 past the
    bound it runs to 30 us and conserves energy. About 2 minutes on one core."""
    reduced = ["bodies.0.spacing=5e-3", "bodies.1.spacing=2e-3", 'solver.method="fvsph"',
               "solver.t_end=3e-5", "output.every=1e-5"]  # fmt: skip
    _, bound = run_case_file("lined_charge_3d_quarter.toml", reduced, tag="bound")
    assert bound["status"] == "failed"
    assert 20e-6 < bound["t_final"] < 3e-5
    _, one = run_case_file("lined_charge_3d_quarter.toml",
                           reduced + ['solver.fvsph.sparse_f="one"'], tag="one")  # fmt: skip
    assert one["status"] == "done"
    assert abs(one["energy"]["relative_error"]) < 1e-4
