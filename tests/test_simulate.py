"""simulate.py's pieces that need no run: the check's timing of rate evaluations."""

from __future__ import annotations

import time

from fvsph_cli.simulate import _busy_line, _time_evaluations


def _waiting(seconds: float):
    """An evaluator that waits (as a process starved of cores does) without using the CPU."""

    def evaluate(state) -> None:
        time.sleep(seconds)

    return evaluate


def _working(seconds: float):
    def evaluate(state) -> None:
        end = time.process_time() + seconds
        while time.process_time() < end:
            pass

    return evaluate


def test_a_wait_is_not_counted_as_cost():
    per_step, share = _time_evaluations(_waiting(0.05), None)
    assert per_step < 0.01  # the wall time would be 0.05
    assert share < 0.2
    assert "machine busy" in _busy_line(share)


def test_work_is_counted():
    per_step, share = _time_evaluations(_working(0.03), None)
    assert 0.025 < per_step < 0.1
    assert _busy_line(1.0) == {}
