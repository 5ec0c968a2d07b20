"""Classify a finished run as `stable`, `degraded` or `failed`, with the reason detected.

`failed`: the run stopped on one of the solver's checks (non-finite values, non-positive
density or h, h collapsing, the time step stalling below its floor, the fvsph iteration not
converging) or crashed. `degraded`: the run reached its end time but beyond one of the
thresholds below; an SPH run that overshoots the CJ pressure by 25 %, loses 1 % of its
energy or rings behind the front is bounded but not to be trusted. `stable`: neither.

Input: one row of `fvsph sweep` (`sweep.point_row`): the summary's status, failure code and
reason, its energy error, and the error metrics of `fvsph compare`. A run with no exact
reference (`reference` = "none": walls, several explosives, ...) has no error metrics: it is
stable or degraded by its energy balance alone, and its reason says so.
"""

from __future__ import annotations

import math

# degraded beyond any of these (absolute values of the relative errors)
THRESHOLDS = {
    "peak_pressure_error": 0.25,  # slab: max p / p_CJ(JWL) - 1 at the final time
    "l1_pressure": 0.10,  # slab / tube: relative L1 pressure error behind the front
    "l1_density": 0.10,  # slab / tube: relative L1 density error
    "energy_error": 0.01,  # total energy, relative change over the run
    # slab: total variation of p behind the front beyond the exact wave's, in units of p_CJ;
    # stable runs measure -0.06 to 0.8 (the burn ramp's kink), ringing without viscosity 3-41
    "pressure_oscillation": 1.0,
}
SIGNED = ("pressure_oscillation",)  # only too much counts (a smoother profile is no failure)
TAGS = {  # summary failure_code (fvsph_cli/solver/failures.py) -> reason tag
    "non_finite": "non-finite values",
    "non_positive_density": "negative density",
    "non_positive_h": "negative h",
    "h_collapsed": "h collapsed",
    "dt_floor": "stalled time step",
    "not_converged": "rho/h iteration did not converge",
    "through_wall": "particle through a wall",
    "axis_crossed": "ring across the axis",
    "h_runaway": "h ran away",
    "out_of_memory": "out of memory",
    "write_failed": "output not written",
}


def classify(row: dict) -> tuple[str, str]:
    """(outcome, reason) of a run's row; the reason names the check or the metric."""
    status, reason = row.get("status"), str(row.get("reason", ""))
    if status == "failed":
        tag = TAGS.get(row.get("failure_code"), "failed")
        return "failed", f"{tag}: {reason}"
    if status != "done":
        return "failed", f"crash: {reason or status}"
    if row.get("metrics_error"):  # finished, but nothing could be measured: not stable
        return "failed", f"crash of the analysis: {row['metrics_error']}"
    beyond = []
    for key, limit in THRESHOLDS.items():
        value = row.get(key)
        if value is None:
            continue
        if not math.isfinite(value):
            return "failed", f"non-finite {key}"
        size = value if key in SIGNED else abs(value)
        if size > limit:
            beyond.append(f"|{key}| = {size:.3g} > {limit:g}")
    if row.get("reference") == "none":
        beyond.append(f"no exact reference ({row.get('reference_reason', '')}): energy only")
        return ("degraded" if len(beyond) > 1 else "stable"), "; ".join(beyond)
    return ("degraded", "; ".join(beyond)) if beyond else ("stable", "")
