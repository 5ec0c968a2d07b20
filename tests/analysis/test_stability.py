"""The classifier on runs whose outcome is known (docs/validation.md): the paper's slab is
stable, fvsph with the pure programmed burn at 504 particles overshoots p_CJ by +269 %
(degraded), and a Courant number of 2 stalls the time step (failed)."""

from pathlib import Path

import numpy as np
import pytest

from fvsph_cli.analysis.stability import SIGNED, THRESHOLDS, classify
from fvsph_cli.case import dump_case, load_case
from fvsph_cli.simulate import prepare, run_case
from fvsph_cli.sweep import point_row

SLAB = Path(__file__).resolve().parents[2] / "cases" / "tnt_slab_1d.toml"


def _row(tmp_path: Path, overrides: list[str]) -> dict:
    case = load_case(SLAB, overrides)
    run_case(case, dump_case(case), tmp_path, verbosity=-1, state=prepare(case))
    return point_row(tmp_path)


@pytest.mark.parametrize(
    ("overrides", "outcome", "reason"),
    [
        ([], "stable", ""),
        (["burn.volumetric=false", "bodies.0.particles=504"], "degraded",
         "|peak_pressure_error| = 2.69 > 0.25"),
        (["solver.cfl=2.0"], "failed", "stalled time step: time step"),
    ],
)  # fmt: skip
def test_known_runs_are_classified(tmp_path, overrides, outcome, reason):
    got, why = classify(_row(tmp_path, overrides))
    assert got == outcome
    assert why.startswith(reason)


def test_every_threshold_and_failure_kind_is_detected():
    base = {"status": "done", "reason": "reached t_end"}
    for key, limit in THRESHOLDS.items():
        assert classify({**base, key: 0.99 * limit})[0] == "stable"
        assert classify({**base, key: 1.01 * limit})[0] == "degraded"
        expected = "stable" if key in SIGNED else "degraded"  # too smooth is no failure
        assert classify({**base, key: -1.01 * limit})[0] == expected
    both = classify({**base, "l1_pressure": 0.2, "pressure_oscillation": 3.0})[1]
    assert "l1_pressure" in both and "pressure_oscillation" in both  # every threshold passed
    assert classify({**base, "l1_pressure": float("nan")}) == ("failed", "non-finite l1_pressure")
    failed = {"status": "failed", "failure_code": "non_positive_density",
              "reason": "non-positive rho at t = 1e-06 s, step 4"}  # fmt: skip
    assert classify(failed)[1].startswith("negative density")
    # the code decides, not the words of the reason
    assert classify({**failed, "failure_code": "dt_floor"})[1].startswith("stalled time step")
    unmeasured = classify({**base, "metrics_error": "ValueError: empty"})
    assert unmeasured[0] == "failed"  # a run nothing could be measured on is not stable
    assert classify({"status": "error", "reason": "ValueError: x"}) == (
        "failed", "crash: ValueError: x"
    )  # fmt: skip


def test_excess_variation_sees_ringing_not_smoothing():
    from fvsph_cli.analysis.slab import excess_variation

    x = np.linspace(0.0, 1.0, 101)
    exact = np.where(x < 0.8, 1.0 + x, 0.0)  # a rising wave and a drop at the front
    smooth = np.convolve(np.pad(exact, 3, mode="edge"), np.ones(7) / 7, "valid")
    assert excess_variation(x, smooth, exact) <= 1e-12  # smearing never adds variation
    ringing = exact + 0.05 * (-1.0) ** np.arange(101)
    assert excess_variation(x[::-1], ringing[::-1], exact[::-1]) > 0.05 * 2 * 90  # any order
