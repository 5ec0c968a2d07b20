"""The command line: exit codes, error messages naming the key, every case runs a few steps."""

from pathlib import Path

import pytest
from click.testing import CliRunner

from fvsph_cli.cli import main

CASES = Path(__file__).resolve().parents[1] / "cases"


def invoke(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


# the full 3D charge (75,784 particles), the lined 3D quarter (88,963) and the 3D target
# (57,429) are the slow cases (a few steps 5-15 s each): their r-z twins run by default, and
# the reduced regression matrix runs their physics (the 3D target's through its charge's and
# its target's)
SLOW_CASES = ("shaped_charge_3d", "lined_charge_3d_quarter", "lined_charge_target_3d_quarter")
SHIPPED = [
    pytest.param(p, marks=pytest.mark.slow) if p.stem in SLOW_CASES else p
    for p in sorted(CASES.glob("*.toml"))
]


@pytest.mark.parametrize("case_file", SHIPPED, ids=lambda p: p.stem)
def test_every_case_runs_a_few_steps(case_file, tmp_path):
    res = invoke("run", case_file, "-o", tmp_path / "out", "--max-steps", 5, "-q")
    assert res.exit_code == 0, res.output
    assert (tmp_path / "out" / "summary.json").exists()
    assert (tmp_path / "out" / "snapshots" / "snap_000001.h5").exists()


@pytest.mark.parametrize("case_file", SHIPPED, ids=lambda p: p.stem)
def test_every_case_checks(case_file):
    res = invoke("check", case_file)
    assert res.exit_code == 0, res.output
    assert "particles:" in res.output


BAD_SETS = [
    ("solver.cfl=5.0", "solver.cfl"),
    ("solver.cfll=0.3", "did you mean 'cfl'"),
    ('solver.method="sph"', "solver.method"),
    ("solver.t_end=-1e-6", "solver.t_end"),
    ("solver.t_end=inf", "solver.t_end"),
    ("solver.h_factor=10.0", "solver.h_factor"),
    ("solver.viscosity={alpha = 1.0, beta = 2.0, gamma = 1.0}", "solver.viscosity.gamma"),
    ("bodies.0.particles=0", "bodies.0.particles"),
    ("bodies.0.spacing=0.0", "bodies.0.spacing"),
    ("bodies.0.spacing=-1e-3", "bodies.0.spacing"),
    ("bodies.3.spacing=1e-3", "bodies.3"),
    ('bodies.0.material="RDX"', "bodies.0.material"),
    ("bodies.0.v=[1.0, 2.0]", "bodies.0.v"),
    ("bodies.0.shape.x1=-1.0", "bodies.0.shape"),
    ("bodies.0.particles=100000000000000", "bodies.0.particles"),  # memory, before allocating
    ('bodies.0.subtract=[{kind = "segment", x0 = -1.0, x1 = 1.0}]', "bodies.0"),  # empty
    ("materials.TNT.D=nan", "materials.TNT.D"),
    ("materials.TNT.rho0=-5.0", "materials.TNT.rho0"),
    ('materials.TNT.eos="jwll"', "did you mean 'jwl'"),
    ("detonators.0.position=[0.0, 1.0]", "detonators.0.position"),
    ('detonators.0.kind="sphere"', "detonators.0.kind"),
    ("output.times=[1e-3]", "output.times"),
    ("output.every=0.0", "output.every"),
    ('output.formats=["vtk"]', "output.formats"),
    ("burn.ramp=-1.0", "burn.ramp"),
    ('domain.symmetry=["y"]', "domain.symmetry"),
    ("domain.dimension=4", "domain.dimension"),
    ("title=3", "title"),
    ("solver", "key.path=value"),
]


@pytest.fixture
def existing_outdir(tmp_path):
    """An output directory from an earlier run: bad input must leave it exactly as it is."""
    out = tmp_path / "out"
    (out / "snapshots").mkdir(parents=True)
    (out / "snapshots" / "snap_000000.h5").write_bytes(b"earlier run")
    (out / "summary.json").write_text("{}")
    return out


def _tree(path: Path) -> dict:
    return {p: p.read_bytes() for p in sorted(path.rglob("*")) if p.is_file()}


@pytest.mark.parametrize("override, fragment", BAD_SETS)
def test_bad_input_exits_2_naming_the_key(override, fragment, tmp_path, existing_outdir):
    fresh = tmp_path / "fresh"
    for out in (fresh, existing_outdir):
        before = _tree(out) if out.exists() else None
        res = invoke("run", CASES / "tnt_slab_1d.toml", "-o", out, "--set", override)
        assert res.exit_code == 2, res.output
        assert fragment in res.output
        assert "Traceback" not in res.output
        if before is None:
            assert not out.exists()  # bad input creates no output directory
        else:
            assert _tree(out) == before  # and damages none


def test_toml_syntax_error_names_the_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('title = "x"\n[solver\nt_end = 1\n')
    res = invoke("run", bad, "-o", tmp_path / "out")
    assert res.exit_code == 2
    assert "line 2" in res.output


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["run", "nope.toml"], "cannot read"),
        (["run", CASES / "tnt_slab_1d.toml", "--threads", 0], "--threads"),
        (["run", CASES / "tnt_slab_1d.toml", "--threads", 999], "--threads"),
        (["run", CASES / "tnt_slab_1d.toml", "--max-steps", 0], "--max-steps"),
        (["check", CASES / "tnt_slab_1d.toml", "--set", "solver.cfl=-1.0"], "solver.cfl"),
        (["frobnicate"], "No such command"),
    ],
)
def test_bad_arguments_exit_2(args, fragment, tmp_path):
    res = invoke(*args, "-o", tmp_path / "out") if args[0] == "run" else invoke(*args)
    assert res.exit_code == 2, res.output
    assert fragment in res.output
    assert not (tmp_path / "out").exists()


def test_run_info_compare_plot(tmp_path):
    out = tmp_path / "slab"
    assert (
        invoke(
            "run", CASES / "tnt_slab_1d.toml", "-o", out, "-q", "--set", "solver.t_end=3e-6"
        ).exit_code
        == 0
    )
    assert (out / "case.toml").exists() and (out / "log.txt").exists()
    res = invoke("info", out)
    assert res.exit_code == 0 and "done" in res.output
    res = invoke("compare", out)
    assert res.exit_code == 0 and "CJ (JWL)" in res.output and "L1" in res.output
    res = invoke("plot", out)
    assert res.exit_code == 0
    png = out / "fig2.png"
    assert png.exists() and png.read_bytes()[:4] == b"\x89PNG"


def test_resolved_case_reruns_identically(tmp_path):
    out = tmp_path / "a"
    assert invoke("run", CASES / "sod_1d.toml", "-o", out, "-q", "--max-steps", 20).exit_code == 0
    out2 = tmp_path / "b"
    assert invoke("run", out / "case.toml", "-o", out2, "-q", "--max-steps", 20).exit_code == 0
    assert (out / "case.toml").read_text() == (out2 / "case.toml").read_text()


def test_wall_clock_checkpoints(tmp_path):
    out = tmp_path / "wall"
    res = invoke(
        "run",
        CASES / "sod_1d.toml",
        "-o",
        out,
        "-q",
        "--max-steps",
        30,
        "--set",
        "output.checkpoint_every=100.0",
        "--set",
        "output.checkpoint_wall=1e-9",
    )
    assert res.exit_code == 0, res.output
    log = (out / "log.txt").read_text()
    assert log.count("checkpoint at") >= 30  # every step, by wall clock alone
    assert (out / "checkpoint.h5").exists() and (out / "checkpoint.prev.h5").exists()


def test_cut_plane_plot_of_a_2d_run(tmp_path):
    out = tmp_path / "c2d"
    res = invoke(
        "run",
        CASES / "shaped_charge_2d.toml",
        "-o",
        out,
        "-q",
        "--set",
        "bodies.0.spacing=4e-3",
        "--set",
        "solver.t_end=4e-6",
    )
    assert res.exit_code == 0, res.output
    png = tmp_path / "cut.png"
    res = invoke("plot", out, "--times", "2e-6,4e-6", "-o", png)
    assert res.exit_code == 0, res.output
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert invoke("plot", out, "--times", "soon").exit_code == 2
    fields = invoke("plot", out, "--fields", "pressure,burn_fraction", "-o", tmp_path / "f.png")
    assert fields.exit_code == 0, fields.output
    bad = invoke("plot", out, "--fields", "pressur")
    assert bad.exit_code == 2 and "allowed: density, pressure" in bad.output
    assert invoke("plot", out, "--plane", "xy").exit_code == 2
    table = invoke("compare", out)  # a 2D charge: maxima against the JWL CJ pressure
    assert table.exit_code == 0 and "| TNT | 21.00 |" in table.output, table.output


def test_a_new_run_replaces_the_old_runs_files_only_with_force(tmp_path):
    out = tmp_path / "again"
    assert invoke("run", CASES / "sod_1d.toml", "-o", out, "-q").exit_code == 0
    assert (out / "checkpoint.h5").exists()
    before = {p: p.stat().st_mtime_ns for p in out.rglob("*")}
    refused = invoke("run", CASES / "sod_1d.toml", "-o", out, "-q", "--max-steps", 1)
    assert refused.exit_code == 2 and "--force" in refused.output, refused.output
    assert {p: p.stat().st_mtime_ns for p in out.rglob("*")} == before  # nothing touched
    # the second run stops before its first checkpoint: nothing of the first may be left
    res = invoke(
        "run",
        CASES / "sod_1d.toml",
        "-o",
        out,
        "-q",
        "--force",
        "--max-steps",
        1,
        "--set",
        "output.checkpoint_wall=0.0",
        "--set",
        "output.checkpoint_every=0.19",
    )
    assert res.exit_code == 0
    snaps = sorted((out / "snapshots").glob("*.h5"))
    assert len(snaps) == 2  # t = 0 and the stop, not the first run's five
    assert not (out / "checkpoint.prev.h5").exists()


def test_check_estimates_the_steps_of_the_slab_within_a_factor_of_two(tmp_path):
    # the run takes 647 steps (docs/validation.md); the estimate uses the detonated dt
    res = invoke("check", CASES / "tnt_slab_1d.toml")
    lines = dict(line.strip().split(": ", 1) for line in res.output.splitlines()[1:])
    steps = int(next(v for k, v in lines.items() if k.startswith("estimated steps")))
    assert 647 / 2 < steps < 647 * 2
    assert lines["body 0 (TNT)"] == "126" and lines["symmetry"] == "none"
    assert any(k.startswith("estimated wall time") for k in lines)
    assert float(lines["estimated memory (MB)"]) > 0


def test_check_estimates_for_the_threads_asked_for():
    res = invoke("check", CASES / "petn_slab_1d.toml", "--threads", "1")
    assert res.exit_code == 0, res.output
    assert "(s, 1 threads," in res.output
