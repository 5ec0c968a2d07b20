"""The in-place leapfrog equals its textbook form bit for bit; the health check names the
first failure and its particles."""

import numpy as np
import pytest

from fvsph_cli.solver.integrate import first_bad, kick, kick_drift


def test_in_place_leapfrog_equals_the_array_formulas_bit_for_bit():
    rng = np.random.default_rng(2)
    n, dt, half = 257, 3.7e-8, 0.5 * 3.7e-8
    x, v, acc = (rng.normal(size=(n, 3)) for _ in range(3))
    rho, drho, u, du, h, dh = (rng.random(n) for _ in range(6))
    v_half_want = v + half * acc
    x_want = x + dt * v_half_want
    scal_want = [q + half * r for q, r in ((rho, drho), (u, du), (h, dh))]
    pred_want = [s + half * r for s, r in zip(scal_want, (drho, du, dh), strict=True)]
    xs, vs, rs, us, hs = x.copy(), v.copy(), rho.copy(), u.copy(), h.copy()
    v_half, scal_half = np.empty((n, 3)), np.empty((3, n))
    kick_drift(dt, xs, vs, acc, rs, drho, us, du, hs, dh, v_half, scal_half)
    assert np.array_equal(xs, x_want) and np.array_equal(vs, v_half_want + half * acc)
    for got, want in zip((rs, us, hs), pred_want, strict=True):
        assert np.array_equal(got, want)
    acc2, drho2, du2, dh2 = rng.normal(size=(n, 3)), *(rng.random(n) for _ in range(3))
    kick(dt, vs, acc2, rs, drho2, us, du2, hs, dh2, v_half, scal_half)
    assert np.array_equal(vs, v_half_want + half * acc2)
    for got, s, r in zip((rs, us, hs), scal_want, (drho2, du2, dh2), strict=True):
        assert np.array_equal(got, s + half * r)


class _State:
    def __init__(self, n=10):
        self.x, self.v = np.zeros((n, 3)), np.zeros((n, 3))
        self.rho, self.u, self.h = np.ones(n), np.ones(n), np.ones(n)
        self.h_initial, self.ids = np.ones(n), np.arange(100, 100 + n)


@pytest.mark.parametrize(
    ("field", "row", "value", "reason"),
    [
        ("v", 3, np.nan, "non-finite v"),
        ("x", 2, np.inf, "non-finite x"),
        ("rho", 4, -1.0, "non-positive rho"),
        ("h", 5, 0.0, "non-positive h"),
        ("h", 6, 1e-4, "h collapsed below 0.001 of its initial value"),
    ],
)
def test_health_check_names_the_failure_and_its_particles(field, row, value, reason):
    state = _State()
    assert first_bad(state, 1e-3) is None
    arr = getattr(state, field)
    if arr.ndim == 2:
        arr[row, 1] = value
    else:
        arr[row] = value
    got_reason, ids = first_bad(state, 1e-3)
    assert got_reason == reason and list(ids) == [100 + row]


def test_non_finite_values_are_reported_before_non_positive_ones():
    state = _State()
    state.rho[1] = -1.0
    state.u[7] = np.nan
    assert first_bad(state, 1e-3)[0] == "non-finite u"
