"""The default thread count (fvsph_cli/threads.py): serial for small problems, the idle cores
for large ones, and a fixed count kept."""

import os

import numba
import pytest

from fvsph_cli import threads


def test_passive_openmp_waits_are_the_default():
    assert os.environ["OMP_WAIT_POLICY"].upper() == "PASSIVE"


def test_small_problems_run_serial(monkeypatch):
    monkeypatch.setattr(threads, "idle_cores", lambda *a: 2.0)
    assert threads.default_threads(threads.SERIAL_BELOW - 1) == 1


@pytest.mark.parametrize(("idle", "want"), [(0.1, 1), (0.6, 1), (1.4, 1), (1.6, 2), (7.0, 2)])
def test_large_problems_take_the_idle_cores(monkeypatch, idle, want):
    monkeypatch.setattr(threads, "idle_cores", lambda *a: idle)
    monkeypatch.setattr(threads, "usable_cores", lambda: 2)
    assert threads.default_threads(threads.SERIAL_BELOW) == want


def test_idle_cores_is_measured_between_zero_and_the_cpu_count():
    idle = threads.idle_cores(0.05)
    assert 0.0 <= idle <= (os.cpu_count() or 1) + 1e-9


def test_a_fixed_count_is_kept(monkeypatch):
    before = numba.get_num_threads()
    monkeypatch.setattr(threads, "_fixed", None)
    monkeypatch.setattr(threads, "_running", threads._running)  # restored after the test
    monkeypatch.setattr(threads, "idle_cores", lambda *a: 0.0)
    try:
        assert threads.choose_threads(10**6) == 1  # a busy machine: one thread
        threads.fix_threads(numba.config.NUMBA_NUM_THREADS)
        assert threads.choose_threads(10) == numba.config.NUMBA_NUM_THREADS  # --threads wins
    finally:
        numba.set_num_threads(before)
