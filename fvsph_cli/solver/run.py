"""The solver loop: neighbours -> rates -> integrate -> dt, with output scheduling."""

import logging
import time
from dataclasses import dataclass, field

import numpy as np

from fvsph_cli.burn import update_burn
from fvsph_cli.neighbors import find_neighbors
from fvsph_cli.solver.ghosts import ghost_sources
from fvsph_cli.solver.integrate import first_bad, leapfrog_step
from fvsph_cli.solver.rates import METHOD_CODES, compute_rates
from fvsph_cli.solver.state import State
from fvsph_cli.solver.timestep import time_step

log = logging.getLogger("fvsph")
AXES = {"x": 0, "y": 1, "z": 2}
GHOSTED_SCALARS = ("rho", "u", "h", "m", "p", "cs")


def method_code(solver: dict) -> int:
    """Integer code of the case's method (fvsph has a consistent and the seed's literal form)."""
    if solver["method"] == "fvsph" and solver["fvsph"]["form"] == "literal":
        return METHOD_CODES["fvsph_literal"]
    return METHOD_CODES[solver["method"]]


@dataclass
class Stats:
    steps: int = 0
    neighbours_sum: float = 0.0
    iterations_max: int = 0
    iterations_sum: int = 0
    non_converged_steps: int = 0
    dt_min: float = np.inf
    dt_max: float = 0.0
    extra: dict = field(default_factory=dict)


class Evaluator:
    """Evaluates the rates of a state: burn, EOS, ghosts, neighbours, method rates."""

    def __init__(self, case: dict, stats: Stats):
        solver = case["solver"]
        self.method = method_code(solver)
        self.axes = np.array([AXES[a] for a in case["domain"]["symmetry"]], dtype=np.int64)
        self.params = {
            "alpha": solver["viscosity"]["alpha"],
            "beta": solver["viscosity"]["beta"],
            "g1": solver["heat"]["g1"],
            "g2": solver["heat"]["g2"],
            "tolerance": solver["fvsph"]["tolerance"],
            "max_iterations": solver["fvsph"]["max_iterations"],
        }
        self.stats = stats
        self.beta_burn = bool(case["burn"]["volumetric"])
        self.last_info: dict = {}

    def extended(self, state: State) -> dict:
        """Real particles followed by their mirror ghosts."""
        n = state.n
        if self.axes.shape[0]:
            src, flip = ghost_sources(state.x, state.h, n, self.axes)
        else:
            src, flip = np.zeros(0, np.int64), np.ones((0, 3))
        arrays = {
            "x": np.concatenate([state.x, state.x[src] * flip]),
            "v": np.concatenate([state.v, state.v[src] * flip]),
            "ghost_src": src,
        }
        for name in GHOSTED_SCALARS:
            arr = getattr(state, name)
            arrays[name] = np.concatenate([arr, arr[src]])
        n_all = n + src.shape[0]
        arrays["f"] = np.ones(n_all)
        arrays["acc"] = np.zeros((n, 3))
        for name in ("drho", "du", "dh", "mu_max"):
            arrays[name] = np.zeros(n_all)
        return arrays

    def __call__(self, state: State) -> dict:
        update_burn(
            state.t,
            state.t_light,
            state.ramp_time,
            state.lam,
            state.rho,
            state.rho0,
            state.rho_cj,
            self.beta_burn,
        )
        state.update_eos()
        arrays = self.extended(state)
        n = state.n
        nbr = find_neighbors(arrays["x"], arrays["h"], n, arrays["x"].shape[0], state.dim)
        info = compute_rates(self.method, state.dim, n, arrays, nbr, self.params)
        state.acc = arrays["acc"]
        for name in ("drho", "du", "dh", "mu_max", "f"):
            setattr(state, name, arrays[name][:n].copy())
        info["mean_neighbours"] = nbr[1].shape[0] / max(n, 1)
        self.last_info = info
        return info


def next_dt(state: State, case: dict) -> tuple[float, int]:
    solver = case["solver"]
    return time_step(
        state.h,
        state.cs,
        state.v,
        state.acc,
        state.mu_max,
        solver["viscosity"]["alpha"],
        solver["viscosity"]["beta"],
        solver["cfl"],
    )


def output_times(case: dict) -> list[float]:
    """Snapshot times after t = 0, always ending with t_end."""
    t_end = case["solver"]["t_end"]
    out = case["output"]
    if out.get("times"):
        times = [float(t) for t in out["times"] if t > 0.0]
    else:
        every = out["every"]
        k_max = int(np.floor(t_end / every * (1 + 1e-12)))
        times = [k * every for k in range(1, k_max + 1)]
    if not times or abs(times[-1] - t_end) > 1e-9 * t_end:
        times.append(t_end)
    return times


class Run:
    """One simulation from t = 0 to t_end, calling `on_output(state)` at every output time."""

    def __init__(self, case: dict, state: State, on_output, max_steps: int | None = None):
        self.case = case
        self.state = state
        self.stats = Stats()
        self.evaluate = Evaluator(case, self.stats)
        self.on_output = on_output
        self.max_steps = min(max_steps or case["solver"]["max_steps"], case["solver"]["max_steps"])
        self.status = "running"
        self.reason = ""
        self.bad_ids: list[int] = []

    def account(self, info: dict, dt: float) -> None:
        s = self.stats
        s.steps += 1
        s.neighbours_sum += info["mean_neighbours"]
        s.iterations_max = max(s.iterations_max, info["iterations"])
        s.iterations_sum += info["iterations"]
        if (
            info["iterations"] >= self.evaluate.params["max_iterations"]
            and info["change"] > (self.evaluate.params["tolerance"])
        ):
            s.non_converged_steps += 1
        s.dt_min = min(s.dt_min, dt)
        s.dt_max = max(s.dt_max, dt)

    def run(self) -> str:
        state = self.state
        t_end = self.case["solver"]["t_end"]
        times = [t for t in output_times(self.case) if t > state.t * (1 + 1e-12)]
        info = self.evaluate(state)
        if state.step == 0:
            self.stats.neighbours_sum += 0.0
            self.on_output(state)
        dt, _ = next_dt(state, self.case)
        wall0 = time.perf_counter()
        last_report = wall0
        while times:
            if state.step >= self.max_steps:
                self.status, self.reason = "stopped", f"reached max_steps = {self.max_steps}"
                break
            t_next = times[0]
            step_dt = min(dt, t_next - state.t)
            info = leapfrog_step(state, step_dt, self.evaluate)
            self.account(info, step_dt)
            bad = first_bad(state)
            if bad is not None:
                self.status = "failed"
                self.reason = f"{bad[0]} at t = {state.t:.6g} s, step {state.step}"
                self.bad_ids = [int(i) for i in bad[1][:20]]
                break
            if t_next - state.t <= 1e-9 * t_end:
                state.t = t_next  # land exactly on the output time
                times.pop(0)
                state.update_eos()
                self.on_output(state)
            dt, _ = next_dt(state, self.case)
            now = time.perf_counter()
            if now - last_report > 5.0:
                last_report = now
                frac = state.t / t_end
                eta = (now - wall0) * (1 - frac) / max(frac, 1e-12)
                log.info(
                    "t = %.4g s (%.1f%%)  step %d  dt = %.3g s  N = %d  ETA %.0f s",
                    state.t,
                    100 * frac,
                    state.step,
                    dt,
                    state.n,
                    eta,
                )
        else:
            self.status, self.reason = "done", "reached t_end"
        if self.status != "done":
            state.update_eos()
            self.on_output(state)
        return self.status
