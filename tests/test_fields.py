"""The field table: one entry makes a field part of the state, the checkpoint, the snapshot,
its ParaView attributes, the mirror ghosts and the leapfrog. Shown with a stress tensor, the
field the solids issue needs, added here as one entry (not in the shipped table)."""

from pathlib import Path

import h5py
import numpy as np
import pytest

from fvsph_cli.case import load_case
from fvsph_cli.fields import FIELDS, Field, ghost_fields, kicked_fields, snapshot_fields
from fvsph_cli.io.checkpoint import read_checkpoint, restore_state, write_checkpoint
from fvsph_cli.io.paraview import ParaViewIndex
from fvsph_cli.io.snapshot import write_snapshot
from fvsph_cli.solver.evaluate import Evaluator
from fvsph_cli.solver.ghosts import reflection_signs
from fvsph_cli.solver.integrate import leapfrog_step
from fvsph_cli.solver.state import build_state

CASES = Path(__file__).resolve().parents[1] / "cases"
STRESS = (
    Field(
        "stress", 2, "Pa", "stress", "evolved", snapshot="stress", mirror="tensor", rate="dstress"
    ),
    Field("dstress", 2, "Pa/s", "stress rate", "rate"),
)
WITH_STRESS = FIELDS + STRESS


def test_the_shipped_table_is_the_output_contract():
    names = [f.name for f in FIELDS]
    assert len(names) == len(set(names))
    assert [f.snapshot for f in snapshot_fields()] == [
        "position", "velocity", "density", "pressure", "internal_energy", "smoothing_length",
        "mass", "burn_fraction", "lighting_time", "id",
    ]  # fmt: skip
    assert [f.name for f in kicked_fields()] == ["rho", "u", "h"]
    assert {f.name for f in ghost_fields()} == {"x", "v", "rho", "p", "u", "h", "m", "cs"}


@pytest.mark.parametrize(
    "bad",
    [
        dict(rank=1, mirror="scalar"),  # a vector copied like a scalar
        dict(rank=0, mirror="", kind="evolved"),  # evolved without a rate
        dict(rank=0, mirror="scalar", dtype=np.int64),  # ghosts carry float64 only
        dict(rank=0, mirror="", kind="other"),
    ],
)
def test_inconsistent_entries_are_refused(bad):
    with pytest.raises(ValueError):
        Field(**{"name": "q", "unit": "1", "doc": "", "kind": "derived", **bad})


@pytest.fixture
def quarter_state():
    """A coarse quarter charge (two mirror planes) with the stress field and a random stress."""
    case = load_case(CASES / "shaped_charge_3d_quarter.toml", ["bodies.0.particles=300"])
    state = build_state(case, WITH_STRESS)
    rng = np.random.default_rng(7)
    state.stress[:] = rng.normal(size=state.stress.shape)
    return case, state


def test_one_entry_gives_the_state_its_array(quarter_state):
    _, state = quarter_state
    assert state.stress.shape == (state.n, 3, 3) and state.dstress.shape == (state.n, 3, 3)


def test_ghosts_carry_the_tensor_reflected(quarter_state):
    case, state = quarter_state
    arrays, _, perm = Evaluator(case, WITH_STRESS).extended(state)
    src, refl = perm[arrays["ghost_src"]], arrays["ghost_refl"]
    assert set(refl) == {1, 2, 3}  # across x, across y, and the corner
    axes = np.array([0, 1])
    ghosts = arrays["stress"][state.n :]
    for g in range(ghosts.shape[0]):
        s = np.array(reflection_signs(refl[g], axes))
        assert np.array_equal(ghosts[g], np.outer(s, s) * state.stress[src[g]])
    assert np.array_equal(arrays["stress"][: state.n], state.stress[perm])


def test_checkpoint_snapshot_and_paraview_carry_it(quarter_state, tmp_path):
    case, state = quarter_state
    write_checkpoint(tmp_path, state, {"note": "test"})
    arrays, attrs = read_checkpoint(tmp_path)
    fresh = build_state(case, WITH_STRESS)
    restore_state(fresh, arrays, attrs)
    assert np.array_equal(fresh.stress, state.stress)
    snap = tmp_path / "snapshots" / "snap_000000.h5"
    snap.parent.mkdir()
    write_snapshot(snap, state)
    with h5py.File(snap) as f:
        assert np.array_equal(f["particles/stress"][...], state.stress.reshape(state.n, 9))
    index = ParaViewIndex(tmp_path, ["xdmf"])
    index.add(snap, state)
    xdmf = (tmp_path / "particles.xdmf").read_text()
    assert 'Attribute Name="stress" AttributeType="Tensor"' in xdmf
    assert 'Attribute Name="velocity" AttributeType="Vector"' in xdmf


def test_the_leapfrog_integrates_it_with_its_rate(quarter_state):
    case, state = quarter_state
    evaluate = Evaluator(case, WITH_STRESS)
    evaluate(state)
    assert np.all(state.dstress == 0.0)  # no method sets it yet: the evaluation gives zero
    state.dstress[:] = 1e9  # the rate at the start of the step
    before = state.stress.copy()
    leapfrog_step(state, 1e-9, evaluate)
    # first half kick with the rate set, second with the evaluation's (zero): + 1e9 dt / 2
    assert np.allclose(state.stress, before + 0.5, rtol=0.0, atol=1e-12)
    assert np.all(state.dstress == 0.0)
