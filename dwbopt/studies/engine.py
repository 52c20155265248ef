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

from .. import interrupts
from ..errors import ClusterError

#: How often Dask may re-run a task whose worker died.
RETRIES = 2
#: A local cluster of more worker processes than this per core only adds start-up time and
#: memory (every task is one process's solve).
WORKERS_PER_CORE = 4
#: What one local worker process takes, with a built solver (MB): the memory a cluster of
#: ``--workers N`` asks for, checked before it starts.
WORKER_MB = 150
#: How long a connection to a given scheduler may take (s).
CONNECT_SECONDS = 10.0
#: The addresses a Dask scheduler listens on (distributed's comm protocols).
PROTOCOLS = ("tcp", "tls", "ws", "wss", "ucx", "inproc")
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


def available_mb() -> float | None:
    """The memory the system can still give (MemAvailable), or None where it does not say."""
    try:
        with open("/proc/meminfo", encoding="ascii") as info:
            for line in info:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) / 1024
    except (OSError, ValueError):
        pass
    return None


def workers_problem(workers: int) -> str | None:
    """Why a local cluster of ``workers`` processes is not worth starting on this machine
    (more than :data:`WORKERS_PER_CORE` per core, or more memory than the system has), or
    None."""
    cores = default_workers()
    if workers > WORKERS_PER_CORE * cores:
        return (f"at most {WORKERS_PER_CORE * cores} local workers on this machine ({cores} cores, "
                f"{WORKERS_PER_CORE} per core), got {workers}; a larger cluster is --scheduler's")
    available = available_mb()
    if available is not None and workers * WORKER_MB > available:
        return (f"{workers} local workers need about {workers * WORKER_MB} MB and the system has "
                f"{available:.0f} MB available; use fewer")
    return None


def address_problem(address: str) -> str | None:
    """Why ``address`` is not a Dask scheduler's address (``PROTOCOL://HOST:PORT``), or None."""
    protocol, sep, rest = address.partition("://")
    if not sep or protocol not in PROTOCOLS:
        return (f"{address!r} is not a scheduler address: PROTOCOL://HOST:PORT, PROTOCOL one of "
                f"{', '.join(PROTOCOLS)} (for example tcp://127.0.0.1:8786)")
    if protocol == "inproc":
        return None
    host, colon, port = rest.rpartition(":")
    if not colon or not host or not port.isdigit() or not 1 <= int(port) <= 65535:
        return f"{address!r} needs a host and a port from 1 to 65535: {protocol}://HOST:PORT"
    return None


@dataclass
class TaskRun:
    """The results in task order, and where the time went: starting the cluster (or
    connecting) and sending the shared value, then running the tasks."""

    results: list[Any]
    startup_seconds: float
    run_seconds: float


def _connect(client_class: type, scheduler: str) -> Any:
    """A client of the scheduler at ``scheduler``, or a :class:`ClusterError` in one line."""
    problem = address_problem(scheduler)
    if problem is not None:
        raise ClusterError(f"--scheduler: {problem}")
    try:
        return client_class(scheduler, timeout=CONNECT_SECONDS)
    except (KeyboardInterrupt, SystemExit):
        raise
    except BaseException as exc:   # refused, timed out, or not Dask at all (any decode error)
        why = str(exc).splitlines()[0][:200] if str(exc) else type(exc).__name__
        raise ClusterError(f"--scheduler: cannot reach a Dask scheduler at {scheduler} within "
                           f"{CONNECT_SECONDS:g} s ({why})") from None


def _shared(value: Any) -> Any:
    """The shared data as a task's result (see :func:`run_tasks`)."""
    return value


def run_tasks(function: Callable[..., Any], tasks: Sequence[Any], shared: Any = None,
              workers: int | None = None, scheduler: str | None = None,
              label: str = "tasks", progress: bool | None = None) -> TaskRun:
    """``function(shared, task)`` for every task, on Dask; the results in task order.

    ``shared`` is sent once, as a task of its own whose result every task takes (fetched once
    per worker), not with each task: unlike scattered data, a task's result is made again
    when the worker that held it dies (killed for memory, say), so the run goes on.
    ``progress``: a bar on stderr (default: when stderr is a terminal)."""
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
        client = _connect(Client, scheduler)
    futures = []
    try:
        handle = (client.submit(_shared, shared, pure=False, retries=RETRIES)
                  if shared is not None else None)
        t1 = time.perf_counter()
        for task in tasks:
            futures.append(client.submit(function, handle, task, pure=False, retries=RETRIES))
            interrupts.check()
        index = {f.key: i for i, f in enumerate(futures)}
        results: list[Any] = [None] * len(futures)
        done = 0
        for future in as_completed(futures):
            # A signal whose exception a library swallowed (Dask's GC callback ignores what
            # is raised inside it) is still recorded: acted on here, at the next result.
            interrupts.check()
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
