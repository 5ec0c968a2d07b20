"""Snapshot HDF5 files (DESIGN §3.3): group /particles with the contract's field names."""

from pathlib import Path

import h5py
import numpy as np

from fvsph_cli.solver.state import State

FIELDS = (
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
)


def snapshot_fields(state: State) -> dict[str, np.ndarray]:
    """The contract's fields of the real particles (ghosts are never part of the state)."""
    return {
        "position": state.x,
        "velocity": state.v,
        "density": state.rho,
        "pressure": state.p,
        "internal_energy": state.u,
        "smoothing_length": state.h,
        "mass": state.m,
        "burn_fraction": state.lam,
        "lighting_time": state.t_light,
        "id": state.ids,
    }


def write_snapshot(path: Path, state: State) -> None:
    """Write one snapshot; written to a temporary name first so a crash leaves no torn file."""
    tmp = path.with_suffix(".h5.tmp")
    with h5py.File(tmp, "w") as f:
        g = f.create_group("particles")
        for name, arr in snapshot_fields(state).items():
            g.create_dataset(name, data=arr)
        f.attrs["time"] = state.t
        f.attrs["step"] = state.step
        f.attrs["dimension"] = state.dim
    tmp.replace(path)


def read_snapshot(path: Path) -> dict:
    """Fields of a snapshot as arrays, plus "time" and "step"."""
    with h5py.File(path, "r") as f:
        out = {name: f["particles"][name][...] for name in f["particles"]}
        out["time"] = float(f.attrs["time"])
        out["step"] = int(f.attrs["step"])
        out["dimension"] = int(f.attrs.get("dimension", 3))
    return out


def snapshot_paths(outdir: Path) -> list[Path]:
    return sorted((Path(outdir) / "snapshots").glob("snap_*.h5"))
