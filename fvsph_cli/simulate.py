"""Run or resume a resolved case in an output directory (orchestration only; physics lives in
solver/): particles, signals, progress, checkpoints, summary."""

import logging
import os
import platform
import signal
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from fvsph_cli import __version__
from fvsph_cli.burn import unreacted_eos
from fvsph_cli.case import CaseError, dump_case, loads_case
from fvsph_cli.case.params import case_params
from fvsph_cli.case.plausible import check_particles, has_unreacted
from fvsph_cli.interrupt import handling, may_raise, raise_pending
from fvsph_cli.io.atomic import write_error
from fvsph_cli.io.checkpoint import (
    CHECKPOINT,
    PREVIOUS,
    CheckpointError,
    read_checkpoint,
    restore_state,
    write_checkpoint,
)
from fvsph_cli.io.clear import remove_stale_tmp
from fvsph_cli.io.output import OutputDir, attach_log
from fvsph_cli.solver.run import Run
from fvsph_cli.solver.state import State, build_state
from fvsph_cli.threads import choose_threads

log = logging.getLogger("fvsph")
BYTES_PER_PARTICLE = 4096  # state, ghosts, neighbour lists and rate work arrays, generously


def energy_mass(state: State) -> dict:
    return {
        "kinetic": state.kinetic_energy(),
        "internal": state.internal_energy(),
        "total": state.kinetic_energy() + state.internal_energy(),
        "mass": state.total_mass(),
        "momentum": state.momentum().tolist(),
    }


def balance(initial: dict, final: dict) -> dict:
    e0, e1 = initial["total"], final["total"]
    m0, m1 = initial["mass"], final["mass"]
    return {
        "energy": {
            "initial": e0,
            "final": e1,
            "kinetic_final": final["kinetic"],
            "internal_final": final["internal"],
            "relative_error": (e1 - e0) / abs(e0) if e0 else 0.0,
        },
        "mass": {"initial": m0, "final": m1, "relative_error": (m1 - m0) / m0 if m0 else 0.0},
        "momentum_final": final["momentum"],
    }


def solver_bytes(state: State, evaluator) -> int:
    """Bytes of the state's arrays and the evaluator's buffers (the solver's memory; the
    interpreter, NumPy, Numba and LLVM come on top: about 180 MB for the 1D slab)."""
    arrays = sum(a.nbytes for a in vars(state).values() if isinstance(a, np.ndarray))
    return arrays + evaluator.ws.nbytes


def available_memory() -> int:
    """Bytes of physical memory available now (total memory where that is unknown)."""
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError):  # pragma: no cover - non-POSIX
        return 1 << 62


def prepare(case: dict) -> State:
    """Particles for the case, refusing before allocation what cannot fit in memory and after
    filling bodies that come out empty, overlap, or detonators off the explosive
    (case/plausible.py). Raises CaseError (bad input, exit 2)."""
    total = 0
    for k, body in enumerate(case_params(case).bodies):
        total += int(body.particles)
        need = total * BYTES_PER_PARTICLE
        if need > available_memory():
            raise CaseError(
                f"{total} particles need about {need / 2**30:.1f} GiB, more than the "
                f"{available_memory() / 2**30:.1f} GiB of memory available",
                f"bodies.{k}.particles",
                body.particles,
                "fewer particles (a larger spacing)",
            )
    state = build_state(case)
    counts = np.bincount(state.body, minlength=len(case_params(case).bodies))
    for k, count in enumerate(counts):
        if count == 0:
            raise CaseError(
                "no particles left in this body (subtract removes it all)",
                f"bodies.{k}",
                None,
                "a shape with volume left after subtract",
            )
    check_walls(state)
    check_particles(case, state)
    return state


def check_walls(state: State) -> None:
    """Every particle strictly on the material side of every wall (the mirror ghosts need
    it); raises CaseError naming the wall otherwise."""
    distance = state.geometry.inside(state.x)
    for k in range(distance.shape[1]):
        behind = int((distance[:, k] <= 0.0).sum())
        if behind:
            both = behind < state.n
            problem = f"{behind} of {state.n} particles lie on or behind this wall" + (
                " (particles on both sides)" if both else " (its normal points away from them)"
            )
            allowed = "a wall with every particle on the side its normal points to"
            raise CaseError(problem, f"walls.{k}", None, allowed)


class Progress:
    """A one-line progress report on a terminal (never into log files); quiet under -q."""

    def __init__(self, enabled: bool, interval: float = 0.5):
        self.enabled = enabled
        self.interval = interval
        self.wall0 = time.perf_counter()
        self.frac0 = None
        self.last = 0.0
        self.shown = False

    def __call__(self, state: State, dt: float, frac: float) -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        if self.frac0 is None:
            self.frac0 = frac
        if now - self.last < self.interval:
            return
        self.last = now
        done = max(frac - self.frac0, 1e-12)
        eta = (now - self.wall0) * (1.0 - frac) / done
        sys.stderr.write(
            f"\r  t = {state.t:.4g} s ({100 * frac:5.1f}%)  step {state.step}  dt = {dt:.3g} s"
            f"  N = {state.n}  ETA {eta:6.0f} s "
        )
        sys.stderr.flush()
        self.shown = True

    def close(self) -> None:
        if self.shown:
            sys.stderr.write("\n")
            sys.stderr.flush()


class StopRequest:
    """A request to stop after the current step: from SIGINT/SIGTERM, or from `event` (a
    sweep's workers leave Ctrl-C to their parent, which sets it). It may come before the
    Run exists (Numba compiles while the Run is built): the Run takes it over when attached."""

    def __init__(self, event=None):
        self.event = event
        self.requested = False
        self.stepping = False  # a step has been taken: from now on a stop saves work
        self.run: Run | None = None

    def attach(self, run: Run) -> None:
        self.run = run
        self.poll()

    def poll(self) -> None:
        if self.event is not None and self.event.is_set():
            self.requested = True
        if self.run is not None and self.requested:
            self.run.stop_requested = True


@contextmanager
def graceful_signals(stop: StopRequest, ctrl_c: bool = True):
    """SIGINT/SIGTERM ask the run to stop after the current step (then it checkpoints); a
    second SIGINT stops at once. Before the first step (Numba compiling, the first rates)
    there is nothing to save, and a signal stops at once (KeyboardInterrupt). `ctrl_c=False`:
    SIGTERM only (a sweep's worker, whose parent answers Ctrl-C)."""

    def handler(signum, frame):
        at_once = not stop.stepping or (stop.requested and signum == signal.SIGINT)
        if not stop.requested and not at_once:
            log.info("signal %d: stopping after this step and writing a checkpoint", signum)
        stop.requested = True  # where it may not raise, the run stops before its first step
        stop.poll()
        if at_once and may_raise(frame):
            raise KeyboardInterrupt

    which = (signal.SIGINT, signal.SIGTERM) if ctrl_c else (signal.SIGTERM,)
    if ctrl_c:
        raise_pending()  # a Ctrl-C in a C callback since the command's last check
    with handling(handler, which):
        yield


def _execute(
    case,
    case_text,
    state,
    out: OutputDir,
    outdir: Path,
    max_steps,
    verbosity,
    resume=None,
    wall_before=0.0,
    initial=None,
    stop_event=None,
    ctrl_c: bool = True,
) -> dict:
    solver = case_params(case).solver
    progress = Progress(enabled=verbosity >= 0 and sys.stderr.isatty())
    gauges = _gauges(case, state, outdir, resume)
    stop = StopRequest(stop_event)

    def on_progress(st, dt, frac):
        stop.stepping = True
        stop.poll()
        progress(st, dt, frac)

    def on_checkpoint(st, dt_next):
        if gauges is not None:
            gauges.flush()
        book = dict(
            run.book(dt_next),
            **out.bookkeeping(),
            initial=initial,
            case_text=case_text,
            wall_s=wall_before + time.perf_counter() - wall0,
        )
        write_checkpoint(outdir, st, book)
        log.debug("checkpoint at t = %.6g s, step %d", st.t, st.step)

    def on_output(st):
        out.snapshot(st)
        log.debug("snapshot %d at t = %.6g s, step %d", out.count - 1, st.t, st.step)

    wall0 = time.perf_counter()
    with graceful_signals(stop, ctrl_c):
        run = Run(
            case,
            state,
            on_output,
            max_steps=max_steps,
            on_checkpoint=on_checkpoint,
            on_progress=on_progress,
            resume=resume,
            on_step=gauges.record if gauges is not None else None,
        )
        stop.attach(run)
        try:
            status = run.run()
        except KeyboardInterrupt:  # a second Ctrl-C: stop at once, no checkpoint
            if not stop.stepping:  # still starting: no summary, nothing to resume
                raise
            run.status = status = "interrupted"
            run.reason = "interrupted at once (second SIGINT); the last checkpoint stays"
        except OSError as exc:  # disk full, read-only: the last checkpoint stays
            status = _write_failed(run, write_error(outdir, exc))
        finally:
            progress.close()
        if gauges is not None:
            try:
                gauges.flush()
            except OSError as exc:
                status = _write_failed(run, write_error(outdir, exc))
    wall = wall_before + time.perf_counter() - wall0
    st = run.stats
    summary = {
        "status": status,
        "reason": run.reason,
        "failure_code": run.failure_code,
        "bad_particle_ids": run.bad_ids,
        "method": solver.method,
        "method_label": run.evaluate.method.label(),
        "dimension": state.dim,
        "n_particles": state.n,
        "steps": state.step,
        "wall_s": wall,
        "t_final": state.t,
        "t_end": solver.t_end,
        "mean_neighbours": st.neighbours_sum / max(st.steps, 1),
        "dt_min": st.dt_min if st.steps else None,
        "dt_max": st.dt_max if st.steps else None,
        "fvsph_iterations": {
            "max": st.iterations_max,
            "mean": st.iterations_sum / max(st.steps, 1),
            "non_converged_steps": st.non_converged_steps,
        },
        "density_bound_resets": run.evaluate.bounded,  # both sides; since the start or resume
        "h_capped_particle_steps": run.evaluate.h_capped,  # solver.h_max; likewise
        # solids: particle-steps returned to the yield surface (since the start or resume),
        # and the particles failed (spall, failure strain) by the end
        "plastic_particle_steps": run.evaluate.yielded,
        "failed_particles": int(state.damage.sum()) if state.solid else 0,
        "resumed": resume is not None,
        # the solver's arrays at the end (its buffers only grow: their peak), per particle
        "solver_bytes_per_particle": solver_bytes(state, run.evaluate) / max(state.n, 1),
        "threads": _threads(),
        "version": __version__,
        "host": platform.node(),
        "cpu_count": os.cpu_count(),
    }
    summary.update(balance(initial, energy_mass(state)))
    try:
        summary = out.write_summary(summary)
    except OSError as exc:  # the run's files stand; only its summary is missing
        err = write_error(outdir / "summary.json", exc)
        log.debug("%s", err)  # the CLI says it in one line
        summary = dict(summary, snapshots=out.maxima, status="failed", reason=str(err),
                       failure_code="write_failed")  # fmt: skip
        status = "failed"
    log.info(
        "%s: %s after %d steps, t = %.4g s, wall %.2f s, energy error %.2e",
        status,
        run.reason,
        state.step,
        state.t,
        wall,
        summary["energy"]["relative_error"],
    )
    return summary


class GaugeRecorder:
    """The case's [[gauges]]: sampled at every step into OUTDIR/gauges.h5 and gauges.csv."""

    def __init__(self, case: dict, state: State, outdir: Path, resume: dict | None):
        from fvsph_cli.io.gauges import GaugeWriter, recorded_ids
        from fvsph_cli.solver.gauges import Sampler, make_gauges

        params = case_params(case)
        ids = recorded_ids(outdir) if resume is not None else None
        chosen = make_gauges(params, state, ids)
        self.sampler = Sampler(chosen, state.geometry)
        self.writer = GaugeWriter(outdir, chosen, state.step if resume is not None else None)

    def record(self, state: State) -> None:
        self.writer.add(state.step, state.t, self.sampler(state))

    def flush(self) -> None:
        self.writer.flush()


def _gauges(case: dict, state: State, outdir: Path, resume: dict | None):
    return GaugeRecorder(case, state, outdir, resume) if case_params(case).gauges else None


def _write_failed(run: Run, err: OSError) -> str:
    """The run stops on a file it cannot write; a physics failure found first keeps its code
    (its final snapshot is what could not be written)."""
    if run.status == "failed":
        run.reason = f"{run.reason}; {err}"
    else:
        run.status, run.failure_code, run.reason = "failed", "write_failed", str(err)
        run.bad_ids = []
    log.debug("%s", err)  # the CLI says it in one line
    return run.status


def run_case(
    case: dict,
    case_text: str,
    outdir: Path,
    max_steps: int | None = None,
    verbosity: int = 0,
    state: State | None = None,
    stop_event=None,
    ctrl_c: bool = True,
) -> dict:
    """Build the particles, run to t_end (or max_steps) and write OUTDIR. Returns the summary.
    `stop_event` (set: stop after the step and checkpoint) and `ctrl_c=False` serve a sweep's
    workers, whose parent handles Ctrl-C. Raises WriteError when OUTDIR cannot be set up."""
    state = state if state is not None else prepare(case)
    choose_threads(state.n)
    outdir = Path(outdir)
    output = case_params(case).output
    out = OutputDir(outdir, case_text, output.formats, output.revolved_spacing)
    handler = attach_log(outdir, verbosity)
    try:
        params = case_params(case)
        geometry = params.domain.geometry
        log.info(
            "fvsph %s: %s | method %s | %dD%s | %d particles | t_end %.4g s",
            __version__,
            params.title,
            params.solver.method,
            state.dim,
            "" if geometry == "cartesian" else f" {geometry}",
            state.n,
            params.solver.t_end,
        )
        initial = energy_mass(state)
        return _execute(case, case_text, state, out, outdir, max_steps, verbosity,
                        initial=initial, stop_event=stop_event, ctrl_c=ctrl_c)  # fmt: skip
    finally:
        _detach(handler)


def load_for_resume(outdir: Path, t_end: float | None = None) -> tuple[dict, State, dict, dict]:
    """The case (with the end time `t_end` when given), the restored state, the book and the
    attributes of OUTDIR's checkpoint (checkpoint.prev.h5 when the newest is unreadable;
    attrs["file"] says which), after checking that they belong together. Raises CaseError
    (exit 2) on any mismatch."""
    outdir = Path(outdir)
    case_file = outdir / "case.toml"
    if not case_file.exists():
        raise CaseError(f"{outdir}: not an fvsph output directory (no case.toml)")
    case_text = case_file.read_text()
    case = loads_case(case_text, source=str(case_file), written=True)
    try:
        arrays, attrs = read_checkpoint(outdir)
    except CheckpointError as exc:
        raise CaseError(str(exc)) from None
    ck_case = attrs["book"].get("case_text")
    if ck_case != case_text:
        first = _first_difference(ck_case or "", case_text)
        raise CaseError(
            f"checkpoint mismatch: {attrs['file']} was written for another case "
            f"(first difference: {first})",
            attrs["file"],
            None,
            "the checkpoint of the run whose case.toml is in OUTDIR",
        )
    state = build_state(case)
    for what, want, got in (
        ("particle count", state.n, int(attrs["n_particles"])),
        ("dimension", state.dim, int(attrs["dimension"])),
    ):
        if want != got:
            raise CaseError(
                f"checkpoint mismatch: {what} {got} in {attrs['file']}, {want} in case.toml",
                attrs["file"],
                got,
            )
    try:
        restore_state(state, arrays, attrs)
    except CheckpointError as exc:
        raise CaseError(str(exc)) from None
    if t_end is not None:
        if not t_end > state.t * (1 + 1e-12):
            raise CaseError(
                f"must be later than the checkpoint's time {state.t:.6g} s",
                "--t-end",
                t_end,
            )
        case = loads_case(case_text, [f"solver.t_end={t_end!r}"], str(case_file), written=True)
    if attrs["version"] != __version__:
        log.warning(
            "checkpoint written by fvsph %s, resuming with %s", attrs["version"], __version__
        )
    return case, state, attrs["book"], attrs


def _first_difference(a: str, b: str) -> str:
    for k, (la, lb) in enumerate(zip(a.splitlines(), b.splitlines(), strict=False), 1):
        if la != lb:
            return f"line {k}: {la!r} in the checkpoint, {lb!r} in case.toml"
    return "different lengths"


def resume_run(
    outdir: Path,
    max_steps: int | None = None,
    verbosity: int = 0,
    t_end: float | None = None,
    stop_event=None,
    ctrl_c: bool = True,
) -> dict:
    """Continue OUTDIR from its checkpoint to the case's end time, or to `t_end` (which then
    becomes the end time in OUTDIR/case.toml: a finished run is extended)."""
    outdir = Path(outdir)
    case, state, book, attrs = load_for_resume(outdir, t_end)
    choose_threads(state.n)
    case_text = dump_case(case) if t_end is not None else (outdir / "case.toml").read_text()
    output = case_params(case).output
    out = OutputDir(outdir, case_text if t_end is not None else None, output.formats,
                    output.revolved_spacing)  # fmt: skip
    out.restore(book)
    handler = attach_log(outdir, verbosity)
    try:
        _settle_checkpoints(outdir, attrs)
        log.info("resuming %s at t = %.6g s, step %d", outdir, state.t, state.step)
        if t_end is not None:
            log.info("end time now %.6g s", t_end)
        return _execute(
            case,
            case_text,
            state,
            out,
            outdir,
            max_steps,
            verbosity,
            resume=book,
            wall_before=book["wall_s"],
            initial=book["initial"],
            stop_event=stop_event,
            ctrl_c=ctrl_c,
        )
    finally:
        _detach(handler)


def _settle_checkpoints(outdir: Path, attrs: dict) -> None:
    """Before the run goes on: drop what a killed writer left, and when the newest checkpoint
    was unreadable, put the previous one in its place (the next checkpoint would otherwise
    push the bad one onto checkpoint.prev.h5, over the good one)."""
    remove_stale_tmp(outdir)
    if attrs["file"] != PREVIOUS:
        return
    log.warning(
        "%s; resuming from %s (t = %.6g s, step %d)",
        attrs["fallback_reason"] or f"{outdir / CHECKPOINT}: missing",
        PREVIOUS,
        float(attrs["t"]),
        int(attrs["step"]),
    )
    try:
        os.replace(outdir / PREVIOUS, outdir / CHECKPOINT)
    except OSError as exc:
        raise write_error(outdir / CHECKPOINT, exc) from exc


def _detach(handler: logging.Handler) -> None:
    logging.getLogger("fvsph").removeHandler(handler)
    handler.close()


def _threads() -> int:
    import numba

    return int(numba.get_num_threads())


def detonation_dt(case: dict, state: State) -> float:
    """The time step once the explosive has detonated: every explosive particle at its CJ
    state (h shrunk by (rho0 / rho_CJ)^(1/d), signal speed u + c = D_CJ plus the viscous term
    of solver.timestep with mu = 0); inf without explosive."""
    solver, best = case_params(case).solver, np.inf
    for mat, mine in zip(state.materials, state.groups, strict=True):
        if not mat.explosive or not mine.size:
            continue
        cj = mat.cj_state()
        h = state.h[mine].min() * (mat.unreacted_density() / cj.rho) ** (1.0 / state.dim)
        best = min(best, h / (cj.D + 1.2 * solver.viscosity.alpha * cj.c))
    return solver.cfl * best


def _lighting_line(case: dict, state) -> dict:
    """How the explosive lights (fvsph_cli/lighting.py), for `check`; nothing without one."""
    report = state.lighting
    if report is None or report.line_of_sight + report.around + report.unreached == 0:
        return {}
    text = f"{report.line_of_sight} in line of sight, {report.around} by a path around"
    if case_params(case).burn.model == "ignition_growth":
        booster = case_params(case).burn.ignition_growth.booster
        text = f"by the rate law (ignition and growth); by the booster ({booster:g} m): {text}"
    elif report.unreached:
        text += f", {report.unreached} NEVER (no path from a detonator)"
    return {"explosive particles lit": text}


def _unreacted_line(case: dict, state) -> dict:
    """Which explosives resist compression before they light (burn.unreacted), for `check`."""
    explosives = [mat for mat in state.materials if mat.explosive]
    if not explosives:
        return {}
    burn = case_params(case).burn
    has = [m.name for m in explosives if has_unreacted(m.values)]
    if not unreacted_eos(burn):
        text = f"no pressure until lit (burn.unreacted = {burn.unreacted!r}"
        text += ", with the volumetric burn)" if burn.unreacted == "auto" else ")"
    else:
        lacking = [m.name for m in explosives if m.name not in has]
        text = f"its own EOS: {', '.join(has) or 'none'}"
        text += f"; no pressure until lit: {', '.join(lacking)}" if lacking else ""
    return {"unlit explosive": text}


def _time_evaluations(evaluator, state, repeats: int = 2) -> tuple[float, float]:
    """Seconds per rate evaluation, and the share of the threads' CPU they got.

    On a busy (or niced) process the wall time counts the time it waited for a core, which
    the run need not: the estimate takes the smaller of wall and process CPU time, which on
    an idle machine is the wall time and on a loaded one no more than threads x the idle."""
    wall0, cpu0 = time.perf_counter(), time.process_time()
    for _ in range(repeats):
        evaluator(state)
    wall = (time.perf_counter() - wall0) / repeats
    cpu = (time.process_time() - cpu0) / repeats
    return min(wall, cpu), cpu / max(wall * _threads(), 1e-12)


def _busy_line(cpu_share: float) -> dict:
    """A warning for `check` when the timed evaluations waited for cores."""
    if cpu_share >= 0.5:
        return {}
    return {
        "machine busy": f"the timed evaluations got {cpu_share:.0%} of {_threads()} threads' "
        "CPU; the estimate counts CPU time, not the wait"
    }


def estimate(case: dict) -> dict:
    """Particle count per body, dimension, memory and an estimate of steps and wall time from
    rate evaluations at t = 0 (the first loads the Numba cache; the next two are timed)."""
    from fvsph_cli.solver.run import Evaluator, next_dt

    state = prepare(case)
    choose_threads(state.n)  # the estimate is for the threads the run will use
    evaluator = Evaluator(case, state.fields)
    info = evaluator(state)
    per_step, cpu_share = _time_evaluations(evaluator, state)
    dt0, _ = next_dt(state, case)
    dt_det = detonation_dt(case, state)
    dt = min(dt0, dt_det)
    params = case_params(case)
    steps = int(np.ceil(params.solver.t_end / dt))
    counts = np.bincount(state.body, minlength=len(params.bodies))
    per_body = {
        f"body {k} ({body.material})": int(counts[k]) for k, body in enumerate(params.bodies)
    }
    return {
        "title": params.title,
        "dimension": state.dim,
        "geometry": params.domain.geometry,
        "symmetry": ", ".join(params.domain.symmetry) or "none",
        "method": params.solver.method,
        "particles": state.n,
        **per_body,
        "mean neighbours at t = 0": round(info["mean_neighbours"], 1),
        **_lighting_line(case, state),
        **_unreacted_line(case, state),
        "initial dt (s)": f"{dt0:.3g}",
        "dt once detonated (s)": f"{dt_det:.3g}" if np.isfinite(dt_det) else "no explosive",
        "estimated steps (the smaller dt; a blast's first dt is its smallest)": steps,
        f"estimated wall time (s, {_threads()} threads, plus about 1 s start-up)": (
            f"{steps * per_step:.3g}"
        ),
        **_busy_line(cpu_share),
        "estimated memory (MB)": round(state.n * BYTES_PER_PARTICLE / 1e6 + 60, 1),
    }
