"""Why a run fails: a code for every check the solver makes, carried into summary.json
(``failure_code``) and read by the stability classifier (`analysis/stability.py`)."""

from __future__ import annotations

FAILURES = {  # code -> what it means (docs/output.md lists them)
    "non_finite": "a position, velocity, density, internal energy or h became nan or inf",
    "non_positive_density": "a density fell to zero or below",
    "non_positive_h": "a smoothing length fell to zero or below",
    "h_collapsed": "a smoothing length fell below 1e-3 of its initial value",
    "dt_floor": "the time step fell below solver.dt_min (0: 1e-6 of the first step)",
    "not_converged": "the method's rho/h iteration did not converge",
    "through_wall": "a particle crossed a wall (its mirror ghosts need it inside)",
    "axis_crossed": "a ring (shell) reached or crossed the axis in curvilinear geometry (r <= 0)",
    "h_runaway": "a particle's neighbour list passed 50 times the kernel's nominal count and the "
    "lists a quarter of the memory (its smoothing length ran away, as alone at a vacuum corner)",
    "out_of_memory": "an array of the step could not be allocated",
    # not a check of the physics: a snapshot, checkpoint or index could not be written
    "write_failed": "an output file could not be written (disk full, read-only, permissions)",
}


class Failure(Exception):
    """The run cannot go on: a code of FAILURES, the reason in words and the offending ids."""

    def __init__(self, code: str, reason: str, ids=()):
        if code not in FAILURES:
            raise ValueError(f"unknown failure code {code!r}")
        super().__init__(reason)
        self.code = code
        self.reason = reason
        self.ids = [int(i) for i in list(ids)[:20]]
