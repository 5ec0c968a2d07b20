"""[[deposits]]: energy added to the particles' internal energy at t = 0."""

import numpy as np
import pytest

from fvsph_cli.case import CaseError, loads_case
from fvsph_cli.case.params import case_params
from fvsph_cli.kernels import kernel_w
from fvsph_cli.solver.state import build_state
from fvsph_cli.sources import apply_deposits, deposit_shares, mirror_images

CASE_1D = """
[domain]
dimension = 1
[materials.gas]
eos = "ideal_gas"
gamma = 1.4
[[bodies]]
material = "gas"
shape = { kind = "segment", x0 = -0.5, x1 = 0.5 }
particles = 100
rho = 1.0
p = 1e-6
[solver]
t_end = 0.01
"""


def _lattice(n: int, spacing: float, dim: int = 3, lo: float = 0.0) -> np.ndarray:
    axes = [lo + (np.arange(n) + 0.5) * spacing] * dim
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, dim)
    x = np.zeros((grid.shape[0], 3))
    x[:, :dim] = grid
    return x


# --------------------------------------------------------------------------- the shares


def test_shares_sum_to_the_energy_and_follow_the_kernel():
    s = 0.1
    x = _lattice(10, s, lo=-0.5)
    rng = np.random.default_rng(1)
    m = rng.uniform(0.5, 2.0, x.shape[0]) * s**3  # unequal masses
    h = np.full(x.shape[0], 1.2 * s)
    pos = [0.013, -0.021, 0.007]
    shares, radius = deposit_shares(x, m, h, pos, 2.5, radius=0.25)
    assert radius == 0.25
    assert shares.sum() == pytest.approx(2.5, rel=1e-14)
    r = np.linalg.norm(x - np.array(pos), axis=1)
    assert np.all(shares[r >= 0.25] == 0.0)
    assert np.all(shares[r < 0.2] > 0.0)
    # du_i = shares_i / m_i is proportional to W(r_i, radius / 2)
    w = np.array([kernel_w(ri, 0.125, 3) for ri in r])
    du = shares / m
    inside = w > 0
    ratio = du[inside] / w[inside]
    assert np.allclose(ratio, ratio[0], rtol=1e-12)


def test_default_radius_is_one_kernel_support_of_the_nearest_particle():
    s = 0.1
    x = _lattice(10, s, lo=-0.5)
    m = np.full(x.shape[0], s**3)
    h = np.full(x.shape[0], 1.5 * s)
    h[np.argmin(np.linalg.norm(x, axis=1))] = 1.3 * s  # the nearest particle decides
    shares, radius = deposit_shares(x, m, h, [0.0, 0.0, 0.0], 1.0)
    assert radius == pytest.approx(2.6 * s)
    r = np.linalg.norm(x, axis=1)
    assert set(np.nonzero(shares)[0]) == set(np.nonzero(r < 2.6 * s)[0])


def test_no_particle_inside_the_radius_gives_all_to_the_nearest():
    x = _lattice(4, 1.0)
    m = np.ones(x.shape[0])
    h = np.ones(x.shape[0])
    shares, _ = deposit_shares(x, m, h, [1.6, 1.4, 2.45], 3.0, radius=1e-3)
    nearest = np.argmin(np.linalg.norm(x - [1.6, 1.4, 2.45], axis=1))
    assert shares[nearest] == 3.0
    assert np.count_nonzero(shares) == 1


def test_mirror_images():
    images = mirror_images(np.array([1.0, 2.0, 3.0]), ["x", "z"])
    assert images.shape == (4, 3)
    assert {tuple(p) for p in images} == {(1, 2, 3), (-1, 2, 3), (1, 2, -3), (-1, 2, -3)}


def test_octant_matches_the_full_cube():
    """With three mirror planes the octant's particles get the same du as the same particles of
    the whole cube given 8 times the energy, also for a deposit off the centre (the octant then
    stands for eight mirrored deposits)."""
    s = 0.05
    full = _lattice(20, s, lo=-0.5)
    octant = _lattice(10, s, lo=0.0)
    m_full, m_oct = np.full(full.shape[0], s**3), np.full(octant.shape[0], s**3)
    h_full, h_oct = np.full(full.shape[0], 1.2 * s), np.full(octant.shape[0], 1.2 * s)
    sym = ["x", "y", "z"]
    e_oct, _ = deposit_shares(octant, m_oct, h_oct, [0, 0, 0], 0.125, symmetry=sym)
    e_full, _ = deposit_shares(full, m_full, h_full, [0, 0, 0], 1.0)
    assert e_oct.sum() == pytest.approx(0.125)
    in_octant = np.all(full > 0, axis=1)
    key = lambda x: np.lexsort(x.T[::-1])  # noqa: E731 - same ordering for both sets
    a = e_full[in_octant][key(full[in_octant])]
    b = e_oct[key(octant)]
    assert np.allclose(a, b, rtol=1e-12, atol=0)
    # a deposit near the plane x = 0: the weights see its image, so du is mirror-symmetric
    shares, _ = deposit_shares(octant, m_oct, h_oct, [0.02, 0.2, 0.2], 1.0, 0.2, ["x"])
    images = [[0.02, 0.2, 0.2], [-0.02, 0.2, 0.2]]
    w = sum(
        np.array([kernel_w(r, 0.1, 3) for r in np.linalg.norm(octant - p, axis=1)]) for p in images
    )
    assert np.allclose(shares, w / w.sum(), rtol=1e-12, atol=1e-300)


# --------------------------------------------------------------------------- case and state


def test_deposit_keys_resolve():
    case = loads_case(CASE_1D)
    assert case["deposits"] == []
    text = CASE_1D + "[[deposits]]\nenergy = 2.0\nposition = [0.0]\n"
    case = loads_case(text)
    assert case["deposits"] == [{"energy": 2.0, "position": [0.0], "radius": 0.0}]


def test_build_state_applies_deposits():
    text = CASE_1D + "[[deposits]]\nenergy = 2.0\nposition = [0.0]\nradius = 0.05\n"
    base = build_state(loads_case(CASE_1D))
    state = build_state(loads_case(text))
    added = (state.m * (state.u - base.u)).sum()
    assert added == pytest.approx(2.0, rel=1e-12)
    hot = np.abs(state.x[:, 0]) < 0.05
    assert np.all(state.u[hot] > base.u[hot])
    assert np.all(state.u[~hot] == base.u[~hot])
    # two deposits add up
    two = text + "[[deposits]]\nenergy = 1.0\nposition = [0.3]\n"
    state2 = build_state(loads_case(two))
    assert (state2.m * (state2.u - base.u)).sum() == pytest.approx(3.0, rel=1e-12)


def test_apply_deposits_without_deposits_changes_nothing():
    case = loads_case(CASE_1D)
    state = build_state(case)
    before = state.u.copy()
    apply_deposits(state, case_params(case))
    assert np.array_equal(state.u, before)


@pytest.mark.parametrize(
    ("extra", "path", "fragment"),
    [
        ("energy = 1.0\nposition = [0.0, 0.0]\n", "deposits.0.position", "must have 1 component"),
        ("energy = 1.0\nposition = [0.0]\nradius = -0.1\n", "deposits.0.radius", "must be >= 0"),
        ("energy = 0.0\nposition = [0.0]\n", "deposits.0.energy", "must be > 0"),
        ("position = [0.0]\n", "deposits.0.energy", "missing required key"),
        ("energy = 1.0\n", "deposits.0.position", "missing required key"),
        ("energy = 1.0\nposition = [0.0]\nradious = 0.1\n", "deposits.0.radious", "'radius'?"),
    ],
)
def test_bad_deposits(extra, path, fragment):
    with pytest.raises(CaseError) as err:
        loads_case(CASE_1D + "[[deposits]]\n" + extra)
    assert err.value.path == path
    assert fragment in str(err.value)
