from pathlib import Path

import numpy as np

from fvsph_cli.case import load_case
from fvsph_cli.solver.ghosts import ghost_sources
from fvsph_cli.solver.run import Evaluator
from fvsph_cli.solver.state import build_state

CASES = Path(__file__).resolve().parents[2] / "cases"


def test_ghosts_of_two_planes_fill_the_corner():
    x = np.array([[0.1, 0.2, 0.0], [0.1, 5.0, 0.0], [3.0, 3.0, 0.0]])
    h = np.full(3, 0.2)
    src, flip = ghost_sources(x, h, 3, np.array([0, 1]))
    # particle 0 is within 2h = 0.4 of both planes: images across x, across y and the corner;
    # particle 1 is near x = 0 only, particle 2 near neither
    images = sorted(
        (int(s), tuple(float(v) for v in f[:2])) for s, f in zip(src, flip, strict=True)
    )
    assert images == [(0, (-1.0, -1.0)), (0, (-1.0, 1.0)), (0, (1.0, -1.0)), (1, (-1.0, 1.0))]


def test_extended_arrays_reflect_position_and_normal_velocity():
    case = load_case(CASES / "tnt_slab_1d.toml", ['domain.symmetry=["x"]'])
    state = build_state(case)
    state.v[:, 0] = np.linspace(-100.0, 100.0, state.n)
    ev = Evaluator(case)
    arrays = ev.extended(state)
    src = arrays["ghost_src"]
    assert src.shape[0] > 0
    g = slice(state.n, None)
    assert np.allclose(arrays["x"][g, 0], -state.x[src, 0])
    assert np.allclose(arrays["v"][g, 0], -state.v[src, 0])
    assert np.allclose(arrays["rho"][g], state.rho[src])
    assert np.all(state.x[src, 0] < 2.0 * state.h.max())
