"""Leapfrog in kick-drift-kick form (the seed's leapfrog, written so that a step needs only the
state and the rates at its start: exactly what a checkpoint stores). The state is updated in
place; the half-step values live in buffers reused from step to step.

Besides position and velocity, the leapfrog integrates every evolved field of the field table
(`fvsph_cli.fields`: rho, u, h, ...) with its rate; a method's summed fields (gradh: rho, h)
are predicted for its evaluation and then kept as the evaluation set them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numba import njit, prange

from fvsph_cli.fields import kicked_fields
from fvsph_cli.jit import threaded_jit
from fvsph_cli.solver.failures import Failure
from fvsph_cli.solver.state import State

if TYPE_CHECKING:
    from fvsph_cli.solver.evaluate import Evaluator

HEALTH_FIELDS = ("x", "v", "rho", "u", "h")  # checked for non-finite values, in this order
HEALTH_OK = 0
# health codes: 1 + k non-finite HEALTH_FIELDS[k]; 6 non-positive rho, 7 non-positive h;
# 8 collapsed h
NON_POSITIVE_RHO, NON_POSITIVE_H, COLLAPSED_H = 6, 7, 8


@threaded_jit
def kick_drift(dt, x, v, acc, v_half, fields, rates, halves):
    """Half kick, full drift, and the predicted end-of-step values of every evolved field for
    the evaluation; each of `fields`, `rates`, `halves` is a tuple of (N, components) views."""
    half = 0.5 * dt
    for i in prange(x.shape[0]):
        for a in range(3):
            vh = v[i, a] + half * acc[i, a]
            v_half[i, a] = vh
            x[i, a] += dt * vh
            v[i, a] = vh + half * acc[i, a]
    for k in range(len(fields)):  # one parallel loop per field (see evaluate.gather_rows)
        q = fields[k]
        r = rates[k]
        s = halves[k]
        for i in prange(q.shape[0]):
            for c in range(q.shape[1]):
                mid = q[i, c] + half * r[i, c]
                s[i, c] = mid
                q[i, c] = mid + half * r[i, c]


@threaded_jit
def kick(dt, v, acc, v_half, fields, rates, halves):
    """Second half kick with the rates at the end of the step (the same tuples, less the
    summed fields)."""
    half = 0.5 * dt
    for i in prange(v.shape[0]):
        for a in range(3):
            v[i, a] = v_half[i, a] + half * acc[i, a]
    for k in range(len(fields)):
        q = fields[k]
        r = rates[k]
        s = halves[k]
        for i in prange(q.shape[0]):
            for c in range(q.shape[1]):
                q[i, c] = s[i, c] + half * r[i, c]


def leapfrog_step(state: State, dt: float, evaluate: Evaluator) -> dict:
    """Advance the state by dt; `evaluate` (a solver.evaluate.Evaluator) fills the rates at
    the state it is given, and its workspace holds the half-step values."""
    n, ws = state.n, evaluate.ws
    predicted = list(kicked_fields(state.fields))
    kept = [f for f in predicted if f.name not in evaluate.method.summed]
    v_half = ws.get("v_half", n, width=3)
    halves = {
        f.name: ws.get(f"half_{f.name}", n * f.components).reshape(n, f.components)
        for f in predicted
    }

    def tuples(chosen):
        return (
            tuple(state.rows(f.name) for f in chosen),
            tuple(state.rows(f.rate) for f in chosen),
            tuple(halves[f.name] for f in chosen),
        )

    kick_drift(dt, state.x, state.v, state.acc, v_half, *tuples(predicted))
    state.t += dt
    info = evaluate(state, dt)
    kick(dt, state.v, state.acc, v_half, *tuples(kept))
    evaluate.after_step(state)
    state.step += 1
    return info


@njit(cache=True)
def health(x, v, rho, u, h, h_initial, collapse):
    """The first failure a state shows, as a code (HEALTH_OK if none): non-finite values in
    HEALTH_FIELDS order, then non-positive rho, h, then h below `collapse` times its initial value.
    One pass, no allocation: the lowest code met wins."""
    code = 9
    for i in range(rho.shape[0]):
        for a in range(3):
            if not np.isfinite(x[i, a]):
                code = 1
            elif not np.isfinite(v[i, a]):
                code = min(code, 2)
        if not np.isfinite(rho[i]):
            code = min(code, 3)
        elif not np.isfinite(u[i]):
            code = min(code, 4)
        elif not np.isfinite(h[i]):
            code = min(code, 5)
        elif rho[i] <= 0.0:
            code = min(code, NON_POSITIVE_RHO)
        elif h[i] <= 0.0:
            code = min(code, NON_POSITIVE_H)
        elif h[i] < collapse * h_initial[i]:
            code = min(code, COLLAPSED_H)
    return HEALTH_OK if code == 9 else code


def offenders(state: State, code: int, collapse: float) -> Failure:
    """The failure of a health code, with its reason and particle ids (runs only when a run
    fails)."""
    if code <= len(HEALTH_FIELDS):
        name = HEALTH_FIELDS[code - 1]
        arr = getattr(state, name)
        bad = ~np.isfinite(arr) if arr.ndim == 1 else ~np.isfinite(arr).all(axis=1)
        return Failure("non_finite", f"non-finite {name}", state.ids[bad])
    if code in (NON_POSITIVE_RHO, NON_POSITIVE_H):
        name = "rho" if code == NON_POSITIVE_RHO else "h"
        which = "non_positive_density" if code == NON_POSITIVE_RHO else "non_positive_h"
        return Failure(which, f"non-positive {name}", state.ids[getattr(state, name) <= 0.0])
    collapsed = state.h < collapse * state.h_initial
    reason = f"h collapsed below {collapse:g} of its initial value"
    return Failure("h_collapsed", reason, state.ids[collapsed])


@njit(cache=True)
def finite_rows(rows):
    """Whether every value of an (N, components) array is finite (no allocation)."""
    for i in range(rows.shape[0]):
        for c in range(rows.shape[1]):
            if not np.isfinite(rows[i, c]):
                return False
    return True


def first_bad(state: State, collapse: float = 0.0) -> Failure | None:
    """The failure a state shows, if any (code, reason and offending particle ids): the
    checks of `health`, then non-finite values of any other evolved field of the table."""
    s = state
    code = health(s.x, s.v, s.rho, s.u, s.h, s.h_initial, collapse)
    if code != HEALTH_OK:
        return offenders(state, code, collapse)
    for f in getattr(state, "fields", ()):
        if f.kind == "evolved" and f.name not in HEALTH_FIELDS:
            rows = state.rows(f.name)
            if not finite_rows(rows):
                bad = ~np.isfinite(rows).all(axis=1)
                return Failure("non_finite", f"non-finite {f.name}", state.ids[bad])
    return None
