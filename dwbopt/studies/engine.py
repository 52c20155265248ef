"""The distributed engine behind the studies of many solves: tasks on ``dask.distributed``.

A local cluster of worker processes by default (``workers``, default the machine's cores), or
an existing cluster at ``scheduler`` (``tcp://HOST:PORT``).  Tasks are small picklable values;
each worker keeps what it builds (a solver) for the tasks that follow (the callers cache it per
process).  Results come back in task order, whatever the number of workers.  A worker that dies
is retried by Dask; an interrupt cancels everything and is raised here.  Dask is imported only
when a study runs.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

#: How often Dask may re-run a task whose worker died.
RETRIES = 2
#: How many built solvers a process keeps (a Pareto front needs two: A's and B's).
KEEP = 2

_BUILT: dict[str, Any] = {}


def built_once(what: object, build: Callable[[], Any]) -> Any:
    """``build()`` once per process for the picklable ``what`` (a problem and its settings),
    and the same object for every later task of this worker; the last :data:`KEEP` kept."""
    key = hashlib.sha256(pickle.dumps(what)).hexdigest()
    if key not in _BUILT:
        while len(_BUILT) >= KEEP:
            _BUILT.pop(next(iter(_BUILT)))
        _BUILT[key] = build()
    return _BUILT[key]


def default_workers() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)


@dataclass
class TaskRun:
    """The results in task order, and where the time went: starting the cluster (or
    connecting) and sending the shared value, then running the tasks."""

    results: list[Any]
    startup_seconds: float
    run_seconds: float


def run_tasks(function: Callable[..., Any], tasks: Sequence[Any], shared: Any = None,
              workers: int | None = None, scheduler: str | None = None,
              label: str = "tasks", progress: bool | None = None) -> TaskRun:
    """``function(shared, task)`` for every task, on Dask; the results in task order.

    ``shared`` is sent to every worker once (scattered), not with each task.  ``progress``: a
    bar on stderr (default: when stderr is a terminal)."""
    import logging

    from dask.distributed import Client, LocalCluster, as_completed

    if progress is None:
        progress = sys.stderr.isatty()
    # Dask's own logging would fill the terminal with its cluster's chatter.
    for name in ("distributed", "distributed.worker", "distributed.scheduler", "distributed.nanny"):
        logging.getLogger(name).setLevel(logging.ERROR)
    t0 = time.perf_counter()
    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers or default_workers(), threads_per_worker=1,
                               processes=True, dashboard_address=None, silence_logs=logging.ERROR)
        client = Client(cluster)
    else:
        client = Client(scheduler, timeout=30)
    futures = []
    try:
        handle = client.scatter(shared, broadcast=True) if shared is not None else None
        t1 = time.perf_counter()
        futures = [client.submit(function, handle, task, pure=False, retries=RETRIES)
                   for task in tasks]
        index = {f.key: i for i, f in enumerate(futures)}
        results: list[Any] = [None] * len(futures)
        done = 0
        for future in as_completed(futures):
            results[index[future.key]] = future.result()
            done += 1
            if progress:
                width = 30
                filled = int(width * done / len(futures))
                print(f"\r  {label} [{'#' * filled}{'.' * (width - filled)}] {done}/{len(futures)}",
                      end="", file=sys.stderr, flush=True)
        if progress:
            print(file=sys.stderr)
        return TaskRun(results, t1 - t0, time.perf_counter() - t1)
    except BaseException:
        for f in futures:       # Ctrl-C (or any failure): nothing keeps running
            f.cancel()
        raise
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
