"""fvsph benchmarks (`make bench`): marginal cost per step of whole time steps, measured as the
difference of two runs of different step counts (start-up, compilation and the first snapshot
cancel), for the Sedov blast, the shaped charge (full and quarter), the 1D slab and a 3D
copper column with strength.

    python benchmarks/bench.py [--quick] [--threads N] [--scaling] [--busy] [--pysph]

Prints one table: particles, mean neighbours, threads, marginal seconds per step,
particle-steps/s, pair interactions/s (particles x mean neighbours per step), peak memory per
particle, and the cold (empty Numba cache) and warm wall time of a whole slab run. With
--pysph and .venv-pysph/ installed (pip install pysph==1.0b2 there), it also runs
benchmarks/pysph_sedov.py on the same Sedov problem and prints the ratio.
"""

import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
WHOLE_CUBE = [  # the Sedov case as the whole cube (74,088 particles), no mirror planes
    "domain.symmetry=[]",
    "bodies.0.shape.lo=[-0.5, -0.5, -0.5]",
    "deposits.0.energy=1.0",
]
BENCHES = {
    # steps 10 to 40, as PySPH's side (pysph_sedov.py): 30 steps, not 20 (on a shared
    # machine 20 steps gave 0.175 and 0.227 s a step two minutes apart)
    "sedov_3d (whole cube)": ("sedov_3d.toml", WHOLE_CUBE, (10, 40)),
    "shaped_charge_3d": ("shaped_charge_3d.toml", [], (5, 25)),
    "shaped_charge_3d_quarter": ("shaped_charge_3d_quarter.toml", [], (5, 45)),
    "tnt_slab_1d": ("tnt_slab_1d.toml", [], (50, 550)),
    # a solid (strength: the stress pass, artificial stress, radial return) in 3D, h_factor 2
    "elastic_column_3d (solid)": ("elastic_column_3d.toml", [], (5, 45)),
}


def _run(case_file: str, overrides: list[str], steps: int | None, threads: int | None) -> dict:
    """Run in a fresh process (so that peak memory is this run's), return the summary."""
    out = Path(tempfile.mkdtemp(prefix="fvsph-bench-"))
    code = (
        "import json, resource, sys\n"
        "from fvsph_cli.case import dump_case, load_case\n"
        "from fvsph_cli.simulate import run_case\n"
        "from fvsph_cli.threads import fix_threads\n"
        + (f"fix_threads({threads})\n" if threads else "")  # None: the run's own default
        + f"case = load_case({str(ROOT / 'cases' / case_file)!r}, {overrides!r})\n"
        f"case['output']['formats'] = ['hdf5']\n"
        f"s = run_case(case, dump_case(case), {str(out)!r}, max_steps={steps}, verbosity=-1)\n"
        "s['maxrss_kb'] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
        "print(json.dumps({k: s[k] for k in ('n_particles', 'steps', 'wall_s', "
        "'mean_neighbours', 'threads', 'maxrss_kb', 'status', 'solver_bytes_per_particle', "
        "'t_final')}))\n"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    shutil.rmtree(out, ignore_errors=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def bench(name: str, threads: int | None) -> dict:
    case_file, overrides, (s1, s2) = BENCHES[name]
    _run(case_file, overrides, 1, threads)  # warm the Numba cache: no compiling in the timing
    a = _run(case_file, overrides, s1, threads)
    b = _run(case_file, overrides, s2, threads)
    per_step = (b["wall_s"] - a["wall_s"]) / (b["steps"] - a["steps"])
    n = b["n_particles"]
    return {
        "case": name, "n_particles": n, "mean_neighbours": b["mean_neighbours"],
        "threads": b["threads"], "steps": f"{a['steps']}/{b['steps']}",
        "seconds_per_step": per_step, "particle_steps_per_s": n / per_step,
        "pairs_per_s": n * b["mean_neighbours"] / per_step,
        "peak_kb_per_particle": b["maxrss_kb"] / n,
        "solver_kb_per_particle": b["solver_bytes_per_particle"] / 1024,
    }  # fmt: skip


REPEATS = 3  # scaling(), busy(): alternated, medians (a shared machine varies by tens of per cent)


def _median_step(case_file: str, overrides: list[str], threads: int, warm: int = 3,
                 steps: int = 10) -> dict:  # fmt: skip
    """The median wall time of one step, each timed in the process (after `warm` steps), in
    a fresh process. A whole run's marginal cost (`bench`) is a difference of two runs' wall
    times; at 10k particles their 10 steps take 0.2 s, which a busy machine's start-up noise
    swamps (2.1 and 3.5 µs per particle-step in two runs of one hour)."""
    code = (
        "import json, time, statistics\n"
        "from fvsph_cli.case import load_case\n"
        "from fvsph_cli.simulate import prepare\n"
        "from fvsph_cli.solver.evaluate import Evaluator\n"
        "from fvsph_cli.solver.integrate import leapfrog_step\n"
        "from fvsph_cli.solver.run import next_dt\n"
        "from fvsph_cli.threads import fix_threads\n"
        f"fix_threads({threads})\n"
        f"case = load_case({str(ROOT / 'cases' / case_file)!r}, {overrides!r})\n"
        "state = prepare(case)\nev = Evaluator(case)\nev(state)\nwalls = []\n"
        f"for k in range({warm + steps}):\n"
        "    dt, _ = next_dt(state, case)\n    t0 = time.perf_counter()\n"
        "    leapfrog_step(state, dt, ev)\n    walls.append(time.perf_counter() - t0)\n"
        f"print(json.dumps({{'n': state.n, 's': statistics.median(walls[{warm}:])}}))\n"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def scaling(threads: int) -> None:
    """Cost per particle-step against N (Sedov, whole cube: the median step in the process,
    the three sizes alternated REPEATS times, the median of those) and against the thread
    count (`bench`)."""
    print("\n| scaling | particles | threads | s/step | particle-steps/s | µs per particle-step |")
    print("|---|---|---|---|---|---|")
    sides = (22, 34, 53)  # about 10k, 40k, 150k particles
    runs = {side: [] for side in sides}
    for _ in range(REPEATS):
        for side in sides:
            spacing = [*WHOLE_CUBE, f"bodies.0.spacing={1.0 / side!r}"]
            runs[side].append(_median_step("sedov_3d.toml", spacing, threads))
    for side in sides:
        n = runs[side][0]["n"]
        per_step = sorted(r["s"] for r in runs[side])[REPEATS // 2]
        print(f"| N | {n} | {threads} | {per_step:.4g} | {n / per_step:.3g} "
              f"| {1e6 * per_step / n:.2f} |", flush=True)  # fmt: skip
    for n_threads in (1, 2):
        r = bench("shaped_charge_3d_quarter", n_threads)
        print(
            f"| threads | {r['n_particles']} | {r['threads']} | {r['seconds_per_step']:.4g} "
            f"| {r['particle_steps_per_s']:.3g} | {1e6 / r['particle_steps_per_s']:.2f} |",
            flush=True,
        )


# whole runs to their end times (the speed issue's targets): case, overrides
WHOLE_RUNS = {
    "shaped_charge_3d (full, to 21.6 us)": ("shaped_charge_3d.toml", []),
    "shaped_charge_3d_quarter (to 21.6 us)": ("shaped_charge_3d_quarter.toml", []),
    "shaped_charge_rz (the 3D spacing, to 21.6 us)": ("shaped_charge_rz.toml", []),
    "lined_charge_rz (to 40 us)": ("lined_charge_rz.toml", []),
}


def whole_runs(threads: int) -> None:
    """Whole runs in a fresh process each (the Numba cache warm): the solver's wall time,
    steps, microseconds per particle-step and the solver's memory per particle at the end."""
    print("\n| whole run | particles | threads | steps | wall s | µs per particle-step "
          "| solver KiB/particle at the end | peak RSS KiB/particle |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|")
    for name, (case_file, overrides) in WHOLE_RUNS.items():
        _run(case_file, overrides, 1, threads)  # warm the cache
        r = _run(case_file, overrides, None, threads)
        n, steps = r["n_particles"], r["steps"]
        print(f"| {name} | {n} | {r['threads']} | {steps} | {r['wall_s']:.1f} "
              f"| {1e6 * r['wall_s'] / (n * steps):.2f} "
              f"| {r['solver_bytes_per_particle'] / 1024:.2f} | {r['maxrss_kb'] / n:.2f} |",
              flush=True)  # fmt: skip


def busy() -> None:
    """The default thread count against --threads 1 with a CPU hog on one core beside it
    (issue 13: the default must not be slower than one thread on a loaded machine)."""
    print("\n| beside a CPU hog | particles | default: threads | default s/step "
          "| 1 thread s/step | ratio |")  # fmt: skip
    print("|---|---|---|---|---|---|")
    hog = subprocess.Popen([sys.executable, "-c", "while 1: pass"])
    try:
        time.sleep(1.0)
        for name in ("tnt_slab_1d", "shaped_charge_3d_quarter"):
            pairs = [(bench(name, None), bench(name, 1)) for _ in range(REPEATS)]  # alternated
            auto = sorted((a["seconds_per_step"], a["threads"]) for a, _ in pairs)[REPEATS // 2]
            one = sorted(b["seconds_per_step"] for _, b in pairs)[REPEATS // 2]
            print(f"| {name} | {pairs[0][0]['n_particles']} | {auto[1]} | {auto[0]:.4g} "
                  f"| {one:.4g} | {auto[0] / one:.2f} |", flush=True)  # fmt: skip
    finally:
        hog.kill()


def startup() -> dict:
    """Wall time of a whole `fvsph run cases/tnt_slab_1d.toml` (a fresh process) with an empty
    Numba cache (a new NUMBA_CACHE_DIR, so the checkout's cache is left alone), then the median
    of three warm runs."""
    with tempfile.TemporaryDirectory(prefix="fvsph-bench-") as tmp:
        cmd = [sys.executable, "-m", "fvsph_cli.cli", "run", str(ROOT / "cases/tnt_slab_1d.toml"),
               "-o", str(Path(tmp) / "slab"), "-q", "--force"]  # fmt: skip
        env = dict(os.environ, NUMBA_CACHE_DIR=str(Path(tmp) / "numba-cache"))
        walls = []
        for _ in range(4):
            t0 = time.perf_counter()
            subprocess.run(cmd, capture_output=True, check=True, env=env)
            walls.append(time.perf_counter() - t0)
    return {"cold_s": walls[0], "warm_s": sorted(walls[1:])[1]}


def pysph(n: int) -> dict | None:
    py = ROOT / ".venv-pysph" / "bin" / "python"
    script = ROOT / "benchmarks" / "pysph_sedov.py"
    if not (py.exists() and script.exists()):
        print("PySPH: .venv-pysph or benchmarks/pysph_sedov.py missing; skipped", file=sys.stderr)
        return None
    env = dict(os.environ, OMP_NUM_THREADS="2")
    res = subprocess.run(
        [str(py), str(script), "--n", str(n)], capture_output=True, text=True, env=env, check=True
    )
    return json.loads(res.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="the quarter charge and the slab only")
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    ap.add_argument("--pysph", action="store_true", help="also PySPH's tsph on the Sedov case")
    ap.add_argument("--no-startup", action="store_true", help="skip the cold-cache start-up")
    ap.add_argument("--scaling", action="store_true", help="also N = 10k/40k/150k, 1/2 threads")
    ap.add_argument("--busy", action="store_true", help="also default threads beside a CPU hog")
    ap.add_argument("--whole", action="store_true", help="also whole charge runs (minutes)")
    args = ap.parse_args()
    names = ["shaped_charge_3d_quarter", "tnt_slab_1d"] if args.quick else list(BENCHES)
    cpu = next((ln.split(":", 1)[1].strip() for ln in open("/proc/cpuinfo")
                if ln.startswith("model name")), platform.processor())  # fmt: skip
    print(
        f"fvsph benchmarks, {time.strftime('%Y-%m-%d')}, {cpu}, {os.cpu_count()} cores, "
        f"{args.threads} threads"
    )
    print(
        "| case | particles | mean neighbours | threads | steps | s/step | particle-steps/s "
        "| pair interactions/s | solver KiB/particle | peak RSS KiB/particle |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    rows = {}
    for name in names:
        r = rows[name] = bench(name, args.threads)
        print(
            f"| {name} | {r['n_particles']} | {r['mean_neighbours']:.1f} | {r['threads']} "
            f"| {r['steps']} | {r['seconds_per_step']:.4g} | {r['particle_steps_per_s']:.3g} "
            f"| {r['pairs_per_s']:.3g} | {r['solver_kb_per_particle']:.2f} "
            f"| {r['peak_kb_per_particle']:.2f} |",
            flush=True,
        )
    if args.scaling:
        scaling(args.threads)
    if args.whole:
        whole_runs(args.threads)
    if args.busy:
        busy()
    if not args.no_startup:
        s = startup()
        print(
            f"\nwhole run (`fvsph run cases/tnt_slab_1d.toml`, a new process): cold Numba "
            f"cache {s['cold_s']:.1f} s, warm {s['warm_s']:.2f} s (median of 3)"
        )
    if args.pysph and "sedov_3d (whole cube)" in rows:
        ours = rows["sedov_3d (whole cube)"]
        theirs = pysph(ours["n_particles"])
        if theirs:
            ratio = ours["particle_steps_per_s"] / theirs["particle_steps_per_s"]
            their_pairs = theirs["particle_steps_per_s"] * theirs["mean_neighbours"]
            print(
                f"\nSedov 3D, {ours['n_particles']} particles: fvsph "
                f"{ours['particle_steps_per_s']:.3g} particle-steps/s, PySPH tsph "
                f"{theirs['particle_steps_per_s']:.3g} ({theirs}); ratio {ratio:.2f}; "
                f"per pair interaction {ours['pairs_per_s']:.3g} against {their_pairs:.3g}/s: "
                f"ratio {ours['pairs_per_s'] / their_pairs:.2f}"
            )


if __name__ == "__main__":
    main()
