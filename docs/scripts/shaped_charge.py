"""Regenerate docs/shaped-charge.md's numbers and figures: the paper's conical shaped charge,
full and quarter, standard and fvsph, and the planar (2D) charge.

    python docs/scripts/shaped_charge.py [--only full|quarter|2d ...]

Writes docs/data/shaped_charge.csv and docs/figures/cut_*.png; runs go to runs/shaped_charge/.
"""

import argparse
import csv
import json
import shutil
import sys
from pathlib import Path

from fvsph_cli.analysis.cutplane import charge_maxima, plot_cut
from fvsph_cli.analysis.runs import load_run
from fvsph_cli.case import dump_case, load_case
from fvsph_cli.simulate import run_case

ROOT = Path(__file__).resolve().parents[2]
RUNS = ROOT / "runs" / "shaped_charge"
TIMES = (14.4e-6, 21.6e-6)
CASES = {"full": "shaped_charge_3d.toml", "quarter": "shaped_charge_3d_quarter.toml",
         "2d": "shaped_charge_2d.toml"}  # fmt: skip


def run_one(geometry: str, method: str, rerun: bool = True) -> list[dict]:
    tag = f"{geometry}_{method}"
    outdir = RUNS / tag
    if rerun:
        if outdir.exists():
            shutil.rmtree(outdir)
        case = load_case(ROOT / "cases" / CASES[geometry], [f'solver.method="{method}"'])
        summary = run_case(case, dump_case(case), outdir, verbosity=-1)
        print(
            f"{tag}: {summary['status']} {summary['reason']}, {summary['n_particles']} "
            f"particles, {summary['steps']} steps, {summary['wall_s']:.1f} s",
            file=sys.stderr,
        )
    summary = json.loads((outdir / "summary.json").read_text())
    case, snaps = load_run(outdir)
    rows = []
    for t in TIMES:
        snap = min(snaps, key=lambda s, t=t: abs(s["time"] - t))
        m = charge_maxima(snap, case)
        rows.append(
            {
                "geometry": geometry,
                "method": method,
                "n_particles": summary["n_particles"],
                "status": summary["status"],
                "steps": summary["steps"],
                "wall_s": round(summary["wall_s"], 1),
                "mean_neighbours": round(summary["mean_neighbours"], 1),
                "energy_error": summary["energy"]["relative_error"],
                **m,
            }
        )
    plot_cut(outdir, ROOT / "docs" / "figures" / f"cut_{tag}.png", list(TIMES))
    return rows


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", nargs="*", choices=list(CASES), default=list(CASES))
    ap.add_argument(
        "--from-runs",
        action="store_true",
        help="tables and figures from the runs already in runs/shaped_charge/",
    )
    args = ap.parse_args()
    rows = []
    for geometry in args.only:
        for method in ("fvsph", "standard"):
            rows += run_one(geometry, method, rerun=not args.from_runs)
    out = ROOT / "docs" / "data" / "shaped_charge.csv"
    with out.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(
        "| geometry | method | N | t (µs) | max ρ (kg/m³) | max speed (km/s) | max p (GPa) "
        "| on axis: ρ | speed | p | fastest at r (mm) | steps | wall s |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['geometry']} | {r['method']} | {r['n_particles']} | {r['time'] * 1e6:.1f} "
            f"| {r['max_density']:.0f} | {r['max_speed'] / 1e3:.2f} "
            f"| {r['max_pressure'] / 1e9:.2f} | {r['axis_max_density']:.0f} "
            f"| {r['axis_max_speed'] / 1e3:.2f} | {r['axis_max_pressure'] / 1e9:.2f} "
            f"| {r['fastest_radius'] * 1e3:.1f} | {r['steps']} | {r['wall_s']} |"
        )


if __name__ == "__main__":
    main()
