"""Rows of the committed docs/data tables re-run to the same outcome and errors (within 1 %):
the tables in the docs are what the committed code computes. A stable, a degraded and a
failed row of the stability map, and rows of both speed-accuracy charts."""

from pathlib import Path

import pytest

from fvsph_cli.reproduce import differences, read_rows, rerun

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "data"


def pick(table: str, **match) -> dict:
    rows = [r for r in read_rows(DATA / table) if all(r[k] == v for k, v in match.items())]
    assert len(rows) == 1, (table, match)
    return rows[0]


ROWS = {
    "stable": ("stability.csv", {"method": "gradh", "parameter": "h_factor", "value": "1.0"}),
    "degraded": ("stability.csv", {"method": "fvsph", "parameter": "resolution", "value": "16"}),
    "failed": (
        "stability.csv",
        {"method": "fvsph", "parameter": "programmed", "value": "1024"},
    ),
    "slab chart": ("speed_accuracy.csv", {"method": "standard", "n_particles": "64"}),
    "sod chart": ("speed_accuracy_sod.csv", {"method": "gradh", "n_particles": "112"}),
}


STABILITY_ROWS = ("stable", "degraded", "failed")  # slow: make test-all


@pytest.mark.parametrize(
    "name",
    [pytest.param(n, marks=pytest.mark.slow) if n in STABILITY_ROWS else n for n in ROWS],
)
def test_a_table_row_reproduces(name):
    table, match = ROWS[name]
    row = pick(table, **match)
    if name in STABILITY_ROWS:
        assert row["outcome"] == name
    assert differences(row, rerun(row, ROOT)) == []
