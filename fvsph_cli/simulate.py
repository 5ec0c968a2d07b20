"""Run a resolved case into an output directory (orchestration only; physics lives in solver/)."""

import logging
import os
import platform
import time
from pathlib import Path

import numpy as np

from fvsph_cli import __version__
from fvsph_cli.io.output import OutputDir, attach_log
from fvsph_cli.solver.run import Run, method_code
from fvsph_cli.solver.state import build_state

log = logging.getLogger("fvsph")


def energy_mass(state) -> dict:
    return {
        "kinetic": state.kinetic_energy(),
        "internal": state.internal_energy(),
        "total": state.kinetic_energy() + state.internal_energy(),
        "mass": state.total_mass(),
        "momentum": state.momentum().tolist(),
    }


def balance(initial: dict, final: dict) -> dict:
    e0, e1 = initial["total"], final["total"]
    m0, m1 = initial["mass"], final["mass"]
    return {
        "energy": {
            "initial": e0,
            "final": e1,
            "kinetic_final": final["kinetic"],
            "internal_final": final["internal"],
            "relative_error": (e1 - e0) / abs(e0) if e0 else 0.0,
        },
        "mass": {"initial": m0, "final": m1, "relative_error": (m1 - m0) / m0 if m0 else 0.0},
        "momentum_final": final["momentum"],
    }


def run_case(
    case: dict, case_text: str, outdir: Path, max_steps: int | None = None, verbosity: int = 0
) -> dict:
    """Build the particles, run to t_end (or max_steps) and write OUTDIR. Returns the summary."""
    out = OutputDir(outdir, case_text, case["output"]["formats"])
    handler = attach_log(outdir, verbosity)
    wall0 = time.perf_counter()
    state = build_state(case)
    solver = case["solver"]
    log.info(
        "fvsph %s: %s | method %s | %dD | %d particles | t_end %.4g s",
        __version__,
        case.get("title", ""),
        solver["method"],
        state.dim,
        state.n,
        solver["t_end"],
    )
    initial = energy_mass(state)
    run = Run(case, state, out.snapshot, max_steps=max_steps)
    try:
        status = run.run()
    except KeyboardInterrupt:
        run.status, run.reason = "interrupted", "interrupted by the user"
        status = run.status
    wall = time.perf_counter() - wall0
    st = run.stats
    summary = {
        "status": status,
        "reason": run.reason,
        "bad_particle_ids": run.bad_ids,
        "method": solver["method"],
        "fvsph_form": solver["fvsph"]["form"] if solver["method"] == "fvsph" else None,
        "method_code": method_code(solver),
        "dimension": state.dim,
        "n_particles": state.n,
        "steps": state.step,
        "wall_s": wall,
        "t_final": state.t,
        "t_end": solver["t_end"],
        "mean_neighbours": st.neighbours_sum / max(st.steps, 1),
        "dt_min": st.dt_min if st.steps else None,
        "dt_max": st.dt_max if st.steps else None,
        "fvsph_iterations": {
            "max": st.iterations_max,
            "mean": st.iterations_sum / max(st.steps, 1),
            "non_converged_steps": st.non_converged_steps,
        },
        "threads": _threads(),
        "version": __version__,
        "host": platform.node(),
        "cpu_count": os.cpu_count(),
    }
    summary.update(balance(initial, energy_mass(state)))
    summary = out.write_summary(summary)
    log.info(
        "%s: %s after %d steps, t = %.4g s, wall %.2f s, energy error %.2e",
        status,
        run.reason,
        state.step,
        state.t,
        wall,
        summary["energy"]["relative_error"],
    )
    logging.getLogger("fvsph").removeHandler(handler)
    handler.close()
    return summary


def _threads() -> int:
    import numba

    return int(numba.get_num_threads())


def estimate(case: dict) -> dict:
    """Particle count, dimension and a cost estimate from one rate evaluation at t = 0."""
    from fvsph_cli.solver.run import Evaluator, Stats, next_dt

    state = build_state(case)
    evaluator = Evaluator(case, Stats())
    info = evaluator(state)
    dt, _ = next_dt(state, case)
    steps = int(np.ceil(case["solver"]["t_end"] / dt))
    per_body = {}
    for k, body in enumerate(case["bodies"]):
        per_body[f"body {k} ({body['material']})"] = int(body["particles"])
    return {
        "title": case.get("title", ""),
        "dimension": state.dim,
        "symmetry": ", ".join(case["domain"]["symmetry"]) or "none",
        "method": case["solver"]["method"],
        "particles": state.n,
        **per_body,
        "mean neighbours at t = 0": round(info["mean_neighbours"], 1),
        "initial dt (s)": f"{dt:.3g}",
        "estimated steps (at the initial dt; detonation shortens it)": steps,
        "estimated memory (MB)": round(state.n * 600 / 1e6 + 50, 1),
    }
