"""The shared pair terms (fvsph_cli/methods/pairs.py): fvsph's grad-h factor where the area sums
are too sparse for it."""

import numpy as np
import pytest

from fvsph_cli.case import loads_case
from fvsph_cli.case.errors import CaseError
from fvsph_cli.methods.pairs import PARTNER_COLUMNS, continuity_pass, fill_geometry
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
    partners = np.empty((2, PARTNER_COLUMNS))
    fill_geometry(2, x, v, h, area, partners)
    continuity_pass(True, 2, 2, x, v, unit, h, area, start, idx, d0, divv, f, g_own,
                    RING_F_MAX, f_sparse, False, 1.0 / h, 1.0 / h**3, np.zeros(2),
                    np.zeros(2), partners, True)  # fmt: skip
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


def _cloud(n: int, seed: int = 3):
    """n particles in a unit cube, h large enough that every list is longer than a chunk."""
    rng = np.random.default_rng(seed)
    x = rng.random((n, 3))
    return {
        "x": x, "v": rng.normal(size=(n, 3)), "h": 0.6 + 0.2 * rng.random(n),
        "m": 0.5 + rng.random(n), "rho": 1.0 + rng.random(n), "u": rng.random(n),
        "cs": 1.0 + rng.random(n), "p": rng.random(n), "f": 0.8 + 0.4 * rng.random(n),
        "switch": rng.random(n), "material": (x[:, 0] > 0.5).astype(np.int64),
    }  # fmt: skip


def _pair_geometry(x, v, i, j):
    """x_i - x_j, r^2 and v_ij . r_ij as the passes sum them (axis by axis, in order)."""
    dx = [x[i, a] - x[j, a] for a in range(3)]
    dv = [v[i, a] - v[j, a] for a in range(3)]
    return (
        dx,
        dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2],
        dv[0] * dx[0] + dv[1] * dx[1] + dv[2] * dx[2],
    )


def _reference_continuity(a, start, idx, inverse_h, inverse_hp):
    """The pass as one scalar loop over each row (the code before the chunked, vectorised
    form), in Python with the kernels' own Python functions."""
    from fvsph_cli.kernels import dwdh_inverse, dwdr_inverse, pair_dwdr_inverse
    from fvsph_cli.methods.pairs import inverse_distance

    dwdh, dwdr = dwdh_inverse.py_func, dwdr_inverse.py_func
    pair_dwdr, inverse_r_of = pair_dwdr_inverse.py_func, inverse_distance.py_func
    x, v, h, m = a["x"], a["v"], a["h"], a["m"]
    n = h.shape[0]
    d0, own, f = np.zeros(n), np.zeros(n), np.zeros(n)
    pair_kernel, own_kernel = np.zeros(idx.shape[0]), np.zeros(idx.shape[0])
    for i in range(n):
        s_d0, s_dwdh, s_own = 0.0, m[i] * dwdh(0.0, inverse_h[i], inverse_hp[i], 3), 0.0
        for k in range(start[i], start[i + 1]):
            j = idx[k]
            dx, r2, vr = _pair_geometry(x, v, i, j)
            r = np.sqrt(r2)
            inverse_r = inverse_r_of(r)
            pair_kernel[k] = pair_dwdr(r, 2.0 / (h[i] + h[j]), 3, False) * inverse_r
            s_d0 += m[j] * vr * pair_kernel[k]
            own_kernel[k] = dwdr(r, inverse_h[i], inverse_hp[i], 3) * inverse_r
            s_dwdh += m[j] * dwdh(r, inverse_h[i], inverse_hp[i], 3)
            s_own += m[j] * vr * own_kernel[k]
        d0[i], own[i] = s_d0, s_own
        f[i] = 1.0 / (1.0 + h[i] * s_dwdh / (3 * a["rho"][i]))  # seed eq. 15, no bound
    return d0, own, f, pair_kernel, own_kernel


def _reference_acceleration(a, start, idx, form, pair_kernel, own_kernel, pressure_term,
                            inverse_h, inverse_hp):  # fmt: skip
    """The force pass's acceleration and |mu| as one scalar loop per row, in Python."""
    from fvsph_cli.kernels import dwdr_inverse
    from fvsph_cli.methods.pairs import OWN_H, inverse_distance, viscosity_pi

    x, v, h, m, rho, cs, f, switch = (a[k] for k in ("x", "v", "h", "m", "rho", "cs", "f",
                                                     "switch"))  # fmt: skip
    n = h.shape[0]
    acc, mu_max = np.zeros((n, 3)), np.zeros(n)
    for i in range(n):
        total, mu_i = [0.0, 0.0, 0.0], 0.0
        for k in range(start[i], start[i + 1]):
            j = idx[k]
            dx, r2, vr = _pair_geometry(x, v, i, j)
            h_ij = 0.5 * (h[i] + h[j])
            pi_ij, mu = viscosity_pi.py_func(vr, h_ij, 0.5 * (cs[i] + cs[j]),
                                             1.0 / (r2 + 0.01 * h_ij * h_ij),
                                             2.0 / (rho[i] + rho[j]), 1.0, 2.0)  # fmt: skip
            pi_ij *= 0.5 * (switch[i] + switch[j])
            mu_i = max(mu_i, abs(mu))
            if form == OWN_H:
                r = np.sqrt(r2)
                gradient_j = dwdr_inverse.py_func(r, inverse_h[j], inverse_hp[j], 3)
                coef = m[j] * (f[i] * pressure_term[i] * own_kernel[k]
                               + f[j] * pressure_term[j] * gradient_j * inverse_distance.py_func(r)
                               + pi_ij * pair_kernel[k])  # fmt: skip
            else:
                coef = m[j] * (pressure_term[i] + pressure_term[j] + pi_ij) * pair_kernel[k]
            for c in range(3):
                total[c] -= coef * dx[c]
        acc[i], mu_max[i] = total, mu_i
    return acc, mu_max


@pytest.mark.parametrize("form_name", ["MEAN_H", "OWN_H"])
def test_the_chunked_passes_give_the_scalar_loops_bits(form_name):
    """The passes gather each row's partners in chunks of PAIR_CHUNK, compute the pair terms
    over the chunk (vectorised) and sum them in list order: bit for bit the one scalar loop
    per row, for rows of two and three chunks (all 150 particles see each other); the force
    pass computes the kernel gradients again, and they are the continuity pass's (kept in
    its pair arrays with store_kernels, for the area form), which the reference uses."""
    from fvsph_cli.kernels import inverse_powers
    from fvsph_cli.methods import pairs

    a = _cloud(150)
    n = 150
    lists = [[j for j in range(n) if j != i] for i in range(n)]
    start = np.concatenate([[0], np.cumsum([len(row) for row in lists])]).astype(np.int64)
    idx = np.concatenate(lists).astype(np.int64)
    assert np.diff(start).min() > 2 * pairs.PAIR_CHUNK
    form = getattr(pairs, form_name)
    inverse_h, inverse_hp = np.empty(n), np.empty(n)
    inverse_powers(n, 3, a["h"], inverse_h, inverse_hp)
    partners = np.empty((n, PARTNER_COLUMNS))
    fill_geometry(n, a["x"], a["v"], a["h"], a["m"], partners)
    d0, divv, f, g_own = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    pair_kernel, own_kernel = np.zeros(idx.shape[0]), np.zeros(idx.shape[0])
    continuity_pass(True, 3, n, a["x"], a["v"], a["rho"], a["h"], a["m"], start, idx, d0, divv,
                    f, g_own, 0.0, 0.0, False, inverse_h, inverse_hp, pair_kernel, own_kernel,
                    partners, True)  # fmt: skip
    want_d0, want_own, want_f, want_pair, want_own_kernel = _reference_continuity(
        a, start, idx, inverse_h, inverse_hp
    )
    for got, want in ((d0, want_d0), (g_own, want_own), (f, want_f), (pair_kernel, want_pair),
                      (own_kernel, want_own_kernel)):  # fmt: skip
        np.testing.assert_array_equal(got, want)
    unkept = np.zeros(n)
    continuity_pass(True, 3, n, a["x"], a["v"], a["rho"], a["h"], a["m"], start, idx, unkept,
                    np.zeros(n), np.zeros(n), np.zeros(n), 0.0, 0.0, False, inverse_h,
                    inverse_hp, np.zeros(1), np.zeros(1), partners, False)  # fmt: skip
    np.testing.assert_array_equal(unkept, d0)

    pressure_term, heat = np.empty(n), np.empty(n)
    pairs.particle_terms(n, a["p"], a["rho"], a["h"], a["cs"], divv, 0.1, 1.0, pressure_term,
                         heat)  # fmt: skip
    pairs.fill_partners(n, form, True, a["rho"], a["cs"], a["f"], pressure_term, heat, a["u"],
                        inverse_h, a["material"], a["switch"], partners)  # fmt: skip
    acc, du, mu_max = np.zeros((n, 3)), np.zeros(n), np.zeros(n)
    pairs.force_pass(form, 3, n, a["x"], a["v"], a["rho"], a["u"], a["h"], a["cs"], a["f"],
                     start, idx, 1.0, 2.0, d0, acc, du, mu_max, True, a["switch"], False,
                     pressure_term, heat, inverse_h, inverse_hp, partners)  # fmt: skip
    if form == pairs.MEAN_H:
        a = dict(a, f=np.ones(n))
    want_acc, want_mu = _reference_acceleration(a, start, idx, form, pair_kernel, own_kernel,
                                                pressure_term, inverse_h, inverse_hp)  # fmt: skip
    np.testing.assert_array_equal(acc, want_acc)
    np.testing.assert_array_equal(mu_max, want_mu)
