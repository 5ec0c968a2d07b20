import math

import numpy as np
import pytest

from fvsph_cli.kernels import kernel_dwdh, kernel_dwdr, kernel_w


def radial_integral(h: float, dim: int) -> float:
    r = np.linspace(0.0, 2.0 * h, 20001)
    w = np.array([kernel_w(ri, h, dim) for ri in r])
    measure = {1: 2.0 * np.ones_like(r), 2: 2.0 * math.pi * r, 3: 4.0 * math.pi * r**2}[dim]
    return float(np.trapezoid(w * measure, r))


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("h", [1e-3, 0.7])
def test_kernel_is_normalised(dim, h):
    assert radial_integral(h, dim) == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_kernel_vanishes_beyond_support(dim):
    assert kernel_w(2.0, 1.0, dim) == 0.0
    assert kernel_w(2.5, 1.0, dim) == 0.0
    assert kernel_dwdr(2.0, 1.0, dim) == 0.0
    assert kernel_dwdh(2.0, 1.0, dim) == 0.0


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("q", [0.0, 0.3, 0.99, 1.01, 1.5, 1.97])
def test_derivatives_match_finite_differences(dim, q):
    h = 0.013
    r = q * h
    eps = 1e-7 * h
    fd_h = (kernel_w(r, h + eps, dim) - kernel_w(r, h - eps, dim)) / (2 * eps)
    assert kernel_dwdh(r, h, dim) == pytest.approx(fd_h, rel=1e-6, abs=1e-6 / h ** (dim + 1))
    if q > 0:
        fd_r = (kernel_w(r + eps, h, dim) - kernel_w(r - eps, h, dim)) / (2 * eps)
        assert kernel_dwdr(r, h, dim) == pytest.approx(fd_r, rel=1e-6, abs=1e-6 / h ** (dim + 1))


def test_self_term_of_dwdh_is_nonzero():
    # the fvsph sums need j = i: dW(0, h)/dh = -d sigma f(0) / h^(d+1)
    assert kernel_dwdh(0.0, 1.0, 1) == pytest.approx(-2.0 / 3.0)


@pytest.mark.parametrize("h_factor, rel", [(1.5, 5e-3), (2.0, 1e-12)])
def test_lattice_sum_reproduces_density_in_1d(h_factor, rel):
    # the cubic spline sums to 1 on a lattice exactly at h = 2 dx, to 0.4 % at 1.5 dx
    dx, rho = 0.01, 1630.0
    offsets = np.arange(-5, 6) * dx
    total = sum(rho * dx * kernel_w(abs(o), h_factor * dx, 1) for o in offsets)
    assert total == pytest.approx(rho, rel=rel)


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_the_flat_gradient_is_the_splines_outside_two_thirds_and_steepest_inside(dim):
    """solver.kernel_gradient = "thomas_couchman": dW/dr held at the spline's steepest slope
    (f'(2/3) = -1) for q < 2/3, the spline's beyond; continuous at 2/3, and the repulsion
    no longer falls as a pair closes in."""
    from fvsph_cli.kernels import pair_dwdr

    h = 0.3
    for q in (0.7, 1.0, 1.5, 1.99, 2.5):
        assert pair_dwdr(q * h, h, dim, True) == kernel_dwdr(q * h, h, dim)
        assert pair_dwdr(q * h, h, dim, False) == kernel_dwdr(q * h, h, dim)
    steepest = kernel_dwdr(2.0 * h / 3.0, h, dim)
    assert pair_dwdr(2.0 * h / 3.0 - 1e-12, h, dim, True) == pytest.approx(steepest, rel=1e-9)
    for q in (0.0, 0.1, 0.4, 0.66):
        assert pair_dwdr(q * h, h, dim, True) == pytest.approx(steepest, rel=1e-12)
        assert abs(kernel_dwdr(q * h, h, dim)) < abs(steepest)  # the spline's fades


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("flat", [False, True])
def test_the_reciprocal_forms_are_the_quotient_forms_to_round_off(dim, flat):
    """The pair loops' kernels from 1/h and 1/h^(d+1) (products) are the quotient forms'
    to a few ulps, and zero beyond the support, for h over five decades (at q = 2 itself
    r (1/h) may round below 2: a value of 1e-28 of the derivatives' scale there)."""
    from fvsph_cli.kernels import (
        dwdh_inverse,
        dwdr_inverse,
        inverse_power,
        pair_dwdr,
        pair_dwdr_inverse,
    )

    for h in (3e-4, 0.013, 7.0):
        inverse = 1.0 / h
        assert inverse_power(inverse, dim) == pytest.approx(h ** -(dim + 1), rel=4e-16)
        hp = inverse_power(inverse, dim)
        for q in np.linspace(0.0, 2.5, 101):
            r = q * h
            pairs = (
                (dwdr_inverse(r, inverse, hp, dim), kernel_dwdr(r, h, dim)),
                (dwdh_inverse(r, inverse, hp, dim), kernel_dwdh(r, h, dim)),
                (pair_dwdr_inverse(r, inverse, dim, flat), pair_dwdr(r, h, dim, flat)),
            )
            for got, want in pairs:
                scale = abs(kernel_dwdh(0.0, h, dim))  # the derivatives' magnitude
                assert abs(got - want) <= 1e-14 * scale, (h, q)
                if q > 2.0:
                    assert got == 0.0
