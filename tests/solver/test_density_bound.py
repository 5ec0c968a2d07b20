"""solver.density_bound (solver/evaluate.py): the integrated density tied back to the
particles' positions where it has drifted far below them; off by default."""

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from fvsph_cli.analysis.compare import run_metrics
from fvsph_cli.case import load_case, loads_case
from fvsph_cli.case.errors import CaseError
from fvsph_cli.cli import main
from fvsph_cli.io.snapshot import read_snapshot, snapshot_paths
from fvsph_cli.simulate import prepare
from fvsph_cli.solver.evaluate import FULL_NEIGHBOURHOOD_OFFSET, Evaluator

CASES = Path(__file__).resolve().parents[2] / "cases"


def test_refusal_names_the_key():
    with pytest.raises(CaseError, match="must exceed 1") as err:
        load_case(CASES / "sod_1d.toml", ["solver.density_bound=1.0"])
    assert err.value.path == "solver.density_bound"


def test_gradh_sums_its_density_and_has_nothing_to_bound(run_case_file):
    _, summary = run_case_file("sod_1d.toml", ['solver.method="gradh"',
                                               "solver.density_bound=3"])  # fmt: skip
    assert summary["status"] == "done"
    assert summary["density_bound_resets"] == 0


def test_sod_contact_particle_is_reset(run_case_file):
    """fvsph's Sod (mass form): one particle at the contact ends at rho 0.04 where the exact
    state is 0.265, its summed density 7 times its integrated one; the bound resets it once,
    and L1 of the density falls from 0.0233 to 0.0118 (measured); energy as before."""
    outdir, summary = run_case_file("sod_1d.toml", ["solver.density_bound=3"])
    assert summary["status"] == "done"
    assert 1 <= summary["density_bound_resets"] <= 3, summary["density_bound_resets"]
    assert run_metrics(outdir)["final"]["l1_density"] < 0.014
    assert abs(summary["energy"]["relative_error"]) < 1e-5


def test_bound_not_reached_changes_nothing(run_case_file):
    """The TNT slab's ratio stays below 1.03 (measured): with the bound on, the run is the
    same to the last bit, and no particle is reset."""
    plain, _ = run_case_file("tnt_slab_1d.toml", tag="plain")
    bounded, summary = run_case_file("tnt_slab_1d.toml", ["solver.density_bound=3"],
                                     tag="bounded")  # fmt: skip
    assert summary["density_bound_resets"] == 0
    a = read_snapshot(snapshot_paths(plain)[-1])
    b = read_snapshot(snapshot_paths(bounded)[-1])
    for name in ("position", "velocity", "density", "internal_energy", "smoothing_length"):
        assert np.array_equal(a[name], b[name]), name


def test_a_density_jump_of_unequal_masses_reads_as_a_deficit():
    """The documented limit: the positions' density sums masses whatever the material, so at
    Sod's contact with equal spacing (masses 8 to 1) the light particle next to it reads
    2.96 times its density at rest; a bound of 3 leaves it, a smaller one would reset it."""
    case = load_case(CASES / "sod_1d.toml", ["bodies.1.spacing=0.0025",
                                             "solver.density_bound=1e9"])  # fmt: skip
    state = prepare(case)
    evaluate = Evaluator(case)
    evaluate(state)
    ratio = evaluate.ws.get("summed_ratio_state", state.n)
    light = state.x[:, 0] > 0.0
    assert 2.9 < ratio[light].max() < 3.0, ratio[light].max()
    assert abs(ratio[~light & (state.x[:, 0] < -0.1)].mean() - 1.0) < 0.01  # full kernels


TWO_GASES = """
[domain]
dimension = 1
[materials.heavy]
eos = "ideal_gas"
gamma = 1.4
[materials.light]
eos = "ideal_gas"
gamma = 1.4
[[bodies]]
material = "heavy"
shape = { kind = "segment", x0 = -0.2, x1 = 0.0 }
spacing = 0.0025
rho = 1.0
p = 1.0
[[bodies]]
material = "light"
shape = { kind = "segment", x0 = 0.0, x1 = 0.2 }
spacing = 0.0025
rho = 0.125
p = 1.0
[solver]
density_bound = 1e9
t_end = 1e-3
"""


def test_a_jump_between_materials_is_no_deficit():
    """The sum runs over the particle's own material: where the light gas is another material
    (issue 16's explosive against metal), its side of the jump reads a one-sided kernel
    (below 1), not the 2.96 of the same jump within one material."""
    case = loads_case(TWO_GASES, [])
    state = prepare(case)
    evaluate = Evaluator(case)
    evaluate(state)
    ratio = evaluate.ws.get("summed_ratio_state", state.n)
    assert ratio[np.abs(state.x[:, 0]) < 0.01].max() < 1.01, ratio.max()
    assert ratio[(state.x[:, 0] < 0.18) & (state.x[:, 0] > -0.18)].min() > 0.7
    # and to density_bound_below the interface is a free surface: its own material's
    # centroid lies off centre wherever the ratio is below 0.95, so nothing is reset there
    offset = evaluate.ws.get("summed_offset_state", state.n)
    thin = ratio < 0.95
    assert thin.sum() >= 2 and offset[thin].min() > FULL_NEIGHBOURHOOD_OFFSET, offset[thin]


# --------------------------------------------------------------------------- the other side

BLOCK = """
[domain]
dimension = 2
geometry = "GEOMETRY"
[materials.gas]
eos = "ideal_gas"
gamma = 1.4
[[bodies]]
material = "gas"
shape = { kind = "rectangle", lo = [0.0, 0.0], hi = [0.1, 0.1] }
spacing = 0.005
lattice = "LATTICE"
rho = 1.0
p = 1e-6
[solver]
method = "fvsph"
continuity = "volume"
density_bound_below = 0.95
t_end = 2.0
max_steps = 30
"""


def test_below_refusal_names_the_key():
    with pytest.raises(CaseError, match="must be at most 0.95") as err:
        load_case(CASES / "sedov_rz.toml", ["solver.density_bound_below=0.96"])
    assert err.value.path == "solver.density_bound_below"


@pytest.mark.parametrize("geometry", ["cartesian", "axisymmetric"])
@pytest.mark.parametrize("lattice", ["cubic", "hcp"])
def test_below_leaves_a_free_surface_alone(tmp_path, geometry, lattice):
    """A gas block at rest with free surfaces on every side but the axis: its outer row reads
    0.53-0.73 of its density from the positions (a one-sided kernel) with its centroid 0.28 h
    off, the next row 0.975 at 0.04 h (square lattice) or 0.947 at 0.07 h (hexagonal;
    measured): where the ratio is below 0.95 the centroid is more than 0.05 h off, so nothing
    is reset and the run ends as without the bound, bit for bit. Without the centroid's test
    the outer row would be reset to the kernel's deficit."""
    text = BLOCK.replace("GEOMETRY", geometry).replace("LATTICE", lattice)
    case = loads_case(text)
    state = prepare(case)
    evaluate = Evaluator(case)
    evaluate(state)
    ratio = evaluate.ws.get("summed_ratio_state", state.n)
    offset = evaluate.ws.get("summed_offset_state", state.n)
    thin = ratio < 0.95
    assert thin.sum() >= 20  # the outer row
    assert offset[thin].min() > FULL_NEIGHBOURHOOD_OFFSET, offset[thin].min()
    assert (1.0 - ratio[offset < FULL_NEIGHBOURHOOD_OFFSET]).max() < 0.03  # the next row
    outdir, summary = _run_text(tmp_path, text, "bounded")
    plain, _ = _run_text(tmp_path, text.replace("density_bound_below = 0.95", ""), "plain")
    assert summary["density_bound_resets"] == 0
    a = read_snapshot(snapshot_paths(plain)[-1])
    b = read_snapshot(snapshot_paths(outdir)[-1])
    for name in ("position", "velocity", "density", "internal_energy", "smoothing_length"):
        assert np.array_equal(a[name], b[name]), name


def _run_text(tmp_path: Path, text: str, tag: str) -> tuple[Path, dict]:
    path = tmp_path / f"{tag}.toml"
    path.write_text(text)
    outdir = tmp_path / tag
    result = CliRunner().invoke(main, ["run", str(path), "-o", str(outdir), "--quiet"])
    assert result.exit_code == 0, result.output
    return outdir, json.loads((outdir / "summary.json").read_text())


def test_which_particles_each_side_resets():
    """apply_density_bound: above `bound` always (0: never); below `below` only where the
    centroid is within FULL_NEIGHBOURHOOD_OFFSET h; rho takes the ratio, h rho^(1/d) kept."""
    from fvsph_cli.solver.evaluate import apply_density_bound

    ratio = np.array([4.0, 0.5, 0.5, 0.99, 1.0])
    offset = np.array([0.0, 0.01, 0.3, 0.0, 0.0])
    for bound, below, reset in [(3.0, 0.95, [0, 1]), (0.0, 0.95, [1]), (3.0, 0.0, [0]),
                                (0.0, 0.0, [])]:  # fmt: skip
        rho, h = np.ones(5), np.full(5, 0.1)
        count = apply_density_bound(5, ratio, offset, bound, below, 2, rho, h)
        assert count == len(reset)
        expected = np.ones(5)
        expected[reset] = ratio[reset]
        assert np.array_equal(rho, expected)
        assert np.allclose(h * rho**0.5, 0.1)


@pytest.mark.slow
def test_below_brings_the_rz_blast_interior_to_the_exact_profile(run_case_file):
    """cases/sedov_rz.toml at 0.01 to t = 0.03 (2,511 rings): without the bound the hot
    interior's integrated density drifts above the rings' positions and the profile behind
    the shock is 13-15 % off the exact one (axis and off it), the axis 10 % off the rest and
    its gas 7.5 % behind where the exact flow carries it; with 0.95 (217 resets, measured):
    3.9 and 7.7 % off the exact profile, 3.8 % off the rest, 5.2 % behind. Energy the same."""
    runs = {}
    for below in (0.0, 0.95):
        outdir, summary = run_case_file("sedov_rz.toml", ["bodies.0.spacing=0.01",
                                        "solver.t_end=0.03", "output.every=0.03",
                                        f"solver.density_bound_below={below}"],
                                        tag=f"below{below:g}")  # fmt: skip
        runs[below] = (run_metrics(outdir)["final"], summary)
    (plain, plain_summary), (bounded, summary) = runs[0.0], runs[0.95]
    assert plain_summary["density_bound_resets"] == 0 and summary["density_bound_resets"] > 50
    assert plain["off_axis_vs_exact"] > 0.1 and bounded["off_axis_vs_exact"] < 0.06
    assert plain["axis_vs_exact"] > 0.12 and bounded["axis_vs_exact"] < 0.1
    assert bounded["axis_vs_off_axis"] < 0.05 < plain["axis_vs_off_axis"]
    assert bounded["axis_position_error"] > plain["axis_position_error"] + 0.015
    assert abs(summary["energy"]["relative_error"]) < 1e-4
