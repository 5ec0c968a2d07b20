"""How many Numba threads a run uses, and a threading setup that does not spin on a busy machine.

Measured on the 2-core machine of 2026-12-16 (docs/performance.md, "Threads on a busy
machine"): with a CPU hog beside it, two OpenMP threads that spin-wait (OpenMP's default) took
the 4,000-particle 2D charge from 12 ms to 51-58 ms a step and the 126-particle slab from 0.5
to 7 ms; waiting passively, 16.5 ms and 1 ms. On idle cores two threads ran the 2D charge about
twice as fast as one, the slab no faster. So by default:

- OpenMP threads wait passively (OMP_WAIT_POLICY=PASSIVE, set before Numba loads OpenMP; a value
  in the environment wins);
- a problem of fewer than SERIAL_BELOW particles runs on one thread;
- a larger one on as many threads as there are idle cores now (sampled from /proc/stat over
  IDLE_SAMPLE_S), at least one and at most the cores this process may use.

`--threads N` (or NUMBA_NUM_THREADS in the environment) fixes the count and skips all this.
A run on one thread calls the serial twins of the parallel functions (`jit.py`).
"""

from __future__ import annotations

import os
import time

os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")  # before numba starts OpenMP

SERIAL_BELOW = 2_000  # particles: below, a second thread gains nothing even on idle cores
IDLE_SAMPLE_S = 0.25

_fixed: int | None = (
    int(os.environ["NUMBA_NUM_THREADS"]) if "NUMBA_NUM_THREADS" in os.environ else None
)


def usable_cores() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def _cpu_times() -> tuple[float, float] | None:
    """(idle, total) jiffies of all CPUs, or None without /proc/stat."""
    try:
        with open("/proc/stat") as f:
            values = [float(v) for v in f.readline().split()[1:]]
    except (OSError, ValueError):
        return None
    return values[3] + values[4], sum(values)  # idle + iowait


def idle_cores(sample_s: float = IDLE_SAMPLE_S) -> float:
    """Cores idle over the next `sample_s` seconds (the 1-minute load average where there is
    no /proc/stat)."""
    first = _cpu_times()
    if first is None:
        return max(usable_cores() - os.getloadavg()[0], 0.0)
    time.sleep(sample_s)
    second = _cpu_times()
    total = second[1] - first[1]
    if total <= 0.0:
        return float(usable_cores())
    return (second[0] - first[0]) / total * (os.cpu_count() or 1)


def default_threads(n_particles: int) -> int:
    """The thread count a run of n_particles gets without --threads."""
    if n_particles < SERIAL_BELOW:
        return 1
    return max(1, min(usable_cores(), int(idle_cores() + 0.5)))


_running: int | None = _fixed  # the count set last (None: none set, Numba's default)


def one_thread() -> bool:
    """Whether the run has one thread: `jit.threaded_jit` functions then call their serial
    twins."""
    return _running == 1


def _set(threads: int) -> None:
    global _running
    import numba

    numba.set_num_threads(threads)
    _running = threads


def fix_threads(threads: int) -> None:
    """Use `threads` from now on (--threads); `choose_threads` then leaves it."""
    global _fixed
    _set(threads)
    _fixed = threads


def choose_threads(n_particles: int) -> int:
    """Set and return the thread count for a run of n_particles (fixed ones are kept)."""
    import numba

    if _fixed is not None:
        return int(numba.get_num_threads())
    threads = min(default_threads(n_particles), numba.config.NUMBA_NUM_THREADS)
    _set(threads)
    return threads
