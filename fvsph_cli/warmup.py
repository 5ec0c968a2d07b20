"""`fvsph warmup`: compile the solver's Numba code for this machine before the first real run.

Numba compiles each function the first time a run calls it and keeps the machine code in its
cache (`fvsph_cli/numba_cache.py`), so the first run of a kind of scene on a new machine (or
after an upgrade) spends most of its time compiling: 8-15 s for the 1D slab on 2 cores,
more for 3D (20-25 s for the quarter charge) and solids. `fvsph warmup` runs a few tiny
built-in scenes for a few steps, one per code path (1D, 3D with mirror planes, r-z, with a
metal with strength), the first alone (it compiles what they all share) and the rest side by
side in separate processes, so that their compiling shares the cores; each on one thread
(the serial code of small runs) and on two (the parallel code of large ones, `jit.py`).
Nothing is written but the cache.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

# TNT as the paper's Table 1 (the same constants as cases/tnt_slab_1d.toml)
_TNT = """
[materials.TNT]
eos = "jwl"
rho0 = 1630.0
A = 371.2e9
B = 3.231e9
R1 = 4.15
R2 = 0.95
omega = 0.3
e0 = 4.29e6
D = 6930.0
"""
_OUTPUT = """
[output]
every = 1.0
formats = ["hdf5"]
"""

_COPPER = """
[materials.copper]
preset = "copper"
"""


def _scene(title: str, domain: str, charge: str, detonator: str, plate: str = "") -> str:
    """A case's text: TNT `charge` (a shape and its spacing) lit at `detonator`, on a copper
    body `plate` if given, in `domain`, to 10 us."""
    metal = _COPPER + f'[[bodies]]\nmaterial = "copper"\n{plate}\n' if plate else ""
    return (f'title = "warm-up: {title}"\n[domain]\n{domain}\n{_TNT}'
            f'[[bodies]]\nmaterial = "TNT"\n{charge}\n{metal}'
            f'[[detonators]]\nkind = "point"\nposition = {detonator}\n'
            f"[solver]\nt_end = 1e-5\n{_OUTPUT}")  # fmt: skip


_3D = 'dimension = 3\nsymmetry = ["x", "y"]'
_RZ = 'dimension = 2\ngeometry = "axisymmetric"'
_BLOCK = (
    'shape = { kind = "box", lo = [0.0, 0.0, 0.0], hi = [0.01, 0.01, 0.01] }\nspacing = 1.25e-3'
)
_CYLINDER = 'shape = { kind = "rectangle", lo = [0.0, 0.0], hi = [0.01, 0.02] }\nspacing = 1e-3'
_TOP_3D, _TOP_RZ = "[0.0, 0.0, 0.01]", "[0.0, 0.02]"

# name -> (what it compiles, case text): each tiny, run for STEPS steps
SCENES: dict[str, tuple[str, str]] = {
    "slab": (
        "1D, JWL products, programmed burn from a detonator",
        _scene("1D slab", "dimension = 1",
               'shape = { kind = "segment", x0 = 0.0, x1 = 0.02 }\nparticles = 40', "[0.0]"),
    ),
    "3d": (
        "3D with two mirror planes (a quarter charge)",
        _scene("3D quarter block", _3D, _BLOCK, _TOP_3D),
    ),
    "rz": ("axisymmetric r-z", _scene("r-z cylinder", _RZ, _CYLINDER, _TOP_RZ)),
    "rz-metal": (
        "r-z with a copper plate (Mie-Grueneisen, strength)",
        _scene("r-z charge on a copper plate", _RZ, _CYLINDER, _TOP_RZ,
               'shape = { kind = "rectangle", lo = [0.0, -0.003], hi = [0.01, 0.0] }\n'
               "spacing = 1e-3"),
    ),
    "3d-metal": (
        "3D with mirror planes and a copper plate",
        _scene("3D quarter block on a copper plate", _3D, _BLOCK, _TOP_3D,
               'shape = { kind = "box", lo = [0.0, 0.0, -0.0025], hi = [0.01, 0.01, 0.0] }\n'
               "spacing = 1.25e-3"),
    ),
}  # fmt: skip
FIRST = "slab"  # run alone first: it compiles the core every other scene shares
STEPS = 3
METHODS = ("fvsph",)  # the default; --all-methods adds the others (methods/__init__.py)


def thread_counts() -> tuple[int, ...]:
    """1 (the serial twins, `jit.py`: runs under threads.SERIAL_BELOW particles) and, where
    runs may use more than one thread (cores and NUMBA_NUM_THREADS), 2 (the parallel code of
    larger runs)."""
    import numba

    from fvsph_cli.threads import usable_cores

    return (1, 2) if min(usable_cores(), numba.config.NUMBA_NUM_THREADS) > 1 else (1,)


def run_scene(name: str, method: str, folder: Path, threads: int | None = None) -> None:
    """One scene for STEPS steps with `method`, in this process, into folder/NAME-METHOD
    (-THREADS); `threads` fixes the thread count for the rest of the process (None: the
    run's default)."""
    from fvsph_cli.case import dump_case, load_case
    from fvsph_cli.simulate import run_case
    from fvsph_cli.threads import fix_threads

    run = f"{name}-{method}" + (f"-{threads}" if threads else "")
    if threads:
        fix_threads(threads)
    case_file = folder / f"{run}.toml"
    case_file.write_text(SCENES[name][1])
    case = load_case(case_file, [f'solver.method="{method}"'])
    run_case(case, dump_case(case), str(folder / run), max_steps=STEPS, verbosity=-1)


def _launch(name: str, method: str, threads: int, folder: Path) -> subprocess.Popen:
    cmd = [sys.executable, "-m", "fvsph_cli.warmup", name, method, str(threads), str(folder)]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def warm(methods: tuple[str, ...] = METHODS, jobs: int | None = None,
         report: Callable[[str], None] = print) -> bool:  # fmt: skip
    """Every scene with every method, on one thread and (`thread_counts`) on two: FIRST on
    one thread alone, then the rest `jobs` at a time (default: the core count). Returns
    whether all ran."""
    jobs = max(1, jobs or os.cpu_count() or 1)
    counts = thread_counts()
    ok = True
    with tempfile.TemporaryDirectory(prefix="fvsph-warmup-") as tmp:
        folder = Path(tmp)
        first = [(FIRST, m, 1) for m in methods]
        rest = [(s, m, t) for t in counts for m in methods for s in SCENES]
        for wave in (first, [run for run in rest if run not in first]):
            pending = list(wave)
            running: list[tuple[str, str, int, float, subprocess.Popen]] = []
            while pending or running:
                while pending and len(running) < (jobs if wave is not first else 1):
                    name, method, threads = pending.pop(0)
                    proc = _launch(name, method, threads, folder)
                    running.append((name, method, threads, time.perf_counter(), proc))
                name, method, threads, t0, proc = running.pop(0)
                out, _ = proc.communicate()
                seconds = time.perf_counter() - t0
                label = f"{name:9s} {method:14s} {threads} thread{'s' if threads > 1 else ' '}"
                if proc.returncode == 0:
                    report(f"  {label} {seconds:6.1f} s  {SCENES[name][0]}")
                else:
                    ok = False
                    tail = out.strip().splitlines()[-1:] or ["(no output)"]
                    report(f"  {label} failed: {tail[0]}")
    return ok


if __name__ == "__main__":  # one scene in a process of its own: NAME METHOD THREADS FOLDER
    run_scene(sys.argv[1], sys.argv[2], Path(sys.argv[4]), int(sys.argv[3]))
