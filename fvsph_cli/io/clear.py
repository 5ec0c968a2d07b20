"""Making room for a new run in an output directory."""

import shutil
from pathlib import Path


def clear_run(outdir: Path) -> None:
    """A new run replaces the snapshots, ParaView files, checkpoints and summary of an earlier
    run in OUTDIR (the log is appended to)."""
    for sub in ("snapshots", "vtu"):
        if (outdir / sub).is_dir():
            shutil.rmtree(outdir / sub)
    # an old checkpoint must not be resumed into the new run's snapshots
    for name in (
        "particles.xdmf",
        "particles.pvd",
        "checkpoint.h5",
        "checkpoint.prev.h5",
        "summary.json",
    ):
        (outdir / name).unlink(missing_ok=True)
