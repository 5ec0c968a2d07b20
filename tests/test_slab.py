"""The paper's 1D TNT slab (126 particles, 14 us): front at D t, mass and energy balance,
peak pressure against the JWL CJ state."""

import numpy as np
import pytest

from fvsph_cli.analysis.compare import run_metrics
from fvsph_cli.analysis.runs import load_run

SPACING = 0.1 / 126


@pytest.mark.parametrize("method", ["standard", "fvsph"])
def test_slab_front_conservation_and_cj(run_case_file, method):
    outdir, summary = run_case_file("tnt_slab_1d.toml", [f'solver.method="{method}"'])
    assert summary["status"] == "done"
    assert summary["t_final"] == pytest.approx(14e-6, rel=1e-12)
    # constant particle masses: mass is conserved to round-off
    assert abs(summary["mass"]["relative_error"]) < 1e-14
    # total energy (kinetic + internal) balances: the burn releases no energy of its own
    assert abs(summary["energy"]["relative_error"]) < 1e-2
    m = run_metrics(outdir)
    assert len(m["times"]) == 14  # 1 ... 14 us
    for snap in m["times"]:
        assert abs(snap["front_error_spacings"]) < 2.0, snap
    peak = m["final"]["cj_jwl_error"]["pressure"]
    # measured: standard -14 %, fvsph -5 %; a method that loses its front or its CJ state fails
    bound = {"standard": (-0.20, -0.05), "fvsph": (-0.10, 0.05)}[method]
    assert bound[0] < peak < bound[1]
    assert m["final"]["l1_pressure"] < 0.12


def test_fvsph_is_closer_to_cj_than_standard_at_126(run_case_file):
    errors = {}
    for method in ("standard", "fvsph"):
        outdir, _ = run_case_file("tnt_slab_1d.toml", [f'solver.method="{method}"'], tag=method)
        errors[method] = abs(run_metrics(outdir)["final"]["cj_jwl_error"]["pressure"])
    assert errors["fvsph"] < errors["standard"]


def test_rigid_wall_keeps_a_stagnant_core(run_case_file):
    # exact: for x < 50.6 mm at 14 us the products are at rest at 5.64 GPa
    outdir, summary = run_case_file("tnt_slab_1d.toml", ['domain.symmetry=["x"]'])
    assert summary["status"] == "done"
    _, snaps = load_run(outdir)
    last = snaps[-1]
    x = last["position"][:, 0]
    core = (x > 0.01) & (x < 0.045)
    assert np.all(x > 0.0)  # the wall holds
    assert np.mean(last["pressure"][core]) == pytest.approx(5.64e9, rel=0.08)
    assert np.abs(last["velocity"][core, 0]).max() < 100.0
    assert abs(summary["energy"]["relative_error"]) < 1e-2


def test_snapshot_fields_follow_the_contract(run_case_file, snapshot_fields):
    outdir, _ = run_case_file("tnt_slab_1d.toml", max_steps=3)
    _, snaps = load_run(outdir)
    assert snapshot_fields <= set(snaps[0])
    assert snaps[0]["position"].shape == (126, 3)
    assert np.all(snaps[0]["position"][:, 1:] == 0.0)
    assert np.allclose(snaps[0]["lighting_time"], snaps[0]["position"][:, 0] / 6930.0)


@pytest.mark.slow
def test_fvsph_is_stable_at_long_travel(run_case_file):
    # 1008 particles: 8 times the paper's travel in spacings; the literal seed equations with
    # the pure programmed burn blow up here (docs/validation.md)
    outdir, summary = run_case_file("tnt_slab_1d.toml", ["bodies.0.particles=1008"])
    assert summary["status"] == "done"
    final = run_metrics(outdir)["final"]
    assert abs(final["cj_jwl_error"]["pressure"]) < 0.10
    assert final["l1_pressure"] < 0.02  # 0.0066 measured; 0.034 at 126


def test_plane_detonator_at_the_end_lights_like_a_point(run_case_file):
    outdir, _ = run_case_file(
        "tnt_slab_1d.toml", ['detonators.0.kind="plane"', "detonators.0.normal=[1.0]"], max_steps=2
    )
    _, snaps = load_run(outdir)
    x = snaps[0]["position"][:, 0]
    assert np.allclose(snaps[0]["lighting_time"], x / 6930.0, rtol=1e-12)
