"""Would a Verlet list pay here? How often a pair list built with a skin would need rebuilding.

    python benchmarks/verlet_skin.py CASE [--set KEY=VALUE ...] [--skins 0.1,0.2,0.3]

Runs the case to its end and, for each skin s, rebuilds an imagined list whenever a particle
has moved (plus twice its growth of h) more than s times its h at the last rebuild: the list
built within 2 (1 + s) max(h_i, h_j) then still holds every pair within 2 max(h_i, h_j)
(docs/performance.md, "Verlet lists"). Prints, for each skin, the steps, the rebuilds, the
mean steps between them and the candidate pairs per neighbour, (1 + s)^3 in 3D.
"""

import argparse

import numpy as np


def main() -> None:
    from fvsph_cli.case import load_case
    from fvsph_cli.simulate import prepare
    from fvsph_cli.solver.evaluate import Evaluator
    from fvsph_cli.solver.integrate import leapfrog_step
    from fvsph_cli.solver.run import next_dt

    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--set", action="append", default=[], dest="overrides")
    ap.add_argument("--skins", default="0.1,0.2,0.3,0.5")
    ap.add_argument("--max-steps", type=int, default=10**9)
    args = ap.parse_args()
    skins = [float(s) for s in args.skins.split(",")]
    case = load_case(args.case, args.overrides)
    state = prepare(case)
    evaluator = Evaluator(case)
    evaluator(state)
    t_end = case["solver"]["t_end"]
    built = {s: (state.x.copy(), state.h.copy()) for s in skins}
    rebuilds = dict.fromkeys(skins, 0)
    steps = 0
    while state.t < t_end * (1 - 1e-12) and steps < args.max_steps:
        dt, _ = next_dt(state, case)
        dt = min(dt, t_end - state.t)
        leapfrog_step(state, dt, evaluator)
        steps += 1
        for s in skins:
            x0, h0 = built[s]
            moved = np.linalg.norm(state.x - x0, axis=1) + 2.0 * np.maximum(state.h - h0, 0.0)
            if np.any(moved > s * h0):
                rebuilds[s] += 1
                built[s] = (state.x.copy(), state.h.copy())
    dim = state.dim
    print(f"{args.case}: {state.n} particles, {steps} steps to t = {state.t:.4g}")
    print("| skin s | rebuilds | steps per rebuild | candidates per neighbour, (1 + s)^d |")
    print("|---|---|---|---|")
    for s in skins:
        per = steps / max(rebuilds[s], 1)
        print(f"| {s} | {rebuilds[s]} | {per:.2f} | {(1 + s) ** dim:.2f} |")


if __name__ == "__main__":
    main()
