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
    v_half, halves = np.empty((n, 3)), tuple(np.empty((n, 1)) for _ in range(3))

    def rows(*arrays):
        return tuple(a.reshape(n, 1) for a in arrays)

    kick_drift(dt, xs, vs, acc, v_half, rows(rs, us, hs), rows(drho, du, dh), halves)
    assert np.array_equal(xs, x_want) and np.array_equal(vs, v_half_want + half * acc)
    for got, want in zip((rs, us, hs), pred_want, strict=True):
        assert np.array_equal(got, want)
    acc2, drho2, du2, dh2 = rng.normal(size=(n, 3)), *(rng.random(n) for _ in range(3))
    kick(dt, vs, acc2, v_half, rows(rs, us, hs), rows(drho2, du2, dh2), halves)
    assert np.array_equal(vs, v_half_want + half * acc2)
    for got, s, r in zip((rs, us, hs), scal_want, (drho2, du2, dh2), strict=True):
        assert np.array_equal(got, s + half * r)


def test_a_tensor_field_is_kicked_component_by_component():
    # a field of 9 components per particle (a stress tensor) goes through the same kernels
    rng = np.random.default_rng(4)
    n, dt = 33, 1e-3
    x, v, acc = (rng.normal(size=(n, 3)) for _ in range(3))
    stress, rate = rng.normal(size=(n, 9)), rng.normal(size=(n, 9))
    want = stress + dt * rate  # two half kicks with the same rate
    half = (np.empty((n, 9)),)
    kick_drift(dt, x, v, acc, np.empty((n, 3)), (stress,), (rate,), half)
    kick(dt, v, acc, np.empty((n, 3)), (stress,), (rate,), half)
    assert np.allclose(stress, want, rtol=1e-14, atol=1e-14)


class _State:
    def __init__(self, n=10):
        self.x, self.v = np.zeros((n, 3)), np.zeros((n, 3))
        self.rho, self.u, self.h = np.ones(n), np.ones(n), np.ones(n)
        self.h_initial, self.ids = np.ones(n), np.arange(100, 100 + n)


@pytest.mark.parametrize(
    ("field", "row", "value", "reason", "code"),
    [
        ("v", 3, np.nan, "non-finite v", "non_finite"),
        ("x", 2, np.inf, "non-finite x", "non_finite"),
        ("rho", 4, -1.0, "non-positive rho", "non_positive_density"),
        ("h", 5, 0.0, "non-positive h", "non_positive_h"),
        ("h", 6, 1e-4, "h collapsed below 0.001 of its initial value", "h_collapsed"),
    ],
)
def test_health_check_names_the_failure_and_its_particles(field, row, value, reason, code):
    state = _State()
    assert first_bad(state, 1e-3) is None
    arr = getattr(state, field)
    if arr.ndim == 2:
        arr[row, 1] = value
    else:
        arr[row] = value
    failure = first_bad(state, 1e-3)
    assert failure.reason == reason and failure.ids == [100 + row]
    assert failure.code == code


def test_non_finite_values_are_reported_before_non_positive_ones():
    state = _State()
    state.rho[1] = -1.0
    state.u[7] = np.nan
    assert first_bad(state, 1e-3).reason == "non-finite u"
