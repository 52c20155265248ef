"""The Dask engine's stop: a signal whose exception a library swallowed (Dask's GC callback
ignores whatever is raised inside it, which once let an explore run on after Ctrl-C) is still
acted on at the next submission or result."""

from __future__ import annotations

import signal
import time

import pytest

from dwbopt import interrupts
from dwbopt.studies.engine import run_tasks


def _slow(shared, task):
    time.sleep(0.05)
    return task


def test_a_recorded_signal_stops_the_tasks_even_if_its_exception_was_swallowed(monkeypatch):
    calls = []
    real = interrupts.check

    def swallowed_then_recorded() -> None:
        calls.append(1)
        if len(calls) == 3:     # as if the handler's raise had been eaten by a GC callback
            interrupts._state["received"] = signal.SIGINT
        real()

    monkeypatch.setattr(interrupts, "check", swallowed_then_recorded)
    t0 = time.perf_counter()
    try:
        with pytest.raises(interrupts.Interrupted):
            run_tasks(_slow, list(range(200)), workers=1, progress=False)
    finally:
        interrupts.reset()
    assert len(calls) == 3 and time.perf_counter() - t0 < 30.0
    # Nothing recorded: every task runs and the results come back in order.
    assert run_tasks(_slow, list(range(5)), workers=1, progress=False).results == [0, 1, 2, 3, 4]


def _dies_once(shared, task):
    """Task 0 kills its worker the first time (as the OOM killer would): the shared data that
    worker held goes with it."""
    import os
    from pathlib import Path

    marker = Path(shared["folder"]) / "died"
    if task == 0 and not marker.exists():
        marker.write_text("once")
        os._exit(137)
    return shared["value"] + task


def test_a_worker_killed_with_the_shared_data_is_replaced_and_the_run_goes_on(tmp_path):
    run = run_tasks(_dies_once, [0, 1, 2], shared={"folder": str(tmp_path), "value": 10},
                    workers=1, progress=False)
    assert run.results == [10, 11, 12] and (tmp_path / "died").exists()


def test_the_resource_trackers_leak_warning_is_not_the_users():
    """A stopped Dask run can leave semaphores for multiprocessing's resource tracker to tidy;
    the tracker (started with the interpreter's -W options) is told not to warn of them."""
    from multiprocessing import util

    from dwbopt.cli.main import TRACKER_QUIET, main

    main(["analyze", "--help"])
    assert f"-W{TRACKER_QUIET}" in util._args_from_interpreter_flags()
    # The filter matches the tracker's own words.
    import warnings
    with warnings.catch_warnings(record=True) as seen:
        warnings.resetwarnings()
        action, message, category, *_ = TRACKER_QUIET.split(":")
        warnings.filterwarnings(action, message, {"UserWarning": UserWarning}[category])
        warnings.warn("resource_tracker: There appear to be 3 leaked semaphore objects to clean "
                      "up at shutdown", UserWarning, stacklevel=1)
    assert seen == []
