"""`fvsph warmup`: its built-in scenes are valid cases, each on the code path it names, and
a scene runs its few steps."""

import pytest
from click.testing import CliRunner

from fvsph_cli.case import load_case
from fvsph_cli.cli import main
from fvsph_cli.simulate import prepare
from fvsph_cli.warmup import FIRST, SCENES, STEPS, run_scene

# what each scene must exercise: (dimension, geometry, a solid, mirror images)
PATHS = {
    "slab": (1, "cartesian", False, False),
    "3d": (3, "cartesian", False, True),
    "rz": (2, "axisymmetric", False, False),
    "rz-metal": (2, "axisymmetric", True, False),
    "3d-metal": (3, "cartesian", True, True),
}


@pytest.mark.parametrize("name", list(SCENES))
def test_each_scene_is_a_small_case_on_its_path(tmp_path, name):
    case_file = tmp_path / f"{name}.toml"
    case_file.write_text(SCENES[name][1])
    case = load_case(case_file, [])
    state = prepare(case)
    dim, geometry, solid, images = PATHS[name]
    assert state.dim == dim and state.geometry.coordinates == geometry
    assert state.solid == solid
    assert bool(case["domain"].get("symmetry")) == images
    assert state.n < 2000  # one thread, seconds to run


def test_the_first_scene_runs_its_steps(tmp_path):
    run_scene(FIRST, "fvsph", tmp_path)
    import json

    summary = json.loads((tmp_path / f"{FIRST}-fvsph" / "summary.json").read_text())
    assert summary["steps"] == STEPS and summary["status"] in ("done", "stopped")
    # the solver's memory: at least the state's arrays (some 30 doubles a particle)
    assert 240.0 <= summary["solver_bytes_per_particle"] < 1e5


def test_the_command_is_listed():
    result = CliRunner().invoke(main, ["warmup", "--help"])
    assert result.exit_code == 0 and "--jobs" in result.output


@pytest.mark.slow
def test_warm_runs_every_scene_in_processes_of_their_own():
    from fvsph_cli.warmup import thread_counts, warm

    lines = []
    assert warm(jobs=2, report=lines.append)
    # every scene on one thread (the serial twins) and, with two cores, on two
    assert len(lines) == len(SCENES) * len(thread_counts())
    assert not any("failed" in line for line in lines)


def test_warmup_compiles_the_parallel_code_where_runs_would_use_it(monkeypatch):
    from fvsph_cli import warmup

    monkeypatch.setattr("fvsph_cli.threads.usable_cores", lambda: 1)
    assert warmup.thread_counts() == (1,)
    monkeypatch.setattr("fvsph_cli.threads.usable_cores", lambda: 4)
    monkeypatch.setattr("numba.config.NUMBA_NUM_THREADS", 4)
    assert warmup.thread_counts() == (1, 2)
    monkeypatch.setattr("numba.config.NUMBA_NUM_THREADS", 1)  # runs can have one thread only
    assert warmup.thread_counts() == (1,)
