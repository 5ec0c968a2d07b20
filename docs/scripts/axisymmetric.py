"""Curvilinear geometry (domain.geometry), measured: docs/axisymmetric.md's tables.

    python docs/scripts/axisymmetric.py          # writes docs/data/axisymmetric_*.csv
    python docs/scripts/axisymmetric.py kernel   # only some: sphere, charge, sedov, kernel,
                                                 # sedov1d, planar
    python docs/scripts/axisymmetric.py tables   # the markdown tables of docs/axisymmetric.md

1. The paper's charge in r-z (cases/shaped_charge_rz.toml) at 1.96, 0.98 and 0.49 mm for
   standard and fvsph: the maxima over the charge and on its axis at 14.4 and 21.6 us
   (analysis/cutplane.py's charge_maxima, as docs/shaped-charge.md's 3D table), wall time.
2. The Sedov blast in r-z (cases/sedov_rz.toml) at four spacings, both lattices: the shock
   radius, the axis against the off-axis particles (analysis/sedov.py), the particles'
   positions against the exact flow's (the shell; the axis), energy.
3. The TNT sphere in 1D spherical (cases/tnt_sphere_1d.toml) at four spacings: the front
   against D t, the peak against p_CJ, energy.
4. Particles per kernel radius on the axis: the Sedov blast at 0.01 with h_factor 1.2 to 3.
5. The Sedov blast in 1D spherical (cases/sedov_spherical_1d.toml) at 250, 500 and 1,000
   shells, both methods, and the case with a point deposit (energy's time-step error).
6. The same blast as a line in planar 2D, mass and volume forms (the area form without the
   axis).
About 25 minutes on 2 cores.
"""

import csv
import json
import sys
import tempfile
import time
import tomllib
from pathlib import Path

from click.testing import CliRunner

from fvsph_cli.analysis.compare import charge_metrics, run_metrics
from fvsph_cli.analysis.runs import load_run
from fvsph_cli.cli import main as fvsph

ROOT = Path(__file__).resolve().parents[2]
CASES = ROOT / "cases"
OUT = ROOT / "docs" / "data"
CHARGE_SPACINGS = (1.96e-3, 0.98e-3, 0.49e-3)
SEDOV_SPACINGS = (0.02, 0.01, 0.0075, 0.005)
SPHERE_SPACINGS = (2e-4, 1e-4, 5e-5, 2.5e-5, 1.25e-5)
TIMES = (14.4e-6, 21.6e-6)
KERNEL_H_FACTORS = (1.2, 1.5, 2.0, 2.5, 3.0)
SEDOV_1D_SPACINGS = (0.002, 0.001, 0.0005)
PLANAR_SPACINGS = (0.01, 0.005)


def _run(case: Path, outdir: Path, overrides: list[str]) -> tuple[dict, float]:
    args = ["run", str(case), "-o", str(outdir), "--quiet"]
    for item in overrides:
        args += ["--set", item]
    start = time.perf_counter()
    CliRunner().invoke(fvsph, args, catch_exceptions=False)
    wall = time.perf_counter() - start
    return json.loads((outdir / "summary.json").read_text()), wall


def charge_rows(tmp: Path) -> list[dict]:
    rows = []
    for spacing in CHARGE_SPACINGS:
        for method in ("standard", "fvsph"):
            out = tmp / f"charge_{method}_{spacing:g}"
            overrides = [f"solver.method={method}", f"bodies.0.spacing={spacing}",
                         "output.times=[14.4e-6, 21.6e-6]", 'output.formats=["hdf5"]']  # fmt: skip
            summary, wall = _run(CASES / "shaped_charge_rz.toml", out, overrides)
            case, snaps = load_run(out)
            for snap in snaps:
                if not any(abs(snap["time"] - t) < 1e-9 for t in TIMES):
                    continue
                m = charge_metrics(snap, case)
                rows.append(dict(method=method, spacing_mm=spacing * 1e3,
                                 particles=summary["n_particles"], t_us=snap["time"] * 1e6,
                                 max_density=m["max_density"], max_speed=m["max_speed"],
                                 max_pressure_gpa=m["max_pressure"] / 1e9,
                                 axis_density=m["axis_max_density"],
                                 axis_speed=m["axis_max_speed"],
                                 axis_pressure_gpa=m["axis_max_pressure"] / 1e9,
                                 fastest_r_mm=m["fastest_radius"] * 1e3,
                                 status=summary["status"], t_final_us=summary["t_final"] * 1e6,
                                 energy_error=summary["energy"]["relative_error"],
                                 wall_s=wall))  # fmt: skip
            if summary["status"] != "done":
                rows.append(dict(method=method, spacing_mm=spacing * 1e3,
                                 particles=summary["n_particles"], status=summary["status"],
                                 t_final_us=summary["t_final"] * 1e6, wall_s=wall))  # fmt: skip
    return rows


def sedov_rows(tmp: Path) -> list[dict]:
    """The case on both lattices at four spacings, and on the hexagonal one without
    solver.density_bound_below (0)."""
    rows = []
    runs = [(lattice, s, below) for lattice, below in (("hcp", None), ("hcp", 0.0), ("cubic", None))
            for s in SEDOV_SPACINGS]  # fmt: skip
    for lattice, spacing, below in runs:
        out = tmp / f"sedov_{lattice}_{spacing:g}_{below}"
        overrides = [f"bodies.0.lattice={lattice}", f"bodies.0.spacing={spacing}"]
        if below is not None:  # else the case's
            overrides.append(f"solver.density_bound_below={below}")
        summary, wall = _run(CASES / "sedov_rz.toml", out, overrides)
        m = run_metrics(out)["final"]
        with open(out / "case.toml", "rb") as fh:  # the resolved case: the bound it ran with
            ran_below = tomllib.load(fh)["solver"]["density_bound_below"]
        rows.append(dict(lattice=lattice, spacing=spacing, rings=summary["n_particles"],
                         density_bound_below=ran_below,
                         shock_radius_error=m["shock_radius_error"],
                         shock_radius_outer_error=m["shock_radius_outer_error"],
                         peak_density=m["peak_density"], l1_density=m["l1_density"],
                         axis_vs_off_axis=m["axis_vs_off_axis"],
                         axis_vs_off_axis_max=m["axis_vs_off_axis_max"],
                         axis_vs_exact=m["axis_vs_exact"],
                         off_axis_vs_exact=m["off_axis_vs_exact"],
                         shell_position=m["shell_position_error"],
                         shell_position_worst_sector=m["shell_position_error_worst_sector"],
                         axis_position=m["axis_position_error"],
                         off_axis_position=m["off_axis_position_error"],
                         energy_error=summary["energy"]["relative_error"],
                         resets=summary["density_bound_resets"], wall_s=wall))  # fmt: skip
    return rows


def planar_rows(tmp: Path) -> list[dict]:
    """The same blast as a line in planar 2D (Cartesian, the quarter with mirrors x and y,
    E = 1 J/m: the cylindrical Sedov solution), fvsph in the mass and volume forms of the
    continuity equation, each without and with solver.density_bound_below: what the area
    form does without the axis."""
    rows = []
    runs = [(c, s, b) for c in ("mass", "volume") for b in (0.0, 0.95) for s in PLANAR_SPACINGS]
    for continuity, spacing, below in runs:
        out = tmp / f"planar_{continuity}_{spacing:g}_{below:g}"
        overrides = ["domain.geometry=cartesian", 'domain.symmetry=["x", "y"]',
                     "deposits.0.energy=0.25", f"bodies.0.spacing={spacing}",
                     f"solver.continuity={continuity}",
                     f"solver.density_bound_below={below}"]  # fmt: skip
        summary, wall = _run(CASES / "sedov_rz.toml", out, overrides)
        m = run_metrics(out)["final"]
        rows.append(dict(continuity=continuity, density_bound_below=below, spacing=spacing,
                         particles=summary["n_particles"],
                         shock_radius_error=m["shock_radius_error"],
                         shock_radius_outer_error=m["shock_radius_outer_error"],
                         shell_position=m["shell_position_error"],
                         peak_density=m["peak_density"], l1_density=m["l1_density"],
                         energy_error=summary["energy"]["relative_error"],
                         resets=summary["density_bound_resets"], wall_s=wall))  # fmt: skip
    return rows


def sphere_rows(tmp: Path) -> list[dict]:
    rows = []
    for geometry in ("spherical", "cylindrical"):
        for spacing in SPHERE_SPACINGS if geometry == "spherical" else SPHERE_SPACINGS[:2]:
            out = tmp / f"sphere_{geometry}_{spacing:g}"
            overrides = [f"domain.geometry={geometry}", f"bodies.0.spacing={spacing}"]
            summary, wall = _run(CASES / "tnt_sphere_1d.toml", out, overrides)
            metrics = run_metrics(out)
            m = metrics["final"]
            rows.append(dict(geometry=geometry, spacing_mm=spacing * 1e3,
                             shells=summary["n_particles"],
                             front_travel_spacings=m["front_travel"] / spacing,
                             front_error_spacings=m["front_error_spacings"],
                             peak_pressure_gpa=m["peak_pressure"] / 1e9,
                             peak_vs_jwl_cj=m["cj_jwl_error"]["pressure"],
                             energy_error=summary["energy"]["relative_error"],
                             wall_s=wall))  # fmt: skip
    return rows


def kernel_rows(tmp: Path) -> list[dict]:
    """Particles per kernel radius on the axis (Spheral's 2026 rework reports the axis much
    more stable at about six): the Sedov blast at 0.01 on the hexagonal lattice with h_factor
    1.2 (2h = 2.4 spacings, the case's) to 3 (2h = 6 spacings), both methods."""
    rows = []
    for method in ("standard", "fvsph"):
        for h_factor in KERNEL_H_FACTORS:
            out = tmp / f"kernel_{method}_{h_factor:g}"
            overrides = [f"solver.method={method}", f"solver.h_factor={h_factor}",
                         "bodies.0.spacing=0.01"]  # fmt: skip
            summary, wall = _run(CASES / "sedov_rz.toml", out, overrides)
            row = dict(method=method, h_factor=h_factor, per_kernel_radius=2 * h_factor,
                       status=summary["status"], t_final=summary["t_final"])  # fmt: skip
            if summary["status"] == "done":
                m = run_metrics(out)["final"]
                row.update(shock_radius_error=m["shock_radius_error"],
                           l1_density=m["l1_density"], axis_vs_off_axis=m["axis_vs_off_axis"],
                           axis_vs_off_axis_max=m["axis_vs_off_axis_max"],
                           axis_vs_exact=m["axis_vs_exact"],
                           off_axis_vs_exact=m["off_axis_vs_exact"],
                           energy_error=summary["energy"]["relative_error"])  # fmt: skip
            else:
                row["reason"] = summary.get("reason", "")
            row["wall_s"] = wall
            rows.append(row)
    return rows


def sedov_1d_rows(tmp: Path) -> list[dict]:
    """The Sedov blast in 1D spherical: the case's deposit (over 0.01 m) at three spacings for
    both methods, and a point deposit (radius 0: the nearest shell's kernel) at 0.001."""
    rows = []
    runs = [(m, s, None) for m in ("fvsph", "standard") for s in SEDOV_1D_SPACINGS]
    runs.append(("fvsph", 0.001, 0.0))
    for method, spacing, radius in runs:
        out = tmp / f"sedov1d_{method}_{spacing:g}_{radius}"
        overrides = [f"solver.method={method}", f"bodies.0.spacing={spacing}"]
        if radius is not None:
            overrides.append(f"deposits.0.radius={radius}")
        summary, wall = _run(CASES / "sedov_spherical_1d.toml", out, overrides)
        m = run_metrics(out)["final"]
        rows.append(dict(method=method, spacing=spacing, shells=summary["n_particles"],
                         deposit_radius=0.01 if radius is None else radius,
                         shock_radius_error=m["shock_radius_error"],
                         shock_radius_outer_error=m["shock_radius_outer_error"],
                         peak_density=m["peak_density"], l1_density=m["l1_density"],
                         energy_error=summary["energy"]["relative_error"],
                         steps=summary["steps"], wall_s=wall))  # fmt: skip
    return rows


SECTIONS = {"sphere": sphere_rows, "charge": charge_rows, "sedov": sedov_rows,
            "kernel": kernel_rows, "sedov1d": sedov_1d_rows, "planar": planar_rows}  # fmt: skip


def _write(name: str, rows: list[dict]) -> None:
    keys = list(dict.fromkeys(k for row in rows for k in row))
    with open(OUT / f"axisymmetric_{name}.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, keys)
        writer.writeheader()
        writer.writerows(rows)


def _cell(value) -> str:
    try:
        value = float(value)
    except (TypeError, ValueError):
        return value or ""
    if abs(value) >= 100:
        return f"{value:.0f}"
    return f"{value:.3g}"


def tables() -> None:
    for name in SECTIONS:
        path = OUT / f"axisymmetric_{name}.csv"
        if not path.exists():
            continue
        with open(path) as fh:
            rows = list(csv.DictReader(fh))
        keys = list(rows[0])
        print(f"\n{name}\n\n| " + " | ".join(keys) + " |")
        print("|" + "---|" * len(keys))
        for row in rows:
            print("| " + " | ".join(_cell(row.get(k, "")) for k in keys) + " |")


def main() -> None:
    if sys.argv[1:] == ["tables"]:
        tables()
        return
    OUT.mkdir(parents=True, exist_ok=True)
    chosen = sys.argv[1:] or list(SECTIONS)
    unknown = set(chosen) - set(SECTIONS)
    if unknown:
        sys.exit(f"unknown section(s) {sorted(unknown)}; choose from {list(SECTIONS)} or tables")
    with tempfile.TemporaryDirectory() as tmp:
        for name in chosen:
            _write(name, SECTIONS[name](Path(tmp)))
    tables()


if __name__ == "__main__":
    main()
