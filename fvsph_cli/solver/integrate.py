"""Leapfrog in kick-drift-kick form (the seed's leapfrog, written so that a step needs only the
state and the rates at its start: exactly what a checkpoint stores)."""

from collections.abc import Callable

import numpy as np

from fvsph_cli.solver.state import State

SCALARS = (("rho", "drho"), ("u", "du"), ("h", "dh"))


def leapfrog_step(state: State, dt: float, evaluate: Callable[[State], dict]) -> dict:
    """Advance the state by dt; `evaluate` fills the rates at the state it is given."""
    half = 0.5 * dt
    v_half = state.v + half * state.acc
    scal_half = {q: getattr(state, q) + half * getattr(state, r) for q, r in SCALARS}
    state.x += dt * v_half
    # predicted end-of-step values for the rate evaluation
    state.v = v_half + half * state.acc
    for q, r in SCALARS:
        setattr(state, q, scal_half[q] + half * getattr(state, r))
    state.t += dt
    info = evaluate(state)
    state.v = v_half + half * state.acc
    for q, r in SCALARS:
        setattr(state, q, scal_half[q] + half * getattr(state, r))
    state.step += 1
    return info


def first_bad(state: State) -> tuple[str, np.ndarray] | None:
    """The failure a state shows, if any: (reason, offending particle ids)."""
    for name in ("x", "v", "rho", "u", "h"):
        arr = getattr(state, name)
        bad = ~np.isfinite(arr) if arr.ndim == 1 else ~np.isfinite(arr).all(axis=1)
        if bad.any():
            return f"non-finite {name}", state.ids[bad]
    for name in ("rho", "h"):
        bad = getattr(state, name) <= 0.0
        if bad.any():
            return f"non-positive {name}", state.ids[bad]
    return None
