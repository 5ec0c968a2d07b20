"""Speed against accuracy (`make chart`): run cases/sweeps/slab_speed_accuracy.toml (skipping
points already done), write docs/data/speed_accuracy.csv and draw error against wall time,
one line per method, the Pareto front (no other run both cheaper and more accurate) marked.

    python docs/scripts/speed_accuracy.py [--workers N]
"""

import argparse
import csv
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from fvsph_cli.sweep import load_sweep, run_sweep  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
SWEEP = ROOT / "cases" / "sweeps" / "slab_speed_accuracy.toml"
COLUMNS = ("method", "n_particles", "wall_s", "l1_pressure", "peak_pressure_error", "outcome",
           "outcome_reason", "steps")  # fmt: skip
METRICS = (("l1_pressure", "L1 pressure error"), ("peak_pressure_error", "|max p / p_CJ − 1|"))


def pareto(points: list[tuple[float, float]]) -> list[int]:
    """Indices of the points no other point beats in both coordinates (lower is better)."""
    return [
        i for i, (a, b) in enumerate(points)
        if not any(c <= a and d <= b and (c, d) != (a, b) for c, d in points)
    ]  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    args = ap.parse_args()
    sweep = load_sweep(SWEEP, ROOT / "runs" / "sweeps" / "slab_speed_accuracy")
    rows = run_sweep(sweep, args.workers)
    table = [{"method": r["solver.method"], **{k: r.get(k) for k in COLUMNS[1:]}} for r in rows]
    out = ROOT / "docs" / "data" / "speed_accuracy.csv"
    with open(out, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(table)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    ok = [r for r in table if r["outcome"] != "failed"]
    for ax, (key, label) in zip(axes, METRICS, strict=True):
        for method in sorted({r["method"] for r in table}):
            mine = sorted((r for r in ok if r["method"] == method), key=lambda r: r["wall_s"])
            ax.plot([r["wall_s"] for r in mine], [abs(r[key]) for r in mine], "o-", label=method)
            for r in mine:
                ax.annotate(str(r["n_particles"]), (r["wall_s"], abs(r[key])), fontsize=7,
                            xytext=(3, 3), textcoords="offset points")  # fmt: skip
        pts = [(r["wall_s"], abs(r[key])) for r in ok]
        front = sorted((pts[i] for i in pareto(pts)), key=lambda p: p[0])
        ax.step([p[0] for p in front], [p[1] for p in front], "k--", where="post", lw=0.8,
                label="Pareto front")  # fmt: skip
        ax.set(xscale="log", yscale="log", xlabel="wall time of the run (s, 1 thread)",
               ylabel=label, title=f"TNT slab to 14 µs: {label}")  # fmt: skip
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    png = ROOT / "docs" / "figures" / "speed_accuracy_slab.png"
    fig.savefig(png, dpi=120)
    print(f"wrote {out} and {png}")


if __name__ == "__main__":
    main()
