"""The regression matrix: every shipped case with every method, and the recorder of its final
snapshots.

`python tests/regression/record.py` runs each case of `cases/*.toml` with each method of
`METHODS`, at the reduced size of `REDUCED` (the default test) or, with `--full`, as shipped
(`make test-all`), and writes the final snapshot of every run to `tests/regression/data/`:
arrays in `reduced.npz`, SHA-256 digests and per-field sums in `full.json`. The nine cases
shipped before the architecture redesign (issue 12) were recorded at commit 138837f, the last
one before it; a case added since is recorded when it is added (`--only`, which merges), and
says so in `REDUCED`. The whole matrix, reduced and full, was recorded again at commit 5b57ee3
(issue 18: the pair passes multiply by reciprocals, which moves results by round-off; every
run kept its status and step count, docs/performance.md). The tests check that the code gives
the same final snapshots, bit for bit (or, where the order of a sum had to change, to 1e-12 of
each field's largest magnitude).

Re-record only when a change is meant to move results, and say so in the commit message.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import tempfile
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
CASES = ROOT / "cases"
DATA = Path(__file__).resolve().parent / "data"

METHODS = {
    "standard": ['solver.method="standard"'],
    "fvsph": ['solver.method="fvsph"', 'solver.fvsph.form="consistent"'],
    "fvsph-literal": ['solver.method="fvsph"', 'solver.fvsph.form="literal"'],
    "gradh": ['solver.method="gradh"'],
    # added with issue 14; recorded when added
    "godunov": ['solver.method="godunov"'],
    "gsph": ['solver.method="gsph"'],
}
FULL_METHODS = tuple(METHODS)  # the methods the shipped-size digests (full.json) cover

# case file -> overrides that make it a few seconds at most for all four methods together;
# every case still runs to its own end time (the 1D cases as shipped)
REDUCED = {
    "compb_cylinder_3d.toml": ["bodies.0.spacing=5e-3"],
    "expansion_1d.toml": [],
    "petn_slab_1d.toml": [],
    "sedov_3d.toml": ["bodies.0.spacing=0.0625"],
    "shaped_charge_2d.toml": ["bodies.0.spacing=4e-3"],
    "shaped_charge_3d.toml": ["bodies.0.particles=800"],
    "shaped_charge_3d_quarter.toml": ["bodies.0.particles=300"],
    "sod_1d.toml": [],
    "tnt_slab_1d.toml": [],
    "water_tube_1d.toml": [],  # added with the stiffened gas (ca34d0d); recorded just after
    # added with issue 13 (shortest-path lighting, walls and gauges); recorded when added
    "petn_tnt_1d.toml": ["bodies.0.spacing=4e-4", "bodies.1.spacing=4e-4"],
    "wave_shaper_2d.toml": ["bodies.0.spacing=3e-3", "bodies.1.spacing=3e-3"],
    "compb_wall_1d.toml": ["bodies.0.particles=100"],
    "compb_slab_1d.toml": [],  # added with issue 14; recorded when added
    # ignition and growth (issue 14); recorded when added
    "compb_ig_slab_1d.toml": ["bodies.0.spacing=4e-4"],
    "compb_ig_impact_1d.toml": ["bodies.0.spacing=4e-4"],
    # curvilinear geometry (issue 15); recorded when added, with CURVILINEAR_METHODS only
    "sedov_rz.toml": ["bodies.0.spacing=0.025"],
    "shaped_charge_rz.toml": ["bodies.0.spacing=4e-3"],
    "tnt_sphere_1d.toml": ["bodies.0.spacing=4e-4"],
    "noh_cylindrical_1d.toml": ["bodies.0.spacing=0.02"],
    "sedov_spherical_1d.toml": ["bodies.0.spacing=0.01"],
    # added with issue 16 (solids); recorded when added
    "copper_impact_1d.toml": ["bodies.0.spacing=2e-4", "bodies.1.spacing=2e-4"],
    "gurney_tnt_copper_1d.toml": ["bodies.0.spacing=2e-4", "bodies.1.spacing=2e-4"],
    "contact_gas_copper_1d.toml": ["bodies.0.spacing=2e-4", "bodies.1.spacing=2e-4"],
    "flyer_impact_1d.toml": [
        "bodies.0.spacing=1e-4",
        "bodies.1.spacing=1e-4",
        "bodies.2.spacing=1e-4",
    ],
    "elastic_column_3d.toml": [
        "bodies.0.spacing=4e-4",
        "bodies.1.spacing=4e-4",
        "bodies.0.shape.lo=[-0.006, 0.0, 0.0]",
        "bodies.1.shape.hi=[0.006, 0.0008, 0.0008]",
    ],
    # strength in r-z (issue 16, second part); recorded when added (stop 29)
    # to 40 us (half its run: the bar still flowing) since stop 34, re-recorded then, for
    # make test's 3 minutes
    "taylor_bar_rz.toml": ["bodies.0.spacing=5e-4", "solver.t_end=4e-5"],
    # the lined charge (issue 17); recorded when added (stop 31). The 3D quarter is in the
    # reduced matrix only: as shipped (1 mm, 150,000 particles) it is two hours on one core;
    # reduced (under 2,000 particles: one thread) it runs to 20 us, as at 5 mm fvsph fails at
    # 24.5 us where the products of a one-ring run at the rim expand into vacuum
    "lined_charge_rz.toml": ["bodies.0.spacing=4e-3", "bodies.1.spacing=2e-3"],
    "lined_charge_3d_quarter.toml": [
        "bodies.0.spacing=5e-3",
        "bodies.1.spacing=2e-3",
        "solver.t_end=2e-5",
        "output.every=1e-5",
    ],
    # the lined charge in a steel case and against a steel target (issue 17, second part);
    # recorded when added (stop 32). The target case as shipped (1 mm, 16,207 particles, to
    # 250 us) is over an hour for the two methods: reduced only, to 60 us with the target at
    # 40 mm, so that the jet has reached it
    "lined_charge_cased_rz.toml": [
        "bodies.0.spacing=4e-3",
        "bodies.1.spacing=2e-3",
        "bodies.2.spacing=4e-3",
    ],
    "lined_charge_target_rz.toml": [
        "bodies.0.spacing=4e-3",
        "bodies.1.spacing=2e-3",
        "bodies.2.spacing=4e-3",
        "bodies.2.shape.lo=[0.0, -0.14]",
        "bodies.2.shape.hi=[0.03, -0.04]",
        "solver.t_end=6e-5",
        "output.every=3e-5",
    ],
    "rod_penetration_rz.toml": [
        "bodies.0.spacing=1e-3",
        "bodies.1.spacing=1e-3",
        "solver.t_end=2e-6",
    ],
    # lined_charge_target_3d_quarter.toml: not in the matrix. Reduced (2,173 particles) its
    # jet has not reached the target by 30 us (75 s a method on the busy machine); its charge
    # is lined_charge_3d_quarter's and its target lined_charge_target_rz's, both in it
    # plate_oscillation_2d.toml: not in the matrix (its 2.6 s are 300 k steps; a slow test
    # runs it at 1 mm to 0.05 s, tests/solver/test_solids.py, the pairing test)
}
# the cases in r-z or 1D curvilinear geometry, and the methods that run there (the others are
# refused: docs/axisymmetric.md)
CURVILINEAR = ("sedov_rz.toml", "shaped_charge_rz.toml", "tnt_sphere_1d.toml",
               "noh_cylindrical_1d.toml", "sedov_spherical_1d.toml",
               "taylor_bar_rz.toml", "lined_charge_rz.toml", "lined_charge_cased_rz.toml",
               "lined_charge_target_rz.toml", "rod_penetration_rz.toml")  # fmt: skip
CURVILINEAR_METHODS = ("standard", "fvsph")
# the 3D lined charge: with the methods of its r-z twin, which it is compared with
SAME_AS_RZ = ("lined_charge_3d_quarter.toml",)
# too large as shipped for make test-all
REDUCED_ONLY = ("lined_charge_3d_quarter.toml", "lined_charge_target_rz.toml")
# cases in the Cartesian volume form (solver.continuity = "volume"), which the same methods have
VOLUME_FORM = ("gurney_tnt_copper_1d.toml", "flyer_impact_1d.toml", "contact_gas_copper_1d.toml")


def run_final(case_name: str, overrides: list[str], outdir: Path) -> tuple[dict, dict]:
    """Run one case; (arrays and attributes of its final snapshot, its summary)."""
    from fvsph_cli.case import dump_case, load_case
    from fvsph_cli.simulate import run_case

    case = load_case(CASES / case_name, overrides)
    summary = run_case(case, dump_case(case), outdir, verbosity=-1)
    last = sorted((outdir / "snapshots").glob("snap_*.h5"))[-1]
    with h5py.File(last, "r") as f:
        arrays = {name: f["particles"][name][...] for name in f["particles"]}
        arrays["time"] = np.float64(f.attrs["time"])
        arrays["step"] = np.int64(f.attrs["step"])
    keep = ("status", "reason", "steps", "t_final")
    return arrays, {k: summary[k] for k in keep}


def digest(arr: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(arr).tobytes()).hexdigest()


def runs(full: bool):
    """(key, case file, overrides) of every run of the matrix."""
    for case_name, reduced in REDUCED.items():
        for method, overrides in METHODS.items():
            if full and method not in FULL_METHODS:
                continue
            if case_name in CURVILINEAR + VOLUME_FORM + SAME_AS_RZ and (
                method not in CURVILINEAR_METHODS
            ):
                continue
            if full and case_name in REDUCED_ONLY:
                continue
            extra = [] if full else reduced
            yield f"{Path(case_name).stem}/{method}", case_name, [*extra, *overrides]


def record(full: bool, only: str = "") -> None:
    DATA.mkdir(exist_ok=True)
    arrays_out: dict[str, np.ndarray] = {}
    table: dict[str, dict] = {}
    for key, case_name, overrides in runs(full):
        if only and only not in key:
            continue
        with tempfile.TemporaryDirectory() as tmp:
            arrays, summary = run_final(case_name, overrides, Path(tmp) / "run")
        print(key, summary["status"], summary["steps"], flush=True)
        table[key] = {
            "summary": summary,
            "digest": {k: digest(v) for k, v in arrays.items()},
            "sum": {k: float(np.sum(v, dtype=np.float64)) for k, v in arrays.items()},
        }
        for name, arr in arrays.items():
            arrays_out[f"{key}/{name}"] = arr
    name = "full" if full else "reduced"
    if only:  # merge into what is recorded already
        old = DATA / f"{name}.json"
        table = {**(json.loads(old.read_text()) if old.exists() else {}), **table}
        if not full and (DATA / "reduced.npz").exists():
            with np.load(DATA / "reduced.npz") as old_arrays:
                arrays_out = {**dict(old_arrays), **arrays_out}
    (DATA / f"{name}.json").write_text(json.dumps(table, indent=1, sort_keys=True) + "\n")
    if not full:  # the full runs are too large to keep: digests and sums only
        np.savez_compressed(DATA / "reduced.npz", **arrays_out)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--full", action="store_true", help="the shipped sizes (minutes)")
    parser.add_argument("--only", default="", help="record only keys containing this")
    args = parser.parse_args()
    sys.exit(record(args.full, args.only))
