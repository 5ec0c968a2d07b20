"""Failure detection: the run stops with exit 1, a final snapshot and a summary that says why,
when, and which particles."""

import json
from pathlib import Path

import h5py
import pytest
from click.testing import CliRunner

from fvsph_cli.analysis.runs import load_run
from fvsph_cli.cli import main

CASES = Path(__file__).resolve().parents[2] / "cases"
INVISCID = ["solver.cfl=2.0", "solver.viscosity.alpha=0.0", "solver.viscosity.beta=0.0",
            "solver.heat.g1=0.0", "solver.heat.g2=0.0"]  # fmt: skip
LITERAL_CAPPED = ['solver.fvsph.form="literal"', "solver.fvsph.max_iterations=2",
                  "solver.fvsph.tolerance=1e-12"]  # fmt: skip


@pytest.mark.parametrize(
    "overrides, reason, code",
    [
        (INVISCID, "non-positive rho", "non_positive_density"),
        (["solver.dt_min=1.0"], "fell below the floor", "dt_floor"),
        (LITERAL_CAPPED, "iteration did not converge", "not_converged"),
    ],
    ids=["blow-up", "dt-floor", "fvsph-iteration"],
)
def test_failed_run_says_why(tmp_path, overrides, reason, code):
    out = tmp_path / "out"
    args = ["run", str(CASES / "sod_1d.toml"), "-o", str(out), "-q"]
    for o in overrides:
        args += ["--set", o]
    res = CliRunner().invoke(main, args)
    assert res.exit_code == 1, res.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "failed"
    assert summary["failure_code"] == code
    assert reason in summary["reason"]
    info = CliRunner().invoke(main, ["info", str(out)])
    assert f"failed [{code}]" in info.output
    assert "at t = " in summary["reason"] and "step" in summary["reason"]
    assert summary["bad_particle_ids"]
    _, snaps = load_run(out)
    assert snaps[-1]["step"] == summary["steps"]  # the failing state is written


def test_collapsing_h_is_detected():
    from fvsph_cli.case import load_case
    from fvsph_cli.solver.run import Failure, Run
    from fvsph_cli.solver.state import build_state

    case = load_case(CASES / "sod_1d.toml")
    state = build_state(case)
    run = Run(case, state, on_output=lambda s: None)
    info = {"iterations": 1, "change": 0.0, "worst": 0}
    run.check_state(info)  # a healthy state passes
    state.h[7] = 1e-4 * state.h_initial[7]
    with pytest.raises(Failure, match="h collapsed") as exc:
        run.check_state(info)
    assert exc.value.ids == [7] and exc.value.code == "h_collapsed"


def test_runaway_h_is_a_failure_not_a_crash(monkeypatch):
    """One particle whose h is 30 times the others' takes in every neighbour (the limit: 50
    times the kernel's nominal 58 at h_factor 1.2 in 3D, and the lists past SCRATCH_BYTES,
    here 1 MiB for this small case): h_runaway, naming it."""
    import fvsph_cli.solver.evaluate as evaluate_module
    from fvsph_cli.case import load_case
    from fvsph_cli.solver.evaluate import Evaluator
    from fvsph_cli.solver.run import Failure
    from fvsph_cli.solver.state import build_state

    monkeypatch.setattr(evaluate_module, "SCRATCH_BYTES", 1 << 20)
    case = load_case(CASES / "sedov_3d.toml", ["bodies.0.spacing=0.04"])
    state = build_state(case)
    evaluate = Evaluator(case)
    evaluate(state)  # a healthy state passes
    state.h[11] *= 30.0
    with pytest.raises(Failure, match="ran away to 30 times") as exc:
        evaluate(state)
    assert exc.value.code == "h_runaway" and exc.value.ids == [int(state.ids[11])]


def test_out_of_memory_mid_run_writes_summary_and_checkpoint(tmp_path, monkeypatch):
    """A MemoryError in a step (numpy's, naming the array) ends the run as a failure with a
    summary and the last checkpoint, not a traceback."""
    import fvsph_cli.solver.run as run_module

    real, calls = run_module.leapfrog_step, []

    def failing(state, dt, evaluate):
        calls.append(1)
        if len(calls) == 30:
            raise MemoryError("Unable to allocate 26.1 GiB for an array with shape (83094, 84311)")
        return real(state, dt, evaluate)

    monkeypatch.setattr(run_module, "leapfrog_step", failing)
    out = tmp_path / "out"
    args = ["run", str(CASES / "sod_1d.toml"), "-o", str(out), "-q", "--set",
            "output.checkpoint_every=0.002"]  # fmt: skip
    res = CliRunner().invoke(main, args)
    assert res.exit_code == 1, res.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "failed" and summary["failure_code"] == "out_of_memory"
    assert "26.1 GiB" in summary["reason"] and "step 29" in summary["reason"]
    with h5py.File(out / "checkpoint.h5") as f:
        assert 0 < f.attrs["step"] < 29  # the last good one stays
    _, snaps = load_run(out)
    assert snaps[-1]["step"] == summary["steps"]  # and the state it failed in is written


def test_a_failure_in_the_first_evaluation_ends_the_run_with_a_summary(run_case_file,
                                                                       monkeypatch):  # fmt: skip
    """The first evaluation is inside the failure handling too (gradh's first search on the
    planar charge at 0.5 mm holds a 32,000-neighbour list; here the limits are shrunk)."""
    import fvsph_cli.solver.evaluate as evaluate_module

    monkeypatch.setattr(evaluate_module, "SCRATCH_BYTES", 1)
    monkeypatch.setattr(evaluate_module, "NEIGHBOUR_RUNAWAY", 0.1)  # limit: 64 in 3D
    outdir, summary = run_case_file("sedov_3d.toml", ["bodies.0.spacing=0.0625",
                                                      "solver.h_factor=2.0"])  # fmt: skip
    assert summary["status"] == "failed" and summary["failure_code"] == "h_runaway"
    assert summary["steps"] == 0 and "at t = 0 s, step 0" in summary["reason"]
    assert json.loads((outdir / "summary.json").read_text())["status"] == "failed"


def test_every_failure_code_is_documented_and_classified():
    """docs/output.md's table and the stability map's tags name every code of FAILURES."""
    from fvsph_cli.analysis.stability import TAGS
    from fvsph_cli.solver.failures import FAILURES

    table = (Path(__file__).resolve().parents[2] / "docs" / "output.md").read_text()
    for code in FAILURES:
        assert f"| `{code}` |" in table, code
        assert code in TAGS, code
