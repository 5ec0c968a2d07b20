"""The `fvsph` command line (click commands only; no physics here)."""

import json
import os
import signal
import sys
import time
import tomllib
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

EXIT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130


def _exit_at_once(signum, frame) -> None:
    os.write(2, b"fvsph: interrupted\n")
    os._exit(EXIT_INTERRUPTED)


# Importing Numba (below, through the case module) takes about a second; a Ctrl-C then has
# nothing to save and must not end in a traceback. Only as the program itself (not when a test
# imports this module), and not where Ctrl-C is ignored (a background job).
if (__name__ == "__main__" or Path(sys.argv[0]).name == "fvsph") and (
    signal.getsignal(signal.SIGINT) is signal.default_int_handler
):
    signal.signal(signal.SIGINT, _exit_at_once)

import click  # noqa: E402

from fvsph_cli import __version__  # noqa: E402
from fvsph_cli.case import CaseError, dump_case, load_case  # noqa: E402
from fvsph_cli.case.errors import CaseWarning  # noqa: E402
from fvsph_cli.interrupt import PENDING, note, raise_pending  # noqa: E402
from fvsph_cli.io.atomic import WriteError, check_writable  # noqa: E402
from fvsph_cli.io.clear import clear_run, existing_run  # noqa: E402
from fvsph_cli.threads import SERIAL_BELOW, fix_threads  # noqa: E402


def _fail_input(message: str) -> None:
    click.echo(f"error: {message}", err=True)
    sys.exit(EXIT_BAD_INPUT)


def _load(case_file: str, overrides: tuple[str, ...]) -> dict:
    try:
        return load_case(case_file, list(overrides))
    except CaseError as exc:
        _fail_input(str(exc))
    except OSError as exc:
        _fail_input(f"{case_file}: cannot read: {exc.strerror}")


@contextmanager
def _case_warnings(case_file: str) -> Iterator[None]:
    """Print each CaseWarning raised inside as one 'warning: CASE_FILE: ...' line on stderr."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CaseWarning)
        try:
            yield
        finally:
            for item in caught:
                text = str(item.message)
                if issubclass(item.category, CaseWarning):
                    text = text if text.startswith(case_file) else f"{case_file}: {text}"
                    click.echo(f"warning: {text}", err=True)
                else:
                    warnings.showwarning(item.message, item.category, item.filename, item.lineno)


THREADS_HELP = (
    f"Numba threads (default: 1 below {SERIAL_BELOW:,} particles, else the cores idle at start-up)."
)


def _set_threads(threads: int | None) -> None:
    """--threads N fixes the count; without it a run picks one (fvsph_cli/threads.py)."""
    if threads is None:
        return
    import numba

    limit = numba.config.NUMBA_NUM_THREADS
    if not 1 <= threads <= limit:
        _fail_input(f"--threads: must be in [1, {limit}]; got {threads}")
    fix_threads(threads)


def _fail_write(error: WriteError) -> None:
    """A fault of the disk, not of the input: one line, exit 1."""
    click.echo(f"fvsph: error: {error}", err=True)
    sys.exit(EXIT_FAILED)


def _forget_interrupt() -> None:
    """Before exiting 130 after a caught Ctrl-C: CPython remembers a KeyboardInterrupt that
    went through a nested PyRun_* call (some imports run code that way) and would then end
    the process by SIGINT (exit -2) whatever the exit code; running any code through
    PyRun_SimpleString resets that flag."""
    import ctypes

    ctypes.pythonapi.PyRun_SimpleString(b"")


class _Commands(click.Group):
    """Ctrl-C anywhere (imports, Numba compiling, a sweep) exits 130, and a file that cannot
    be written ends in one line and exit 1, never a traceback. (Click would turn Ctrl-C into
    "Aborted!" and exit 1.)"""

    def invoke(self, ctx: click.Context):
        old = signal.getsignal(signal.SIGINT)
        mine = old in (_exit_at_once, signal.default_int_handler)  # not where it is ignored
        if mine:
            PENDING.clear()
            signal.signal(signal.SIGINT, note)
        try:
            result = super().invoke(ctx)
            raise_pending()  # one that came in a C callback after the last check
            return result
        except KeyboardInterrupt:
            click.echo("fvsph: interrupted", err=True)
            _forget_interrupt()
            ctx.exit(EXIT_INTERRUPTED)
        except WriteError as exc:
            _fail_write(exc)
        finally:
            PENDING.clear()  # a command's Ctrl-Cs are its own (tests run many in one process)
            if mine:
                signal.signal(signal.SIGINT, old)


@click.group(cls=_Commands, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="fvsph")
def main() -> None:
    """fvsph: SPH simulation of high-explosive detonation (standard SPH and FVSPH)."""


@main.command()
@click.argument("case_file", type=click.Path(dir_okay=False))
@click.option("-o", "--outdir", type=click.Path(file_okay=False), help="Default: runs/<stem>/.")
@click.option(
    "--set",
    "overrides",
    multiple=True,
    metavar="KEY.PATH=VALUE",
    help="Override a case key with a TOML value (repeatable).",
)
@click.option("--threads", type=int, help=THREADS_HELP)
@click.option("--max-steps", type=click.IntRange(min=1), help="Stop after this many steps.")
@click.option("-q", "--quiet", is_flag=True, help="Log to OUTDIR/log.txt only.")
@click.option("-v", "--verbose", is_flag=True, help="More detail on the terminal.")
@click.option("--force", is_flag=True, help="Overwrite a run already in OUTDIR.")
def run(case_file, outdir, overrides, threads, max_steps, quiet, verbose, force) -> None:
    """Run CASE_FILE to its end time and write snapshots, summary and log to OUTDIR."""
    with _case_warnings(case_file):
        case = _load(case_file, overrides)
        _set_threads(threads)
        from fvsph_cli.simulate import prepare, run_case

        try:
            state = prepare(case)  # refuses what does not fit before OUTDIR is touched
        except CaseError as exc:
            _fail_input(f"{case_file}: {exc}" if not exc.source else str(exc))
        raise_pending()  # a Ctrl-C noted in a C callback (checked between start-up phases)
    outdir = Path(outdir or Path("runs") / Path(case_file).stem)
    found = existing_run(outdir)
    if found and not force:  # the case's own errors first: they are what to fix
        _fail_input(f"{outdir} holds a run ({found}); --force overwrites it, "
                    f"fvsph resume {outdir} continues it")  # fmt: skip
    check_writable(outdir)  # a read-only disk: one line, exit 1, before any work
    clear_run(outdir)
    summary = run_case(
        case,
        dump_case(case),
        outdir,
        max_steps=max_steps,
        verbosity=_verbosity(quiet, verbose),
        state=state,
    )
    _exit_for(summary, outdir)


@main.command()
@click.option("--jobs", type=click.IntRange(min=1), help="Scenes at a time (default: cores).")
@click.option("--all-methods", is_flag=True, help="Every solver.method, not only the default.")
def warmup(jobs, all_methods) -> None:
    """Compile the solver for this machine: a few tiny scenes (1D, 3D, r-z, metals) for a few
    steps each, on one thread and on two, side by side, so that the first real run does not
    wait for Numba."""
    from fvsph_cli.methods import METHODS
    from fvsph_cli.warmup import METHODS as DEFAULT
    from fvsph_cli.warmup import warm

    methods = tuple(METHODS) if all_methods else DEFAULT
    click.echo(f"compiling for {len(methods)} method(s); the Numba cache is kept for later runs")
    t0 = time.perf_counter()
    ok = warm(methods, jobs, report=click.echo)
    click.echo(f"{'done' if ok else 'FAILED'} in {time.perf_counter() - t0:.1f} s")
    if not ok:
        sys.exit(1)


@main.command()
@click.argument("outdir", type=click.Path(file_okay=False))
@click.option("--threads", type=int, help=THREADS_HELP)
@click.option("--max-steps", type=click.IntRange(min=1), help="Stop after this many steps.")
@click.option("-q", "--quiet", is_flag=True, help="Log to OUTDIR/log.txt only.")
@click.option("-v", "--verbose", is_flag=True, help="More detail on the terminal.")
@click.option("--t-end", type=float, metavar="T",
              help="New end time (s): extends a finished run.")  # fmt: skip
def resume(outdir, threads, max_steps, quiet, verbose, t_end) -> None:
    """Continue OUTDIR from OUTDIR/checkpoint.h5 (checkpoint.prev.h5 if that is unreadable) to
    the case's end time, or to --t-end."""
    _set_threads(threads)
    from fvsph_cli.simulate import load_for_resume, resume_run

    try:
        load_for_resume(Path(outdir), t_end)  # every check before anything in OUTDIR changes
    except CaseError as exc:
        _fail_input(str(exc))
    raise_pending()
    check_writable(Path(outdir))
    summary = resume_run(
        Path(outdir), max_steps=max_steps, verbosity=_verbosity(quiet, verbose), t_end=t_end
    )
    _exit_for(summary, Path(outdir))


@main.command()
@click.argument("sweep_file", type=click.Path(dir_okay=False))
@click.option("-o", "--outdir", type=click.Path(file_okay=False),
              help="Default: the sweep file's outdir, else runs/sweeps/<stem>/.")  # fmt: skip
@click.option("--workers", type=click.IntRange(min=1), help="Processes (default: cores).")
@click.option("--threads", type=click.IntRange(min=1), default=1, show_default=True,
              help="Numba threads per point.")  # fmt: skip
@click.option("--scheduler", metavar="ADDRESS", help="Run the points on a Dask cluster.")
def sweep(sweep_file, outdir, workers, threads, scheduler) -> None:
    """Run every point of SWEEP_FILE (a base case and a grid of overrides) not yet done, and
    tabulate them in OUTDIR/sweep.csv. Exit 1 if any point failed, 130 on Ctrl-C (the points
    finished so far are in sweep.csv; the same command again finishes the rest)."""
    import os

    from fvsph_cli.sweep import SweepInterrupted, load_sweep, run_sweep

    try:
        plan = load_sweep(sweep_file, outdir)
        raise_pending()
        check_writable(plan.outdir)
        rows = run_sweep(plan, workers or os.cpu_count() or 1, threads, scheduler, click.echo)
    except CaseError as exc:
        _fail_input(str(exc))
    except SweepInterrupted as stop:
        done = sum(r.get("status") in ("done", "failed") for r in stop.rows)
        click.echo(f"interrupted: {done} of {len(plan.points)} points finished, in "
                   f"{plan.outdir / 'sweep.csv'}; the same command again runs the rest "
                   "(cut-off points resume from their checkpoints)", err=True)  # fmt: skip
        _forget_interrupt()
        sys.exit(EXIT_INTERRUPTED)
    bad = [r["point"] for r in rows if r.get("status") != "done"]
    click.echo(f"{len(rows)} points, {len(bad)} not done; table: {plan.outdir / 'sweep.csv'}")
    if bad:
        sys.exit(EXIT_FAILED)


def _times(text: str | None) -> list[float] | None:
    if not text:
        return None
    try:
        return [float(t) for t in text.split(",")]
    except ValueError:
        _fail_input(f"--times: expected comma-separated times in seconds; got {text!r}")


def _verbosity(quiet: bool, verbose: bool) -> int:
    return -1 if quiet else int(verbose)


def _exit_for(summary: dict, outdir: Path) -> None:
    status = summary["status"]
    if summary.get("failure_code") == "write_failed":
        click.echo(f"fvsph: error: {summary['reason']}", err=True)
        sys.exit(EXIT_FAILED)
    if status == "failed":
        click.echo(f"run failed: {summary['reason']} (see {outdir}/summary.json)", err=True)
        sys.exit(EXIT_FAILED)
    if status == "interrupted":
        click.echo(f"interrupted; continue with: fvsph resume {outdir}", err=True)
        _forget_interrupt()
        sys.exit(EXIT_INTERRUPTED)


@main.command()
@click.argument("case_file", type=click.Path(dir_okay=False))
@click.option("--set", "overrides", multiple=True, metavar="KEY.PATH=VALUE")
@click.option("--threads", type=int, help=THREADS_HELP)
def check(case_file, overrides, threads) -> None:
    """Validate CASE_FILE and print particle count, dimension and estimated cost; run nothing.
    Warnings (unusual but valid input) go to stderr."""
    _set_threads(threads)
    with _case_warnings(case_file):
        case = _load(case_file, overrides)
        from fvsph_cli.simulate import estimate

        try:
            est = estimate(case)
        except CaseError as exc:
            _fail_input(f"{case_file}: {exc}" if not exc.source else str(exc))
    click.echo(f"{case_file}: ok")
    for key, value in est.items():
        click.echo(f"  {key}: {value}")


@main.command()
@click.argument("outdir", type=click.Path(file_okay=False, exists=True))
def info(outdir) -> None:
    """Summarise a finished (or failed) run."""
    path = Path(outdir) / "summary.json"
    if not path.exists():
        _info_without_summary(Path(outdir))
    s = json.loads(path.read_text())
    code = f" [{s['failure_code']}]" if s.get("failure_code") else ""
    click.echo(
        f"{outdir}: {s['status']}{code} ({s['reason']}); {s.get('method_label', s['method'])}, "
        f"{s['dimension']}D, "
        f"{s['n_particles']} particles, {s['steps']} steps, t = {s['t_final']:.4g} s, "
        f"wall {s['wall_s']:.2f} s"
    )
    click.echo(
        f"  energy error {s['energy']['relative_error']:.2e}, "
        f"mass error {s['mass']['relative_error']:.1e}, "
        f"mean neighbours {s['mean_neighbours']:.1f}"
    )
    for snap in s["snapshots"]:
        click.echo(
            f"  t = {snap['time']:.4g} s: p_max {snap['max_pressure']:.4g} Pa, "
            f"rho_max {snap['max_density']:.4g} kg/m3, |v|_max {snap['max_speed']:.4g} m/s"
        )
    files = [p.name for p in sorted(Path(outdir).iterdir())
             if p.suffix in (".png", ".xdmf", ".pvd") or p.name == "checkpoint.h5"]  # fmt: skip
    if files:
        click.echo(f"  files: {', '.join(files)}")
    if s["status"] != "done":
        click.echo(f"  bad particle ids: {s.get('bad_particle_ids', [])[:10]}")


def _info_without_summary(outdir: Path) -> None:
    """A run that died before its summary (killed, or the disk full): what its checkpoint
    holds, which `fvsph resume` continues."""
    from fvsph_cli.io.checkpoint import CheckpointError, read_checkpoint

    try:
        _, attrs = read_checkpoint(outdir)
    except CheckpointError:
        _fail_input(f"{outdir}: no summary.json (not an fvsph output directory?)")
    click.echo(f"{outdir}: no summary.json; {attrs['file']} at t = {float(attrs['t']):.4g} s, "
               f"step {int(attrs['step'])}; continue with: fvsph resume {outdir}")  # fmt: skip
    sys.exit(0)


@main.command()
@click.argument("outdirs", nargs=-1, required=True, type=click.Path(file_okay=False, exists=True))
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False),
    help="PNG path (one run, or --overlay); default OUTDIR/fig2.png or OUTDIR/profiles.png "
    "(--overlay: the first OUTDIR's overlay.png).",
)
@click.option(
    "--overlay",
    is_flag=True,
    help="1D: the last profiles of every OUTDIR in one figure (convergence), the exact "
    "reference once, a legend by particle count and method.",
)
@click.option(
    "--render",
    "render_field",
    metavar="FIELD",
    help="Instead, render the particles coloured by FIELD in 3D (pyvista, off screen).",
)
@click.option(
    "--snapshot",
    type=int,
    default=-1,
    show_default=True,
    help="With --render: which snapshot (0 = first, -1 = last).",
)
@click.option(
    "--times",
    metavar="T1,T2,...",
    help="2D/3D cut planes: the output times to show (s); default the last two.",
)
@click.option(
    "--fields",
    metavar="F1,F2,...",
    help="2D/3D cut planes: the panels, of density, pressure, speed, internal_energy, "
    "burn_fraction, smoothing_length; default density,pressure,speed.",
)
@click.option(
    "--plane",
    default="xz",
    show_default=True,
    help="3D cut plane through the origin: xz (normal y) or yz (normal x).",
)
def plot(outdirs, output, overlay, render_field, snapshot, times, fields, plane) -> None:
    """Draw the profiles of each run (the seed's Fig. 2 for a 1D slab) to PNG; with
    --overlay, of all runs in one figure. The exact curve only where the case has one."""
    from fvsph_cli.analysis.gauges import has_gauges, plot_gauges
    from fvsph_cli.analysis.plot import plot_overlay, plot_run

    if overlay:
        png = Path(output) if output else Path(outdirs[0]) / "overlay.png"
        try:
            click.echo(str(plot_overlay([Path(d) for d in outdirs], png)))
        except (FileNotFoundError, ValueError) as exc:
            _fail_input(str(exc))
        return
    if output and len(outdirs) > 1:
        _fail_input("--output: only with a single OUTDIR")
    for outdir in outdirs:
        try:
            if render_field:
                from fvsph_cli.analysis.render import render_snapshot

                png = Path(output) if output else Path(outdir) / f"render_{render_field}.png"
                png = render_snapshot(Path(outdir), png, render_field, snapshot)
            else:
                chosen = tuple(f.strip() for f in fields.split(",")) if fields else None
                png = plot_run(Path(outdir), Path(output) if output else None, _times(times),
                               chosen, plane)  # fmt: skip
                if has_gauges(Path(outdir)):  # and the gauges' histories
                    click.echo(str(plot_gauges(Path(outdir))))
                if _has_liner(Path(outdir)):  # and the jet's figure
                    from fvsph_cli.analysis.jet import plot_jet

                    click.echo(str(plot_jet(Path(outdir))))
        except (FileNotFoundError, ValueError, IndexError) as exc:
            _fail_input(str(exc))
        click.echo(str(png))


def _has_liner(outdir: Path) -> bool:
    """Whether the run in OUTDIR is of a charge with a liner (a shell body)."""
    from fvsph_cli.analysis.jet import has_liner

    case_file = outdir / "case.toml"
    return case_file.exists() and has_liner(tomllib.loads(case_file.read_text()))


@main.command()
@click.argument("outdirs", nargs=-1, required=True, type=click.Path(file_okay=False, exists=True))
@click.option("--json", "as_json", is_flag=True, help="Print the metrics as JSON.")
def compare(outdirs, as_json) -> None:
    """Tables of runs against their case's reference (CJ values, L1 errors of the profiles), or
    a plain "no exact reference" with gauges, each explosive's peak and conservation."""
    from fvsph_cli.analysis.compare import compare_text, run_metrics

    try:
        rows = [run_metrics(Path(d)) for d in outdirs]
    except (FileNotFoundError, ValueError) as exc:
        _fail_input(str(exc))
    if as_json:
        click.echo(json.dumps(rows, indent=2))
    else:
        click.echo(compare_text(rows))


if __name__ == "__main__":
    main()
