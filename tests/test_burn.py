import numpy as np
import pytest

from fvsph_cli.burn import DET_PLANE, DET_POINT, burn_fraction, lighting_times, update_burn


def _times(x, kind, pos, normal, t_det, D=7000.0, explosive=None):
    n = x.shape[0]
    out = np.empty(n)
    expl = np.ones(n, np.int64) if explosive is None else explosive
    lighting_times(
        x,
        expl,
        np.full(n, D),
        np.array(kind, np.int64),
        np.array(pos, float),
        np.array(normal, float),
        np.array(t_det, float),
        out,
    )
    return out


def test_point_and_plane_lighting_times():
    x = np.zeros((3, 3))
    x[:, 0] = [0.0, 0.07, 0.14]
    x[2, 1] = 0.07
    t = _times(x, [DET_POINT], [[0, 0, 0]], [[0, 0, 0]], [1e-6])
    assert t == pytest.approx([1e-6, 1e-6 + 1e-5, 1e-6 + np.hypot(0.14, 0.07) / 7000.0])
    t = _times(x, [DET_PLANE], [[0, 0, 0]], [[1, 0, 0]], [0.0])
    assert t == pytest.approx([0.0, 1e-5, 2e-5])  # distance to the plane x = 0 only


def test_earliest_detonator_wins_and_inert_never_lights():
    x = np.zeros((2, 3))
    x[:, 0] = [0.01, 0.09]
    t = _times(
        x,
        [DET_POINT, DET_POINT],
        [[0, 0, 0], [0.1, 0, 0]],
        [[0] * 3] * 2,
        [0.0, 0.0],
        explosive=np.array([1, 0], np.int64),
    )
    assert t[0] == pytest.approx(0.01 / 7000.0)
    assert np.isinf(t[1])


def test_burn_fraction_ramp_and_step():
    assert burn_fraction(0.9, 1.0, 0.5) == 0.0
    assert burn_fraction(1.25, 1.0, 0.5) == pytest.approx(0.5)
    assert burn_fraction(2.0, 1.0, 0.5) == 1.0
    assert burn_fraction(1.0, 1.0, 0.0) == 1.0  # ramp 0: the seed's sharp switch


def test_volumetric_burn_lights_compressed_explosive_and_never_unburns():
    lam = np.zeros(3)
    rho0 = np.full(3, 1630.0)
    rho_cj = np.full(3, 2227.7)
    rho = np.array([1630.0, 0.5 * (1630.0 + 2227.7), 2400.0])
    update_burn(0.0, np.full(3, 1.0), np.full(3, 0.1), lam, rho, rho0, rho_cj, True)
    V, V_cj = 1630.0 / rho[1], 1630.0 / 2227.7
    assert lam == pytest.approx([0.0, (1 - V) / (1 - V_cj), 1.0])
    update_burn(0.0, np.full(3, 1.0), np.full(3, 0.1), lam, rho0.copy(), rho0, rho_cj, True)
    assert lam[1] > 0.0  # expansion does not unburn
    lam2 = np.zeros(3)
    update_burn(0.0, np.full(3, 1.0), np.full(3, 0.1), lam2, rho, rho0, rho_cj, False)
    assert lam2 == pytest.approx([0.0, 0.0, 0.0])  # pure programmed burn ignores compression
