"""SPH kernels: cubic spline W(r, h), its radial derivative and its h-derivative (DESIGN §4.2).

W(r, h) = sigma_d h^-d f(q), q = r/h, support 2h, with
f = 1 - 1.5 q^2 + 0.75 q^3 (q < 1), 0.25 (2 - q)^3 (1 <= q < 2), 0 beyond;
sigma_d = 2/3, 10/(7 pi), 1/pi in 1, 2, 3 D.
"""

import math

from numba import njit

SUPPORT = 2.0  # kernel support radius in units of h

# The small kernel functions inline at Numba's level (inline="always"): the pair passes'
# vectorised term loops (methods/pairs.py) must hold no call, and LLVM left one in the force
# pass's larger loop. The arithmetic is the same.


@njit(cache=True, inline="always")
def sigma(dim: int) -> float:
    """Normalisation constant of the cubic spline in `dim` dimensions."""
    if dim == 1:
        return 2.0 / 3.0
    if dim == 2:
        return 10.0 / (7.0 * math.pi)
    return 1.0 / math.pi


# The shape functions compute both pieces and select, so that the compiled code has no
# branch: the pair loops meet q < 1 and q >= 1 in no predictable order, and a mispredicted
# branch cost more than the whole kernel (measured: 13 ns against 2.8 ns per dW/dr). The
# values are bit for bit those of the piecewise form.


@njit(cache=True, inline="always")
def shape_f(q: float) -> float:
    """Dimensionless kernel shape f(q)."""
    inner = 1.0 - 1.5 * q * q + 0.75 * q * q * q
    t = 2.0 - q
    outer = 0.25 * t * t * t
    value = inner if q < 1.0 else outer
    return value if q < 2.0 else 0.0


@njit(cache=True, inline="always")
def shape_df(q: float) -> float:
    """f'(q)."""
    inner = -3.0 * q + 2.25 * q * q
    t = 2.0 - q
    outer = -0.75 * t * t
    value = inner if q < 1.0 else outer
    return value if q < 2.0 else 0.0


@njit(cache=True)
def kernel_w(r: float, h: float, dim: int) -> float:
    """W(r, h)."""
    return sigma(dim) * shape_f(r / h) / h**dim


@njit(cache=True)
def kernel_dwdr(r: float, h: float, dim: int) -> float:
    """dW/dr; the gradient is grad_i W_ij = (r_ij / r) dW/dr."""
    return sigma(dim) * shape_df(r / h) / h ** (dim + 1)


@njit(cache=True)
def kernel_dwdh(r: float, h: float, dim: int) -> float:
    """dW/dh = -sigma_d h^-(d+1) [d f(q) + q f'(q)]; non-zero at r = 0 (the self term)."""
    q = r / h
    return -sigma(dim) * (dim * shape_f(q) + q * shape_df(q)) / h ** (dim + 1)


FLAT_BELOW = 2.0 / 3.0  # q of the spline's steepest slope, f'(2/3) = -1


@njit(cache=True, inline="always")
def shape_df_flat(q: float) -> float:
    """f'(q) held at its steepest, -1, inside q < 2/3 (Thomas & Couchman, MNRAS 257, 11,
    1992): the repulsion of a pair no longer fades as the two close in. With h = 1.5
    spacings the nearest neighbours sit at q = 2/3, so a few per cent of compression along
    one axis puts them where the plain spline's repulsion falls: they pair up
    (docs/solids.md: the cantilever plate)."""
    df = shape_df(q)
    return -1.0 if q < FLAT_BELOW else df


@njit(cache=True)
def pair_dwdr(r: float, h: float, dim: int, flat: bool) -> float:
    """dW/dr of the pair terms: the spline's, or with `flat` (solver.kernel_gradient =
    "thomas_couchman") its slope held inside q < 2/3. The density sum and dW/dh keep the
    spline's."""
    if flat:
        return sigma(dim) * shape_df_flat(r / h) / h ** (dim + 1)
    return kernel_dwdr(r, h, dim)


# The pair loops take each particle's 1/h and 1/h^(d+1) (`inverse_powers`) and multiply: a
# division per kernel value cost more than the rest of it (the continuity pass made 7 per
# pair). Products round differently from the quotients above, by an ulp or so.


@njit(cache=True, inline="always")
def inverse_power(inverse_h: float, dim: int) -> float:
    """(1/h)^(d+1) by products."""
    square = inverse_h * inverse_h
    if dim == 1:
        return square
    if dim == 2:
        return square * inverse_h
    return square * square


@njit(cache=True)
def inverse_powers(n: int, dim: int, h, inverse_h, inverse_h_power) -> None:
    """inverse_h_i = 1/h_i and inverse_h_power_i = 1/h_i^(d+1), once per particle."""
    for i in range(n):
        inverse = 1.0 / h[i]
        inverse_h[i] = inverse
        inverse_h_power[i] = inverse_power(inverse, dim)


@njit(cache=True, inline="always")
def dwdr_inverse(r: float, inverse_h: float, inverse_h_power: float, dim: int) -> float:
    """dW/dr from 1/h and 1/h^(d+1)."""
    return sigma(dim) * shape_df(r * inverse_h) * inverse_h_power


@njit(cache=True, inline="always")
def dwdh_inverse(r: float, inverse_h: float, inverse_h_power: float, dim: int) -> float:
    """dW/dh from 1/h and 1/h^(d+1)."""
    q = r * inverse_h
    return -sigma(dim) * (dim * shape_f(q) + q * shape_df(q)) * inverse_h_power


@njit(cache=True, inline="always")
def pair_dwdr_inverse(r: float, inverse_h: float, dim: int, flat: bool) -> float:
    """`pair_dwdr` from 1/h."""
    q = r * inverse_h
    df = shape_df_flat(q) if flat else shape_df(q)
    return sigma(dim) * df * inverse_power(inverse_h, dim)
