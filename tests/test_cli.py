"""The command line: exit codes, error messages naming the key, every case runs a few steps."""

from pathlib import Path

import pytest
from click.testing import CliRunner

from fvsph_cli.cli import main

CASES = Path(__file__).resolve().parents[1] / "cases"


def invoke(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


@pytest.mark.parametrize("case_file", sorted(CASES.glob("*.toml")), ids=lambda p: p.stem)
def test_every_case_runs_a_few_steps(case_file, tmp_path):
    res = invoke("run", case_file, "-o", tmp_path / "out", "--max-steps", 5, "-q")
    assert res.exit_code == 0, res.output
    assert (tmp_path / "out" / "summary.json").exists()
    assert (tmp_path / "out" / "snapshots" / "snap_000001.h5").exists()


@pytest.mark.parametrize("case_file", sorted(CASES.glob("*.toml")), ids=lambda p: p.stem)
def test_every_case_checks(case_file):
    res = invoke("check", case_file)
    assert res.exit_code == 0, res.output
    assert "particles:" in res.output


BAD_SETS = [
    ("solver.cfl=5.0", "solver.cfl"),
    ("solver.cfll=0.3", "did you mean 'cfl'"),
    ('solver.method="sph"', "solver.method"),
    ("bodies.0.particles=0", "bodies.0.particles"),
    ("bodies.3.spacing=1e-3", "bodies.3"),
    ('bodies.0.material="RDX"', "bodies.0.material"),
    ("materials.TNT.D=nan", "materials.TNT.D"),
    ("detonators.0.position=[0.0, 1.0]", "detonators.0.position"),
    ("output.times=[1e-3]", "output.times"),
    ('domain.symmetry=["y"]', "domain.symmetry"),
]


@pytest.mark.parametrize("override, fragment", BAD_SETS)
def test_bad_input_exits_2_naming_the_key(override, fragment, tmp_path):
    out = tmp_path / "out"
    res = invoke("run", CASES / "tnt_slab_1d.toml", "-o", out, "--set", override)
    assert res.exit_code == 2
    assert fragment in res.output
    assert "Traceback" not in res.output
    assert not out.exists()  # bad input creates no output directory


def test_toml_syntax_error_names_the_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('title = "x"\n[solver\nt_end = 1\n')
    res = invoke("run", bad, "-o", tmp_path / "out")
    assert res.exit_code == 2
    assert "line 2" in res.output


def test_missing_file_and_bad_arguments(tmp_path):
    assert invoke("run", tmp_path / "nope.toml").exit_code == 2
    assert invoke("run", CASES / "tnt_slab_1d.toml", "--threads", 0).exit_code == 2
    assert invoke("run", CASES / "tnt_slab_1d.toml", "--max-steps", 0).exit_code == 2
    assert invoke("frobnicate").exit_code == 2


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
