"""Regenerate the Sedov-Taylor validation of docs/sedov.md.

    python docs/scripts/sedov.py [--quick] [--large]

Runs cases/sedov_3d.toml (one octant, spacing 1/42: 9,261 particles) with fvsph and with
standard SPH, the same blast in the whole cube without mirror planes (74,088 particles), and
the octant at spacing 1/84 (74,088 particles); --large adds the octant at 1/126 (250,047
particles, about half an hour on 2 cores), --quick runs only the case as it is, --plot-only
redraws and re-tabulates the runs already in runs/sedov/. Writes
docs/figures/sedov_profile.png and docs/data/sedov.csv and prints the Markdown tables. Runs go
to runs/sedov/.
"""

import argparse
import csv
import json
import shutil
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from fvsph_cli.analysis.runs import load_run  # noqa: E402
from fvsph_cli.analysis.sedov import (  # noqa: E402
    sedov_metrics,
    sedov_setup,
    shell_profile,
    smoothed_density,
)
from fvsph_cli.case import dump_case, load_case  # noqa: E402
from fvsph_cli.simulate import run_case  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
RUNS = ROOT / "runs" / "sedov"
FIGS = ROOT / "docs" / "figures"
DATA = ROOT / "docs" / "data"
CASE = ROOT / "cases" / "sedov_3d.toml"

FULL_CUBE = [
    "domain.symmetry=[]",
    "bodies.0.shape.lo=[-0.5, -0.5, -0.5]",
    "deposits.0.energy=1.0",
]
RUNS_DEFAULT = {
    # tag: (label, overrides)
    "octant-42": ("octant, spacing 1/42 (the case)", []),
    "octant-42-standard": ("octant, 1/42, standard SPH", ['solver.method="standard"']),
    "cube-42": ("whole cube, 1/42, no mirrors", FULL_CUBE),
    "octant-84": ("octant, spacing 1/84", ["bodies.0.spacing=0.011904761904761904"]),
}
RUN_LARGE = {"octant-126": ("octant, spacing 1/126", ["bodies.0.spacing=0.007936507936507936"])}


def run(tag: str, overrides: list[str]) -> dict:
    outdir = RUNS / tag
    if outdir.exists():
        shutil.rmtree(outdir)
    case = load_case(CASE, overrides)
    summary = run_case(case, dump_case(case), outdir, verbosity=-1)
    print(
        f"{tag}: {summary['status']} {summary['reason']} ({summary['wall_s']:.1f} s, "
        f"{summary['steps']} steps)",
        file=sys.stderr,
    )
    return summary


def row(tag: str, label: str, summary: dict) -> dict:
    out = {
        "run": tag,
        "label": label,
        "method": summary["method"],
        "n_particles": summary["n_particles"],
        "status": summary["status"],
        "reason": summary["reason"],
        "steps": summary["steps"],
        "wall_s": round(summary["wall_s"], 2),
        "s_per_step": round(summary["wall_s"] / max(summary["steps"], 1), 4),
        "us_per_particle_step": round(
            1e6 * summary["wall_s"] / max(summary["steps"], 1) / summary["n_particles"], 3
        ),
        "mean_neighbours": round(summary["mean_neighbours"], 1),
        "dt_min": summary["dt_min"],
        "dt_max": summary["dt_max"],
        "energy_error": summary["energy"]["relative_error"],
        "threads": summary["threads"],
    }
    if summary["status"] == "done":
        case, snaps = load_run(RUNS / tag)
        m = sedov_metrics(snaps[-1], case)
        out.update(
            {k: m[k] for k in m if k.startswith(("shock", "peak", "l1", "h_at"))},
            time=m["time"],
        )
        out["history"] = [
            (s["time"], sedov_metrics(s, case)["shock_radius"]) for s in snaps if s["time"] > 0
        ]
    return out


def plot(rows: list[dict], png: Path) -> None:
    done = [r for r in rows if r["status"] == "done"]
    n_cols = 2 if len(done) + 1 > 2 else len(done) + 1
    n_rows = -(-(len(done) + 1) // n_cols)
    fig, axes = plt.subplots(n_rows, n_cols, figsize=(6.0 * n_cols, 4.6 * n_rows), squeeze=False)
    axes = axes.ravel()
    for ax in axes[len(done) + 1 :]:
        ax.set_visible(False)
    axes = axes[: len(done) + 1]
    for ax, r in zip(axes, done, strict=False):
        case, snaps = load_run(RUNS / r["run"])
        snap = snaps[-1]
        setup = sedov_setup(case)
        sol, t = setup.solution, snap["time"]
        rad = np.linalg.norm(snap["position"] - setup.centre, axis=1)
        big_r = float(sol.shock_radius(t))
        near = rad < 1.4 * big_r
        pick = np.nonzero(near)[0]
        if pick.size > 20_000:  # a readable, unbiased subsample of the scatter
            pick = np.random.default_rng(0).choice(pick, 20_000, replace=False)
        ax.plot(rad[pick], snap["density"][pick], ".", ms=1.0, color="0.65", rasterized=True)
        edges, mean, _ = shell_profile(rad, snap["density"], 0.5 * setup.spacing, 1.4 * big_r)
        centres = 0.5 * (edges[1:] + edges[:-1])
        ax.plot(centres, mean, "o-", ms=2.5, lw=1.0, color="C0", label="SPH, shell means")
        rr = np.linspace(1e-4, 1.4 * big_r, 1500)
        ax.plot(rr, sol.profile(rr, t)["rho"], "k-", lw=1.2, label="exact")
        ax.plot(
            centres,
            smoothed_density(sol, centres, t, r["h_at_shock"]),
            "--",
            color="C3",
            lw=1.0,
            label=f"exact, kernel-smoothed (h = {r['h_at_shock']:.4f} m)",
        )
        ax.axvline(big_r, color="k", lw=0.5, ls=":")
        ax.axvline(r["shock_radius"], color="C0", lw=0.8, ls=":")
        ax.set_title(
            f"{r['label']}\nN = {r['n_particles']:,}, R {100 * r['shock_radius_error']:+.1f} %",
            fontsize=9,
        )
        ax.set_xlabel("r (m)")
        ax.set_ylim(0, 4.3)
        ax.set_xlim(0, 1.4 * big_r)
    axes[0].set_ylabel("density (kg/m$^3$)")
    axes[0].legend(fontsize=7, loc="upper left")
    ax = axes[-1]
    for r in done:
        ts, rs = np.array(r["history"]).T
        ax.plot(ts, rs, "o-", ms=3, label=r["label"])
    tt = np.linspace(1e-4, 0.05, 200)
    ax.plot(tt, sol.shock_radius(tt), "k-", lw=1.0, label="exact 1.15167 (E t$^2$/$\\rho$)$^{1/5}$")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("shock radius (m)")
    ax.legend(fontsize=7)
    ax.set_title("shock radius against time", fontsize=9)
    fig.suptitle(f"Sedov-Taylor blast, gamma = 5/3, E = 1 J, rho = 1 kg/m$^3$, t = {t:g} s")
    fig.tight_layout()
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=130)
    plt.close(fig)


def write_csv(path: Path, rows: list[dict]) -> None:
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys and k != "history"]
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})


def print_tables(rows: list[dict]) -> None:
    print("| run | N | status | steps | wall s | s/step | us/(particle step) | neighbours |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        status = r["status"] if r["status"] == "done" else f"{r['status']}: {r['reason']}"
        print(
            f"| {r['label']} | {r['n_particles']:,} | {status} | {r['steps']} | {r['wall_s']:.0f} "
            f"| {r['s_per_step']:.3f} | {r['us_per_particle_step']:.2f} | {r['mean_neighbours']} |"
        )
    print()
    print(
        "| run | R exact | R (peak) | error | R (outer half height) | error | smoothed exact: "
        "R peak / outer | peak rho | L1 rho | L1 vs smoothed | energy error |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        if r["status"] != "done":
            continue
        print(
            f"| {r['label']} | {r['shock_radius_exact']:.4f} | {r['shock_radius']:.4f} "
            f"| {100 * r['shock_radius_error']:+.2f} % | {r['shock_radius_outer']:.4f} "
            f"| {100 * r['shock_radius_outer_error']:+.2f} % "
            f"| {r['shock_radius_smoothed_exact']:.4f} "
            f"/ {r['shock_radius_outer_smoothed_exact']:.4f} "
            f"| {r['peak_density']:.2f} | {r['l1_density']:.3f} | {r['l1_density_smoothed']:.3f} "
            f"| {r['energy_error']:.1e} |"
        )
    print()
    for r in rows:
        if r["status"] == "done":
            hist = ", ".join(f"{t:.2f}: {rs:.4f}" for t, rs in r["history"])
            print(f"- {r['label']}: R(t) = {hist}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="only the case as it is")
    ap.add_argument("--large", action="store_true", help="also the octant at spacing 1/126")
    ap.add_argument("--plot-only", action="store_true", help="reuse the runs in runs/sedov/")
    args = ap.parse_args()
    todo = dict(RUNS_DEFAULT)
    if args.quick:
        todo = {"octant-42": todo["octant-42"]}
    if args.large:
        todo.update(RUN_LARGE)
    if args.plot_only:
        todo = {tag: v for tag, v in todo.items() if (RUNS / tag / "summary.json").exists()}
        done = {tag: json.loads((RUNS / tag / "summary.json").read_text()) for tag in todo}
    else:
        done = {tag: run(tag, ov) for tag, (_, ov) in todo.items()}
    rows = [row(tag, label, done[tag]) for tag, (label, _) in todo.items()]
    plot(rows, FIGS / "sedov_profile.png")
    if not args.quick:
        write_csv(DATA / "sedov.csv", rows)
    print_tables(rows)


if __name__ == "__main__":
    main()
