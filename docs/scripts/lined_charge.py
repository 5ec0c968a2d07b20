"""Regenerate the measurements of docs/lined-charge.md.

    python docs/scripts/lined_charge.py [rz] [quarter] [target] [target_3d] ... [--plot-only]

rz:      cases/lined_charge_rz.toml (the paper's charge with a 2 mm copper liner) to 40 us at
         spacings 1, 0.7 and 0.5 mm (the liner 2, 3 and 4 layers), and the unlined charge
         (cases/shaped_charge_rz.toml) at 0.7 mm to 40 us beside it: the jet's tip, mass and
         energy, element by element against the steady and PER theory (analysis/per.py),
         energy conservation and wall time; docs/data/lined_charge.csv,
         docs/data/lined_charge_elements.csv, docs/figures/lined_charge_*.png (about 15
         minutes on one core).
quarter: cases/lined_charge_3d_quarter.toml (standard, 1.2 mm; and fvsph in the volume
         form) and the r-z case at 1.2 mm
         with standard and with fvsph (the liner 2 layers in all) to 40 us: the 3D quarter
         against r-z at matched spacing; docs/data/lined_charge_quarter*.csv (about an hour
         on 2 cores).
mixed:   the r-z case (standard and fvsph) at the 3D target case's spacings (explosive 2.4 mm,
         liner 0.67 mm) against that case's 3D jet at 40 us (run target_3d first);
         docs/data/lined_charge_quarter_mixed.csv (about 4 minutes a run on one core).
target:  cases/lined_charge_target_rz.toml (1 mm, fvsph) with the 4340 target's face at 80
         mm and at 40 mm (to 150 us), and cases/lined_charge_cased_rz.toml (the
         0.7 mm charge in a 5 mm steel case, to 40 us): the penetration against the stretching
         jet's hydrodynamic estimate, the cased jet beside the bare one;
         docs/data/lined_charge_target.csv, docs/data/lined_charge_cased.csv,
         docs/figures/lined_charge_target.png (about 30 minutes, each run on one core).
target_3d: cases/lined_charge_target_3d_quarter.toml (the 3D quarter, the explosive at 2.4 mm,
         the liner at 0.67 mm, 3 layers, standard, solver.h_max = 3) with the target's face
         at 40 and 80 mm, to 75 us; at 40 mm without the h cap; with the liner at 1.2 mm
         (2 layers, no cap) at 40 and 80 mm and with the target's strength off: the
         penetration in 3D against the same estimate; docs/data/lined_charge_target_3d.csv,
         docs/figures/lined_charge_target_3d.png (about 100 minutes a refined run on one
         core, 30 minutes a 1.2 mm one).
rod:     cases/rod_penetration_rz.toml (a copper rod at 6 km/s into 4340) at 0.5, 0.25 and
         0.177 mm, and at 0.25 mm without strength: the steady penetration rate against
         Bernoulli's; docs/data/rod_penetration.csv (about 12 minutes).
liner:   the 0.7 mm r-z case with the liner alone refined, 0.5, 0.35, 0.25 and 0.177 mm (4 to
         11 layers), to 40 us: the jet's core on the axis and the tip's convergence;
         docs/data/lined_charge_liner.csv (about 40 minutes on one core).
collapse: the 0.7 mm r-z case with a snapshot every 0.5 us to 25 us: each element's collapse
         speed against Gurney's; docs/data/lined_charge_collapse.csv (about 3 minutes).
spray:   the 0.7 mm r-z case with its liner at 0.5 mm to 30 us, as shipped and with one
         setting changed each (no strength, viscosity x2, h_factor 1.6, a spall pressure): the
         jet's radius and radial speed; and the radius against time of the quarter and r-z
         runs above (rerun quarter and liner first); docs/data/lined_charge_spray*.csv,
         docs/figures/lined_charge_spray.png (about 12 minutes on one core).
Runs go to runs/lined_charge/; --plot-only rereads them.
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from fvsph_cli.analysis.compare import run_metrics  # noqa: E402
from fvsph_cli.analysis.runs import initial_bodies, load_run  # noqa: E402
from fvsph_cli.case import dump_case, load_case  # noqa: E402
from fvsph_cli.io.snapshot import read_snapshot, snapshot_paths  # noqa: E402
from fvsph_cli.simulate import run_case  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
RUNS = ROOT / "runs" / "lined_charge"
DATA = ROOT / "docs" / "data"
FIGURES = ROOT / "docs" / "figures"
RZ = ROOT / "cases" / "lined_charge_rz.toml"
QUARTER = ROOT / "cases" / "lined_charge_3d_quarter.toml"
UNLINED = ROOT / "cases" / "shaped_charge_rz.toml"
TARGET = ROOT / "cases" / "lined_charge_target_rz.toml"
CASED = ROOT / "cases" / "lined_charge_cased_rz.toml"
ROD = ROOT / "cases" / "rod_penetration_rz.toml"
# the target's face 40 mm from the charge's, as far back as the shipped 80 mm one is deep
STANDOFF_40 = ["bodies.2.shape.lo=[0.0, -0.34]", "bodies.2.shape.hi=[0.04, -0.04]"]
TARGET_3D = ROOT / "cases" / "lined_charge_target_3d_quarter.toml"
STANDOFF_80_3D = ["bodies.2.shape.base=[0.0, 0.0, -0.2]"]
RZ_SPACINGS = (1e-3, 7e-4, 5e-4)
MATCHED = 1.2e-3
FVSPH_VOLUME = ['solver.method="fvsph"', 'solver.continuity="volume"']


def _spacing(s: float) -> list[str]:
    return [f"bodies.0.spacing={s}", f"bodies.1.spacing={s}"]


def _run(name: str, case_file: Path, overrides: list[str], plot_only: bool) -> Path:
    out = RUNS / name
    done = (out / "summary.json").exists()
    if not (plot_only or done):
        case = load_case(case_file, overrides)
        run_case(case, dump_case(case), out, verbosity=0)
    return out


def _row(name: str, out: Path) -> dict:
    metrics = run_metrics(out)
    final = metrics["final"]
    tips = [row["tip_speed"] for row in metrics["tip"]]
    summary = json.loads((out / "summary.json").read_text())
    return {
        "run": name, "particles": metrics["n_particles"], "status": metrics["status"],
        "threads": summary.get("threads"), "wall_s": round(summary["wall_s"], 1),
        "energy_error": metrics["energy_error"], "time_us": final["time"] * 1e6,
        "tip_speed": final["tip_speed"], "tip_slope": metrics["tip"][-1]["tip_slope"],
        "front_speed": final["front_speed"],
        "max_tip_speed": float(np.nanmax(tips)), "max_axial_speed": final["max_axial_speed"],
        "jet_mass_g": final["jet_mass"] * 1e3, "jet_fraction": final["jet_fraction"],
        "jet_kinetic_energy_kJ": final["jet_kinetic_energy"] / 1e3,
        "jet_radius_mm": final["jet_radius"] * 1e3, "jet_radial_speed": final["jet_radial_speed"],
        "slug_speed": final["slug_speed"], "velocity_gradient_per_us":
        final["velocity_gradient"] * 1e-6, "tip_per": metrics.get("theory", {}).get("tip_per"),
    }  # fmt: skip


def _write(path: Path, rows: list[dict]) -> None:
    with path.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print(f"wrote {path}")


def _elements(name: str, out: Path) -> list[dict]:
    metrics = run_metrics(out)
    theory = metrics.get("theory", {}).get("elements", [])
    rows = []
    for e, at, th in zip(metrics["final"]["elements"], metrics["element_from_apex"], theory,
                         strict=True):  # fmt: skip
        rows.append({"run": name, "element": e["element"], "from_apex_mm": at * 1e3,
                     "jet_fraction": e["jet_fraction"], "jet_speed": e["jet_speed"],
                     "mean_axial_speed": e["speed"], "collapse_speed": e["collapse_speed"],
                     "gurney_v0": th["v0"],
                     "mass_ratio": th["mass_ratio"], "delta_deg": th["delta_deg"],
                     "steady_jet": th["steady_jet"], "per_jet": th["per_jet"],
                     "per_jet_fraction": th["per_jet_fraction"]})  # fmt: skip
    return rows


def rz(plot_only: bool) -> None:
    outs = {f"rz_{s * 1e3:g}mm": _run(f"rz_{s * 1e3:g}mm", RZ, _spacing(s), plot_only)
            for s in RZ_SPACINGS}  # fmt: skip
    unlined = _run("unlined_0.7mm", UNLINED, ["bodies.0.spacing=7e-4", "solver.t_end=4e-5",
                                              "output.every=2.5e-6"], plot_only)  # fmt: skip
    rows = [_row(name, out) for name, out in outs.items()]
    _write(DATA / "lined_charge.csv", rows)
    elements = [r for name, out in outs.items() for r in _elements(name, out)]
    _write(DATA / "lined_charge_elements.csv", elements)
    _figure_jet(outs, FIGURES / "lined_charge_jet.png")
    _figure_radiograph(outs["rz_0.5mm"], unlined, FIGURES / "lined_charge_radiograph.png")
    _figure_layout(FIGURES / "lined_charge_layout.png")


def quarter(plot_only: bool) -> None:
    """The 3D quarter (standard, as shipped) against r-z with standard and with fvsph."""
    name = f"{MATCHED * 1e3:g}mm"
    standard = ['solver.method="standard"']
    outs = {
        f"quarter_{name}": _run(f"quarter_{name}", QUARTER, _spacing(MATCHED), plot_only),
        # fvsph in 3D runs in the volume form only (docs/lined-charge.md)
        f"quarter_{name}_fvsph_volume": _run(
            f"quarter_{name}_fvsph_volume", QUARTER, _spacing(MATCHED) + FVSPH_VOLUME, plot_only
        ),
        f"rz_{name}_standard": _run(
            f"rz_{name}_standard", RZ, _spacing(MATCHED) + standard, plot_only
        ),
        f"rz_{name}": _run(f"rz_{name}", RZ, _spacing(MATCHED), plot_only),
    }
    _write(DATA / "lined_charge_quarter.csv", [_row(n, o) for n, o in outs.items()])
    elements = [r for n, o in outs.items() for r in _elements(n, o)]
    _write(DATA / "lined_charge_quarter_elements.csv", elements)


# the 3D target case's spacings: the explosive at 2.4 mm, the liner at 0.67 mm (3 layers)
MIXED = ["bodies.0.spacing=2.4e-3", "bodies.1.spacing=6.67e-4"]


def mixed(plot_only: bool) -> None:
    """r-z against the 3D quarter at the 3D target case's spacings, at 40 us: the 3D jet from
    the 80 mm target run (run target_3d first), before the jet reaches that target."""
    outs = {"target3d_0.67mm_80mm": RUNS / "target3d_0.67mm_80mm"}
    for method in ("standard", "fvsph"):
        name = f"rz_mixed_2.4_0.67_{method}"
        outs[name] = _run(name, RZ, MIXED + [f'solver.method="{method}"'], plot_only)
    rows = []
    for name, out in outs.items():
        m = _jet_metrics_at(out, 40e-6)
        rows.append({"run": name, "time_us": m["time"] * 1e6, "tip_speed": m["tip_speed"],
                     "front_speed": m["front_speed"], "jet_mass_g": m["jet_mass"] * 1e3,
                     "jet_kinetic_energy_kJ": m["jet_kinetic_energy"] / 1e3,
                     "jet_radius_mm": m["jet_radius"] * 1e3,
                     "tip_radius_mm": m["tip_radius"] * 1e3})  # fmt: skip
    _write(DATA / "lined_charge_quarter_mixed.csv", rows)


def _target_row(name: str, out: Path, at: float | None = None) -> dict:
    """A target run's depth at its end (or at the snapshot nearest `at`, s) beside the
    hydrodynamic estimate from its own jet."""
    metrics = run_metrics(out)
    pen, est = metrics["penetration"], metrics["penetration"]["estimate"]
    last = pen["history"][-1]
    if at is not None:
        last = min(pen["history"], key=lambda row: abs(row["time"] - at))
    summary = json.loads((out / "summary.json").read_text())
    return {
        "run": name, "particles": metrics["n_particles"], "status": metrics["status"],
        "threads": summary.get("threads"), "wall_s": round(summary["wall_s"], 1),
        "steps": summary["steps"], "energy_error": metrics["energy_error"],
        "standoff_mm": pen["standoff"] * 1e3, "time_us": last["time"] * 1e6,
        "depth_mm": last["depth"] * 1e3, "rate_m_s": last["rate"],
        "estimate_at_time_mm": last["estimate"] * 1e3, "jet_from_us": est["from_time"] * 1e6,
        "tip_speed": est["tip_speed"], "virtual_origin_mm": est["virtual_origin"] * 1e3,
        "virtual_time_us": est["virtual_time"] * 1e6,
        "arrival_us": est["arrival_time"] * 1e6, "final_estimate_mm":
        est["final_depth"] * 1e3, "estimate_stops_us": est["stop_time"] * 1e6,
        "birkhoff_mm": est["birkhoff_depth"] * 1e3,
    }  # fmt: skip


def target_3d(plot_only: bool) -> None:
    """Penetration into 4340 at 40 and 80 mm in the 3D quarter (the explosive at 2.4 mm): as
    shipped (the liner at 0.67 mm, 3 layers, h held at 3 times its initial), and with the
    liner at 1.2 mm (2 layers), without the h cap, and with the target's strength off."""
    coarse = ["bodies.1.spacing=1.2e-3", "solver.h_max=0.0"]
    outs = {
        "target3d_0.67mm_40mm": _run("target3d_0.67mm_40mm", TARGET_3D, [], plot_only),
        "target3d_0.67mm_80mm": _run("target3d_0.67mm_80mm", TARGET_3D, STANDOFF_80_3D, plot_only),
        # as shipped without the h cap: failed at 63.1 us (h_runaway)
        "target3d_40mm_liner_0.67mm": _run(
            "target3d_40mm_liner_0.67mm", TARGET_3D, ["solver.h_max=0.0"], plot_only
        ),
        "target3d_40mm": _run("target3d_40mm", TARGET_3D, coarse, plot_only),
        "target3d_80mm": _run("target3d_80mm", TARGET_3D, coarse + STANDOFF_80_3D, plot_only),
        "target3d_40mm_no_strength": _run(
            "target3d_40mm_no_strength",
            TARGET_3D,
            coarse + ['materials.steel.strength.model="none"'],
            plot_only,
        ),
    }
    # the 1.2 mm runs without the cap were made to 80 us and failed at 77.6 and 79.4 us, the
    # 0.67 mm one at 63.1 us (h_runaway of a product particle in the cavity): all at 60 us,
    # and those that reached it at 75 us
    rows = [_target_row(n, o, at=60e-6) for n, o in outs.items()]
    rows += [
        _target_row(n, o, at=75e-6)
        for n, o in outs.items()
        if run_metrics(o)["penetration"]["history"][-1]["time"] > 74.9e-6
    ]
    _write(DATA / "lined_charge_target_3d.csv", rows)
    _figure_target(outs, FIGURES / "lined_charge_target_3d.png", "target3d_0.67mm_40mm",
                   (30.0, 50.0, 75.0))  # fmt: skip


def target(plot_only: bool) -> None:
    """Penetration into 4340 at two standoffs; the cased charge beside the bare one."""
    outs = {"target_80mm": _run("target_80mm", TARGET, [], plot_only),
            "target_40mm": _run("target_40mm", TARGET, STANDOFF_40, plot_only)}  # fmt: skip
    rows = [_target_row(name, out) for name, out in outs.items()]
    _write(DATA / "lined_charge_target.csv", rows)
    cased = {"rz_0.7mm": _run("rz_0.7mm", RZ, _spacing(7e-4), plot_only),
             "cased_0.7mm": _run("cased_0.7mm", CASED, [], plot_only)}  # fmt: skip
    _write(DATA / "lined_charge_cased.csv", [_jet_at(n, o, 30e-6) for n, o in cased.items()])
    _figure_target(outs, FIGURES / "lined_charge_target.png")


def _jet_metrics_at(out: Path, time: float) -> dict:
    """analysis/jet.py's metrics of the run's snapshot nearest `time` (s)."""
    from fvsph_cli.analysis.jet import Liner, jet_metrics

    case, snaps = load_run(out)
    snap = min(snaps, key=lambda s: abs(s["time"] - time))
    return jet_metrics(snap, Liner(case), float(case["analysis"]["jet_cutoff"]))


def _jet_at(name: str, out: Path, time: float) -> dict:
    """The jet of the snapshot at `time`, with each element's jet speed."""
    m = _jet_metrics_at(out, time)
    row = {"run": name, "time_us": m["time"] * 1e6, "tip_speed": m["tip_speed"],
           "tip_position_mm": m["tip_position"] * 1e3, "jet_mass_g": m["jet_mass"] * 1e3,
           "jet_kinetic_energy_kJ": m["jet_kinetic_energy"] / 1e3,
           "slug_speed": m["slug_speed"], "max_axial_speed": m["max_axial_speed"]}  # fmt: skip
    for e in m["elements"]:
        row[f"element_{e['element']}_jet_speed"] = e["jet_speed"]
    return row


LINER_SPACINGS = {"0.5": 5e-4, "0.35": 3.5355e-4, "0.25": 2.5e-4, "0.177": 1.7678e-4}  # mm: m


def liner(plot_only: bool) -> None:
    """The r-z charge at 0.7 mm with the liner alone refined."""
    rows = []
    for label, s in LINER_SPACINGS.items():
        name = f"rz_0.7mm_liner_{label}mm"
        out = _run(name, RZ, [f"bodies.1.spacing={s}"], plot_only)
        row = _row(name, out)
        final = run_metrics(out)["final"]
        row.update(liner_spacing_mm=s * 1e3, tip_radius_mm=final["tip_radius"] * 1e3,
                   tip_position_mm=final["tip_position"] * 1e3)  # fmt: skip
        rows.append(row)
    _write(DATA / "lined_charge_liner.csv", rows)


# the r-z charge at 0.7 mm, its liner at 0.5 mm, to 30 us: the jet's spread under each variant
SPRAY_BASE = ["bodies.1.spacing=5e-4", "solver.t_end=3e-5"]
SPRAY_VARIANTS = {
    "base": [],
    "nostrength": ['materials.copper.strength.model="none"'],
    "visc2": ["solver.viscosity.alpha=2.0", "solver.viscosity.beta=4.0"],
    "hf16": ["solver.h_factor=1.6"],
    "spall": ["materials.copper.strength.spall_pressure=1.5e9"],
}
# the jet's radius against time: the 3D quarter and r-z at matched 1.2 mm, and r-z refined
SPRAY_HISTORY = ("quarter_1.2mm", "rz_1.2mm_standard", "rz_0.7mm", "rz_0.7mm_liner_0.25mm",
                 "rz_0.7mm_liner_0.177mm")  # fmt: skip


def spray(plot_only: bool) -> None:
    """How far the jet spreads off the axis: r-z against 3D, and r-z variants."""
    rows = []
    for label, overrides in SPRAY_VARIANTS.items():
        name = f"spray_{label}"
        out = _run(name, RZ, SPRAY_BASE + overrides, plot_only)
        rows.append(_row(name, out) | {"overrides": " ".join(overrides) or "-"})
    _write(DATA / "lined_charge_spray.csv", rows)
    history = []
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for name in SPRAY_HISTORY:
        tips = run_metrics(RUNS / name)["tip"]
        t = [row["time"] * 1e6 for row in tips]
        axes[0].plot(t, [row["jet_radius"] * 1e3 for row in tips], marker="o", label=name)
        axes[1].plot(t, [row["jet_radial_speed"] for row in tips], marker="o", label=name)
        history += [{"run": name, "time_us": row["time"] * 1e6,
                     "jet_radius_mm": row["jet_radius"] * 1e3,
                     "jet_radial_speed": row["jet_radial_speed"]} for row in tips]  # fmt: skip
    _write(DATA / "lined_charge_spray_history.csv", history)
    axes[0].set(xlabel="t (µs)", ylabel="jet radius (mm, mass-weighted)",
                title="how far the jet is off the axis")  # fmt: skip
    axes[1].set(xlabel="t (µs)", ylabel="jet v_r (m/s, mass-weighted, + outward)",
                title="how fast it spreads")  # fmt: skip
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(FIGURES / "lined_charge_spray.png", dpi=110)
    print(f"wrote {FIGURES / 'lined_charge_spray.png'}")


def rod(plot_only: bool) -> None:
    """The rod's steady penetration rate (1.5-6 us) against Bernoulli's."""
    no_strength = ['materials.copper.strength.model="none"',
                   'materials.steel.strength.model="none"']  # fmt: skip
    outs = {"rod_0.5mm": _run("rod_0.5mm", ROD, ["bodies.0.spacing=5e-4",
                                                 "bodies.1.spacing=5e-4"], plot_only),
            "rod_0.25mm": _run("rod_0.25mm", ROD, [], plot_only),
            "rod_0.177mm": _run("rod_0.177mm", ROD, ["bodies.0.spacing=1.7678e-4",
                                                     "bodies.1.spacing=1.7678e-4"], plot_only),
            "rod_0.25mm_no_strength": _run("rod_0.25mm_no_strength", ROD, no_strength,
                                           plot_only)}  # fmt: skip
    rows = []
    for name, out in outs.items():
        case, snaps = load_run(out)
        _, _, body = initial_bodies(case)
        t = np.array([s["time"] for s in snaps])
        depth = np.array([max(0.0, -s["position"][body[s["id"]] == 0, 1].min()) for s in snaps])
        steady = (t >= 1.5e-6) & (t <= 6e-6)
        rate = float(np.polyfit(t[steady], depth[steady], 1)[0])
        rho_p, rho_t = (case["materials"][k]["rho0"] for k in ("copper", "steel"))
        bernoulli = 6000.0 / (1.0 + np.sqrt(rho_t / rho_p))
        summary = json.loads((out / "summary.json").read_text())
        rows.append(
            {
                "run": name,
                "particles": summary["n_particles"],
                "wall_s": round(summary["wall_s"], 1),
                "threads": summary["threads"],
                "energy_error": summary["energy"]["relative_error"],
                "rate_m_s": rate,
                "bernoulli_m_s": bernoulli,
                "vs_bernoulli": rate / bernoulli - 1.0,
            }
        )
    _write(DATA / "rod_penetration.csv", rows)


def collapse(plot_only: bool) -> None:
    """Each element's collapse speed from snapshots 0.5 us apart, against Gurney's V0."""
    fine = _spacing(7e-4) + ["solver.t_end=2.5e-5", "output.every=5e-7"]
    out = _run("rz_0.7mm_collapse", RZ, fine, plot_only)
    _write(DATA / "lined_charge_collapse.csv", _elements("rz_0.7mm_collapse", out))


def _figure_target(
    outs: dict, png: Path, shown: str = "target_80mm", times_us: tuple = (40.0, 60.0, 150.0)
) -> None:
    """Depth against time beside the estimate, and the `shown` run like a radiograph (in 3D
    the particles within a spacing of the plane y = 0, the meridian x-z)."""
    fig = plt.figure(figsize=(15, 8))
    grid = fig.add_gridspec(1, 5)
    ax = fig.add_subplot(grid[0, :2])
    for k, (name, out) in enumerate(outs.items()):
        pen = run_metrics(out)["penetration"]
        t = [row["time"] * 1e6 for row in pen["history"]]
        ax.plot(t, [row["depth"] * 1e3 for row in pen["history"]], "o-", ms=3, color=f"C{k}",
                label=f"{name}: run")  # fmt: skip
        ax.plot(
            t,
            [row["estimate"] * 1e3 for row in pen["history"]],
            "--",
            color=f"C{k}",
            label=f"{name}: hydrodynamic, jet at {pen['estimate']['from_time'] * 1e6:.0f} µs",
        )
    three_d = "3d" in shown
    title = "3D quarter" if three_d else "r-z, 1 mm"
    ax.set(xlabel="t (µs)", ylabel="depth past the target's face (mm)",
           title=f"copper jet into 4340 steel, {title}")  # fmt: skip
    ax.legend(fontsize=8)
    snaps = [read_snapshot(p) for p in snapshot_paths(outs[shown])]
    for j, t in enumerate(times_us):
        panel = fig.add_subplot(grid[0, 2 + j])
        snap = min(snaps, key=lambda s, t=t: abs(s["time"] * 1e6 - t))
        x, rho = snap["position"], snap["density"]
        if three_d:  # the meridian slice y < 1.5 mm, z as the second coordinate
            near = x[:, 1] < 1.5e-3
            x, rho = x[near][:, [0, 2]], rho[near]
        order = np.argsort(rho)
        for sign in (1.0, -1.0):
            panel.scatter(sign * x[order, 0] * 1e3, x[order, 1] * 1e3, c=rho[order], s=0.3,
                          cmap="Greys", vmin=0.0, vmax=10000.0, rasterized=True)  # fmt: skip
        ylim = (-170, 155) if three_d else (-330, 155)
        panel.set(xlim=(-45, 45), ylim=ylim, aspect="equal", xlabel="r (mm)",
                  title=f"{shown.split('_')[-1]}, {snap['time'] * 1e6:.0f} µs")  # fmt: skip
    fig.tight_layout()
    fig.savefig(png, dpi=90)
    plt.close(fig)
    print(f"wrote {png}")


def _figure_jet(outs: dict, png: Path) -> None:
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for k, (name, out) in enumerate(outs.items()):
        metrics = run_metrics(out)
        t = [row["time"] * 1e6 for row in metrics["tip"]]
        axes[0].plot(t, [row["tip_speed"] for row in metrics["tip"]], "o-", ms=3,
                     color=f"C{k}", label=name)  # fmt: skip
        at = np.array(metrics["element_from_apex"]) * 1e3
        axes[1].plot(at, [e["jet_speed"] for e in metrics["final"]["elements"]], "o-",
                     color=f"C{k}", label=f"{name}: jet from the element")  # fmt: skip
        theory = metrics.get("theory", {}).get("elements")
        if theory and k == len(outs) - 1:
            axes[1].plot(at, [e["per_jet"] for e in theory], "k--", label="PER (Gurney V0)")
            axes[1].plot(at, [e["steady_jet"] for e in theory], "k:", label="steady")
            axes[0].axhline(metrics["theory"]["tip_per"], color="k", ls="--", lw=0.8,
                            label="PER's fastest element")  # fmt: skip
    axes[0].set(xlabel="t (µs)", ylabel="tip speed (m/s)", title="jet tip, r-z")
    axes[1].set(xlabel="liner element: initial distance from the apex along the axis (mm)",
                ylabel="axial speed (m/s)", title="jet speed by element, 40 µs")  # fmt: skip
    for ax in axes:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    print(f"wrote {png}")


def _density_panels(axes, out: Path, times_us: list[float], vmax: float, label: str) -> None:
    """One panel per time: density in the meridian plane, mirrored across the axis."""
    snaps = [read_snapshot(p) for p in snapshot_paths(out)]
    for ax, t in zip(axes, times_us, strict=True):
        snap = min(snaps, key=lambda s, t=t: abs(s["time"] * 1e6 - t))
        x, rho = snap["position"], snap["density"]
        order = np.argsort(rho)  # the dense on top
        for sign in (1.0, -1.0):
            ax.scatter(sign * x[order, 0] * 1e3, x[order, 1] * 1e3, c=rho[order], s=0.5,
                       cmap="Greys", vmin=0.0, vmax=vmax, rasterized=True)  # fmt: skip
        ax.set(xlim=(-40, 40), ylim=(-100, 155), aspect="equal",
               title=f"{label}, {snap['time'] * 1e6:.0f} µs", xlabel="r (mm)")  # fmt: skip
    axes[0].set_ylabel("z (mm)")


def _figure_radiograph(lined: Path, unlined: Path, png: Path) -> None:
    """Like a flash radiograph: density in the meridian plane at 10-40 us, dark = dense (the
    copper from 0 to 10 g/cm3; the unlined products from 0 to 2.5)."""
    times = [10.0, 20.0, 30.0, 40.0]
    fig, axes = plt.subplots(2, 4, figsize=(14, 11))
    _density_panels(axes[0], lined, times, 10000.0, "lined")
    _density_panels(axes[1], unlined, times, 2500.0, "unlined")
    fig.tight_layout()
    fig.savefig(png, dpi=90)
    plt.close(fig)
    print(f"wrote {png}")


def _figure_layout(png: Path) -> None:
    """The particles near the apex at t = 0: the cubic lattice against the rows and layers."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 5))
    for ax, lattice in zip(axes, ("cubic", "fitted"), strict=True):
        extra = [] if lattice == "fitted" else ['bodies.0.lattice="cubic"',
                                                'bodies.1.lattice="cubic"']  # fmt: skip
        case = load_case(RZ, _spacing(1e-3) + extra)
        x, names, _ = initial_bodies(case)
        cu = names == "copper"
        ax.plot(x[~cu, 0] * 1e3, x[~cu, 1] * 1e3, ".", ms=3, color="0.5", label="TNT")
        ax.plot(x[cu, 0] * 1e3, x[cu, 1] * 1e3, ".", ms=3, color="C1", label="copper")
        z = np.linspace(0.07, 0.1, 10)
        ax.plot(0.4 * (0.1 - z) * 1e3, z * 1e3, "k-", lw=0.8, label="cavity face")
        ax.set(xlim=(0, 14), ylim=(70, 105), aspect="equal", xlabel="r (mm)", ylabel="z (mm)",
               title=f"{lattice}: 1 mm")  # fmt: skip
        ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    print(f"wrote {png}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    choices = ["rz", "quarter", "mixed", "target", "target_3d", "rod", "liner", "collapse", "spray"]
    parser.add_argument("parts", nargs="*", default=["rz"], choices=choices)
    parser.add_argument("--plot-only", action="store_true")
    args = parser.parse_args()
    RUNS.mkdir(parents=True, exist_ok=True)
    for part in args.parts:
        parts = {
            "rz": rz,
            "quarter": quarter,
            "mixed": mixed,
            "target": target,
            "target_3d": target_3d,
            "rod": rod,
            "liner": liner,
            "collapse": collapse,
            "spray": spray,
        }
        parts[part](args.plot_only)


if __name__ == "__main__":
    main()
