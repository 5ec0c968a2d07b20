"""Shared helpers: run a case file (with --set overrides) into a temporary directory."""

from pathlib import Path

import pytest

from fvsph_cli.case import dump_case, load_case
from fvsph_cli.simulate import run_case

CASES = Path(__file__).resolve().parents[1] / "cases"
# DESIGN §3.3: every snapshot field, names exactly so (written out here, not imported, so that
# the tests check the contract rather than the code's own list)
_SNAPSHOT_FIELDS = frozenset(
    {
        "position",
        "velocity",
        "density",
        "pressure",
        "internal_energy",
        "smoothing_length",
        "mass",
        "burn_fraction",
        "lighting_time",
        "id",
    }
)


@pytest.fixture
def run_case_file(tmp_path):
    def _run(name: str, overrides=(), max_steps=None, tag="run"):
        case = load_case(CASES / name, list(overrides))
        outdir = tmp_path / tag
        summary = run_case(case, dump_case(case), outdir, max_steps=max_steps, verbosity=-1)
        return outdir, summary

    return _run


@pytest.fixture
def snapshot_fields():
    """The contract's snapshot field names (DESIGN §3.3)."""
    return _SNAPSHOT_FIELDS
