"""The solver loop: neighbours -> rates -> integrate -> dt, with output scheduling."""

import logging
import time
from dataclasses import dataclass

import numpy as np

from fvsph_cli.case.params import case_params
from fvsph_cli.methods import METHODS
from fvsph_cli.solver.evaluate import Evaluator
from fvsph_cli.solver.failures import Failure
from fvsph_cli.solver.integrate import first_bad, leapfrog_step
from fvsph_cli.solver.state import State
from fvsph_cli.solver.timestep import time_step

log = logging.getLogger("fvsph")
__all__ = ["Evaluator", "Run", "Failure", "Stats", "next_dt", "output_times"]


@dataclass
class Stats:
    steps: int = 0
    neighbours_sum: float = 0.0
    iterations_max: int = 0
    iterations_sum: int = 0
    non_converged_steps: int = 0
    dt_min: float = np.inf
    dt_max: float = 0.0


def next_dt(state: State, case) -> tuple[float, int]:
    """(dt, the limiting particle) of a state; `case` is the resolved case or its typed
    parameters."""
    solver = _params(case).solver
    own = METHODS[solver.method].time_step_coefficients
    alpha, beta = own if own is not None else (solver.viscosity.alpha, solver.viscosity.beta)
    return time_step(state.h, state.cs, state.v, state.acc, state.mu_max, alpha, beta, solver.cfl)


def _no_memory(err: MemoryError) -> str:
    """The reason of a MemoryError: numpy's message names the array it could not allocate."""
    return f"out of memory ({err})" if str(err) else "out of memory"


def _params(case):
    return case_params(case) if isinstance(case, dict) else case


def output_times(case) -> list[float]:
    """Snapshot times after t = 0, always ending with t_end."""
    params = _params(case)
    t_end = params.solver.t_end
    out = params.output
    if out.times:
        times = [float(t) for t in out.times if t > 0.0]
    else:
        every = out.every
        k_max = int(np.floor(t_end / every * (1 + 1e-12)))
        times = [k * every for k in range(1, k_max + 1)]
    if not times or abs(times[-1] - t_end) > 1e-9 * t_end:
        times.append(t_end)
    return times


H_COLLAPSE = 1e-3  # h below this fraction of its initial value: the run has collapsed
DT_FLOOR = 1e-6  # default dt floor, as a fraction of the first time step


class Run:
    """One simulation to t_end. Hooks: `on_output(state)` at every output time,
    `on_checkpoint(state, dt_next)` when a checkpoint is due, `on_progress(state, dt, frac)`,
    `on_step(state)` at t = 0 (a fresh run) and after every step that passed its checks.

    `resume` (a checkpoint's book) continues a run where it stopped, bit for bit.
    """

    def __init__(
        self,
        case: dict,
        state: State,
        on_output,
        max_steps: int | None = None,
        on_checkpoint=None,
        on_progress=None,
        resume: dict | None = None,
        on_step=None,
    ):
        self.params = params = case_params(case)
        self.state = state
        self.stats = Stats()
        self.evaluate = Evaluator(case, state.fields)
        self.on_output = on_output
        self.on_checkpoint = on_checkpoint or (lambda state, dt: None)
        self.on_progress = on_progress or (lambda state, dt, frac: None)
        self.on_step = on_step or (lambda state: None)
        cap = params.solver.max_steps
        self.max_steps = min(max_steps, cap) if max_steps else cap
        self.failure_code: str | None = None
        self.status = "running"
        self.reason = ""
        self.bad_ids: list[int] = []
        self.stop_requested = False
        self.resume = resume
        self.dt_first = None
        self.next_checkpoint = params.output.checkpoint_every
        if resume is not None:
            self.stats = Stats(**resume["stats"])
            self.dt_first = resume["dt_first"]
            self.next_checkpoint = resume["next_checkpoint"]

    def book(self, dt_next: float) -> dict:
        """What a checkpoint must hold, beyond the state, to continue this run exactly."""
        st = self.stats
        return {
            "dt_next": dt_next,
            "dt_first": self.dt_first,
            "next_checkpoint": self.next_checkpoint,
            "stats": {k: getattr(st, k) for k in Stats.__dataclass_fields__},
        }

    def account(self, info: dict, dt: float) -> None:
        s = self.stats
        s.steps += 1
        s.neighbours_sum += info["mean_neighbours"]
        s.iterations_max = max(s.iterations_max, info["iterations"])
        s.iterations_sum += info["iterations"]
        s.dt_min = min(s.dt_min, dt)
        s.dt_max = max(s.dt_max, dt)

    def check_state(self, info: dict) -> None:
        """Failure detection after every step; raises Failure."""
        state = self.state
        bad = first_bad(state, H_COLLAPSE)
        if bad is not None:
            raise bad
        if state.geometry.walls:
            behind = (state.geometry.inside(state.x) <= 0.0).any(axis=1)
            if behind.any():
                raise Failure("through_wall", "a particle crossed a wall", state.ids[behind])
        if state.geometry.curvature:
            # a ring (shell) at r <= 0 has no volume and its hoop terms divide by r: the axis
            # is a mirror its ghosts need it outside of, as a wall's
            crossed = state.x[:, 0] <= 0.0
            if crossed.any():
                raise Failure("axis_crossed", "a ring (shell) reached or crossed the axis "
                              "(r <= 0)", state.ids[crossed])  # fmt: skip
        method = self.evaluate.method
        if not method.iteration:
            return
        if info["iterations"] >= method.max_iterations and info["change"] > method.tolerance:
            self.stats.non_converged_steps += 1
            raise Failure(
                "not_converged",
                f"rho/h iteration did not converge: relative change {info['change']:.3g} "
                f"after {info['iterations']} iterations ({method.iteration}.tolerance "
                f"{method.tolerance:g})",
                [state.ids[info["worst"]]],
            )

    def check_dt(self, dt_next: float) -> None:
        state = self.state
        floor = self.params.solver.dt_min or DT_FLOOR * self.dt_first
        if dt_next < floor:
            _, arg = next_dt(state, self.params)
            raise Failure(
                "dt_floor",
                f"time step {dt_next:.3g} s fell below the floor {floor:.3g} s",
                [state.ids[arg]],
            )

    def start(self) -> tuple[float, list[float]]:
        """Rates, dt and remaining output times at the start (fresh or resumed)."""
        state = self.state
        times = [t for t in output_times(self.params) if t > state.t * (1 + 1e-12)]
        if self.resume is not None:
            return self.resume["dt_next"], times
        self.evaluate(state)
        self.on_output(state)
        self.on_step(state)
        dt, _ = next_dt(state, self.params)
        self.dt_first = dt
        return dt, times

    def checkpoint_due(self, wall_since: float) -> bool:
        ck_wall = self.params.output.checkpoint_wall
        if self.state.t >= self.next_checkpoint * (1 - 1e-12):
            every = self.params.output.checkpoint_every
            while self.next_checkpoint <= self.state.t * (1 + 1e-12):
                self.next_checkpoint += every
            return True
        return ck_wall > 0 and wall_since >= ck_wall

    def run(self) -> str:
        state = self.state
        t_end = self.params.solver.t_end
        last_ck = time.perf_counter()
        checkpointed_step = -1
        try:
            dt, times = self.start()  # the first evaluation may fail too (h_runaway)
            while times:
                if state.step >= self.max_steps:
                    self.status, self.reason = "stopped", f"reached max_steps = {self.max_steps}"
                    break
                if self.stop_requested:
                    self.status, self.reason = "interrupted", "interrupted by a signal"
                    break
                t_next = times[0]
                step_dt = min(dt, t_next - state.t)
                info = leapfrog_step(state, step_dt, self.evaluate)
                self.account(info, step_dt)
                self.check_state(info)
                self.on_step(state)
                if t_next - state.t <= 1e-9 * t_end:
                    state.t = t_next  # land exactly on the output time
                    times.pop(0)
                    state.update_eos()
                    self.on_output(state)
                dt, _ = next_dt(state, self.params)
                self.check_dt(dt)
                if self.checkpoint_due(time.perf_counter() - last_ck):
                    self.on_checkpoint(state, dt)
                    last_ck = time.perf_counter()
                    checkpointed_step = state.step
                self.on_progress(state, dt, state.t / t_end)
            else:
                self.status, self.reason = "done", "reached t_end"
        except (Failure, MemoryError) as err:
            fail = err if isinstance(err, Failure) else Failure("out_of_memory", _no_memory(err))
            self.status = "failed"
            self.failure_code = fail.code
            self.reason = f"{fail.reason} at t = {state.t:.6g} s, step {state.step}"
            self.bad_ids = fail.ids
            state.update_eos()
            self.on_output(state)
            return self.status
        if self.status != "done":
            state.update_eos()
        # a checkpoint at every stop: done (nothing lost), stopped or interrupted (to resume)
        if checkpointed_step != state.step:
            self.on_checkpoint(state, dt)
        if self.status == "stopped":
            self.on_output(state)
        return self.status
