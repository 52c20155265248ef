"""Long runs started from the page: ``solve``, ``explore`` and ``pareto``, each in a process
of its own (started by ``spawn``, so the server never forks, and starts a Dask cluster only
inside an explore or pareto run), its progress sent back line by line, cancellable at any time.

The child reads the problem (its saved file, or the page's unsaved text placed at that file),
runs it as the command line does (:func:`dwbopt.nlp.solution.solve_transcription`,
:func:`dwbopt.studies.explore.explore`, :func:`dwbopt.studies.pareto.trace`) and writes the
command's result folder into the job's own folder, written whole or not at all
(:class:`dwbopt.io.result_folder.OutputFolder`).  Two tabs' jobs never share a folder.
"""

from __future__ import annotations

import multiprocessing
import os
import queue as queues
import signal
import threading
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path

#: How long a cancelled run may take to close down before it is killed.
CANCEL_SECONDS = 10.0
#: Jobs running at once: each is an IPOPT process, and the machine has two cores.
MAX_RUNNING = 2
#: Curves sent back with a solve's result (those the problem's start has).
RESULT_CURVES = ("toe_change", "camber", "caster_trail", "roll_centre_height", "motion_ratio")


#: The runs the page can start, and the folder name each writes.
KINDS = ("solve", "explore", "pareto")
#: Starts of an explore run from the page (each an IPOPT solve on the local Dask cluster).
MAX_STARTS = 256


class _Stream:
    """A child's stderr, sent on as lines: the Dask runs' progress bars (``\r``-separated)."""

    def __init__(self, events) -> None:
        self.events, self.held = events, ""

    def write(self, text: str) -> int:
        self.held += text
        *lines, self.held = self.held.replace("\r", "\n").split("\n")
        for line in lines:
            if line.strip():
                self.events.put(("log", line.strip()))
        return len(text)

    def flush(self) -> None:
        pass


def _child(kind: str, root: str, path: str, text: str | None, out: str, plots: bool,
           options: dict, events) -> None:
    """The child process of one run: every outcome goes to ``events`` as a (kind, data) pair."""
    import sys

    from ..errors import DwboptError
    from ..io.problem_file import read_problem
    from ..io.yamlio import confined_to

    sys.stderr = _Stream(events)
    try:
        with confined_to(Path(root)):
            problem = read_problem(Path(path), text)
        run = {"solve": _solve, "explore": _explore, "pareto": _pareto}[kind]
        events.put(("done", run(problem, Path(path), Path(out), plots, options, events)))
    except DwboptError as exc:
        events.put(("error", str(exc)))
    except KeyboardInterrupt:   # cancelled: a Dask run has closed its cluster on the way out
        events.put(("cancelled", "cancelled from the page"))
    except Exception as exc:   # the page gets one line; the child's traceback is of no use there
        events.put(("error", f"{type(exc).__name__}: {exc}"))


def _written(path: Path, out: Path, command: str, write) -> None:
    """``write(folder)`` into ``out``, whole or not at all, as the command line writes."""
    from ..io.result_folder import OutputFolder

    with OutputFolder(out, command, (path,), True) as output:
        with output.writing() as tmp:
            write(tmp)


def _curves_of(problem, layouts) -> list[dict]:
    from .payloads import curves

    grid = problem.grid
    return [curves(lay, grid.strokes, grid.racks, list(RESULT_CURVES)) for lay in layouts]


def _solve(problem, path: Path, out: Path, plots: bool, options: dict, events) -> dict:
    from ..compiled import wanted
    from ..io.layout_file import layout_yaml
    from ..report.solve import write_solution
    from ..studies.outcome import solve_problem

    def progress(iteration: int, objective: float, violation: float) -> None:
        events.put(("progress", {"iteration": iteration, "objective": objective,
                                 "violation": violation}))

    outcome = solve_problem(
        problem, wanted(), started=lambda size: events.put(("log", f"{problem.name}: {size}; IPOPT ...")),
        progress=progress,
        robust_started=lambda: events.put(("log", "robust design: solving it again without "
                                                  "tolerances, and checking both by Monte Carlo ...")),
        figures=plots)
    solution = outcome.solution
    _written(path, out, "solve", lambda tmp: write_solution(outcome, tmp, plots))
    start, solved = _curves_of(problem, (problem.start, solution.layout))
    return outcome.summary() | {
        "kind": "solve", "start_curves": start, "solution_curves": solved,
        "solution_yaml": layout_yaml(solution.layout), "report": "report.html"}


def _explore(problem, path: Path, out: Path, plots: bool, options: dict, events) -> dict:
    from ..io.layout_file import layout_yaml
    from ..report.explore import write_exploration
    from ..studies.explore import explore

    starts = int(options.get("starts", 16))
    events.put(("log", f"{problem.name}: {starts + 1} starts on a local Dask cluster ..."))
    e = explore(problem, starts, int(options.get("seed", 0)), progress=True)
    best = e.best_solution
    _written(path, out, "explore", lambda tmp: write_exploration(e, tmp, plots))
    optima = [{"objective": float(o.objective), "starts": len(o.members), "verified": o.verified}
              for o in e.optima]
    result = {"kind": "explore", "optima": optima, "seconds": float(e.seconds),
              "verified": best is not None and bool(best.verified),
              "message": (f"{len(e.optima)} distinct optima from {len(e.outcomes)} starts in "
                          f"{e.seconds:.1f} s"), "report": "report.html"}
    if best is not None:
        start, solved = _curves_of(problem, (problem.start, best.layout))
        summary = e.best_outcome.summary()
        result |= {k: summary[k] for k in ("objective", "iterations", "solver_seconds", "binding")}
        result |= {"start_curves": start, "solution_curves": solved,
                   "solution_yaml": layout_yaml(best.layout)}
    return result


def _pareto(problem, path: Path, out: Path, plots: bool, options: dict, events) -> dict:
    from ..report.pareto import write_front
    from ..studies.pareto import trace

    if problem.pareto is None:
        from ..errors import InputError

        raise InputError(str(path), "pareto", "the problem has no 'pareto:' block (between: [A, B])")
    a, b = problem.pareto.between
    events.put(("log", f"{problem.name}: the front between {a} and {b} ..."))
    front = trace(problem, options.get("points"), progress=True)
    _written(path, out, "pareto", lambda tmp: write_front(front, tmp, plots))
    kept = front.kept
    return {"kind": "pareto", "between": [a, b], "seconds": float(front.seconds),
            "verified": len(kept) >= 2,
            "message": f"{len(kept)} of {len(front.points)} points on the front in {front.seconds:.1f} s",
            "points": [{"goal_a": float(p.goal_a), "goal_b": float(p.goal_b), "kept": p in kept,
                        "verified": bool(p.verified), "binding": list(p.binding[:3])}
                       for p in front.points],
            "report": "report.html"}


@dataclass
class Job:
    id: str
    kind: str
    process: multiprocessing.process.BaseProcess
    events: object
    folder: Path
    started: float = field(default_factory=time.time)
    log: list[tuple[str, object]] = field(default_factory=list)
    state: str = "running"      # running, done, failed, cancelled

    def drain(self) -> None:
        """Move what the child has sent into the log."""
        while True:
            try:
                kind, data = self.events.get_nowait()
            except (queues.Empty, EOFError, OSError):
                break
            self.log.append((kind, data))
            if kind == "done":
                self.state = "done"
            elif kind == "error":
                self.state = "failed"
        if self.state == "running" and not self.process.is_alive():
            self.process.join(0)
            try:    # its last words may arrive just after it ends
                kind, data = self.events.get(timeout=0.5)
                self.log.append((kind, data))
                self.state = "done" if kind == "done" else "failed"
            except (queues.Empty, EOFError, OSError):
                self.state = "failed"
                self.log.append(("error", f"the solve process ended (exit code "
                                          f"{self.process.exitcode}) without a result"))


class Jobs:
    """The server's jobs, by id; each tab gets its own id and folder."""

    def __init__(self, root: Path, plots: bool = True, results: Path | None = None) -> None:
        self.root = root
        self.plots = plots
        #: Where each solve's folder goes: the served folder's results/, as the CLI's.
        self.results = results or root / "results"
        self._jobs: dict[str, Job] = {}
        self._lock = threading.Lock()
        self._context = multiprocessing.get_context("spawn")

    def start(self, kind: str, path: Path, text: str | None, options: dict | None = None) -> Job:
        """A run of ``kind`` (:data:`KINDS`) on the problem of ``path`` (or its unsaved
        ``text``), in a process of its own."""
        if kind not in KINDS:
            raise ValueError(f"'{kind}' is not one of {', '.join(KINDS)}")
        with self._lock:
            running = [j for j in self._jobs.values() if j.state == "running"]
            for j in running:
                j.drain()
            if sum(j.state == "running" for j in running) >= MAX_RUNNING:
                raise RuntimeError(f"{MAX_RUNNING} runs are going already; wait for one or "
                                   "cancel it")
            job_id = uuid.uuid4().hex[:12]
            folder = self.results / f"web-{path.stem}-{kind}-{job_id}"
            events = self._context.Queue()
            # Not a daemon: an explore or pareto run starts its own worker processes.
            process = self._context.Process(
                target=_child, args=(kind, str(self.root), str(path), text, str(folder),
                                     self.plots, dict(options or {}), events))
            process.start()
            job = Job(job_id, kind, process, events, folder)
            self._jobs[job_id] = job
            return job

    def get(self, job_id: str) -> Job | None:
        with self._lock:
            job = self._jobs.get(job_id)
        if job is not None and job.state == "running":
            job.drain()
        return job

    def cancel(self, job_id: str) -> Job | None:
        """Stop a run as Ctrl-C stops a command (an explore or pareto run closes its Dask
        cluster on the way out); if it has not ended within :data:`CANCEL_SECONDS`, kill it."""
        job = self.get(job_id)
        if job is not None and job.state == "running":
            if job.process.pid is not None:
                try:
                    os.kill(job.process.pid, signal.SIGINT)
                except ProcessLookupError:
                    pass
            job.process.join(CANCEL_SECONDS)
            if job.process.is_alive():
                job.process.terminate()
                job.process.join(5)
            job.state = "cancelled"
            job.log.append(("cancelled", "cancelled from the page"))
        return job

    def shutdown(self) -> None:
        for job_id in list(self._jobs):
            self.cancel(job_id)
