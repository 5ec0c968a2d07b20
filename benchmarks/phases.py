"""Where one step's time goes: each Numba phase of the rate evaluation timed in process.

    python benchmarks/phases.py CASE [--set KEY=VALUE ...] [--steps N] [--threads N]
        [--checkpoint OUTDIR]

Runs a few warm-up steps of the case (or starts from the last checkpoint of OUTDIR), then
N more steps with every timed phase wrapped in a timer; prints the median milliseconds per
step of each phase and of the whole step, with the neighbour counts.
"""

import argparse
import statistics
import time
from collections import defaultdict

import numpy as np

PHASES = {  # module -> functions timed there (module globals, so that callers see the wrap)
    "fvsph_cli.solver.evaluate": (
        "morton_keys",
        "radix_argsort",
        "gather_rows",
        "build_tree",
        "gather_pairs",
        "number_ghosts",
        "compact_pairs",
        "pack_rows",
        "lower_counts",
        "full_rows",
        "ghost_indices",
        "scatter_rates",
        "fill_ghosts",
    ),  # fmt: skip
    "fvsph_cli.methods.pairs": (
        "continuity_pass",
        "force_pass",
        "copy_to_ghosts",
        "fill_geometry",
        "fill_partners",
        "particle_terms",
    ),
    "fvsph_cli.methods.rings": ("ring_areas", "ring_force_pass", "curvilinear_terms"),
    "fvsph_cli.eos.jwl": ("update",),
    "fvsph_cli.burn": ("update_burn",),
    "fvsph_cli.methods.fvsph": ("close_consistent",),
}
TIMES: dict[str, list[float]] = defaultdict(list)


def _wrap(module, name):
    fn = getattr(module, name, None)
    if fn is None:  # a phase of another version of the code (compare with a checkout)
        return

    def timed(*args, **kwargs):
        t0 = time.perf_counter()
        out = fn(*args, **kwargs)
        TIMES[name][-1] += time.perf_counter() - t0
        return out

    setattr(module, name, timed)


def main() -> None:
    import importlib

    from fvsph_cli.case import load_case
    from fvsph_cli.simulate import load_for_resume, prepare
    from fvsph_cli.solver.evaluate import Evaluator
    from fvsph_cli.solver.integrate import leapfrog_step
    from fvsph_cli.solver.run import next_dt
    from fvsph_cli.threads import fix_threads

    ap = argparse.ArgumentParser()
    ap.add_argument("case", nargs="?")
    ap.add_argument("--set", action="append", default=[], dest="overrides")
    ap.add_argument("--steps", type=int, default=5)
    ap.add_argument("--warmup", type=int, default=2)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--checkpoint", help="start from the last checkpoint of this run folder")
    args = ap.parse_args()
    fix_threads(args.threads)
    if args.checkpoint:
        from pathlib import Path

        case, state, _, _ = load_for_resume(Path(args.checkpoint))
    else:
        case = load_case(args.case, args.overrides)
        state = prepare(case)
    evaluator = Evaluator(case)
    info = evaluator(state)
    for _ in range(args.warmup):
        dt, _ = next_dt(state, case)
        leapfrog_step(state, dt, evaluator)
    for mod, names in PHASES.items():
        module = importlib.import_module(mod)
        for name in names:
            _wrap(module, name)
    whole = []
    for _ in range(args.steps):
        for name in {n for names in PHASES.values() for n in names}:
            TIMES[name].append(0.0)
        dt, _ = next_dt(state, case)
        t0 = time.perf_counter()
        info = leapfrog_step(state, dt, evaluator)
        whole.append(time.perf_counter() - t0)
    print(f"{state.n} particles, {info['mean_neighbours']:.1f} mean neighbours, "
          f"{args.threads} threads, t = {state.t:.4g}, step {state.step}")  # fmt: skip
    rows = sorted(((statistics.median(v), k) for k, v in TIMES.items() if any(v)), reverse=True)
    for ms, name in rows:
        print(f"  {name:18s} {1e3 * ms:8.2f} ms")
    print(f"  {'whole step':18s} {1e3 * statistics.median(whole):8.2f} ms")
    counts = np.diff(evaluator.ws.get("nb_start", state.n + 1, np.int64)[: state.n + 1])
    print(f"  lists: mean {counts.mean():.1f}, max {counts.max()}, cap {evaluator.cap}")


if __name__ == "__main__":
    main()
