"""Long runs started from the page: a solve in a process of its own (started by ``spawn``, so
the server never forks), its progress sent back line by line, cancellable at any time.

The child reads the problem (its saved file, or the page's unsaved text placed at that file),
solves it as ``dwbopt solve`` does (:func:`dwbopt.nlp.solution.solve_transcription` on the
structured construction, compiled when a C compiler is present) and writes the result folder
with :func:`dwbopt.report.solve.write_solution` into the job's own folder, written whole or not
at all (:class:`dwbopt.io.result_folder.OutputFolder`).  Two tabs' jobs never share a folder.
"""

from __future__ import annotations

import multiprocessing
import queue as queues
import threading
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path

#: Jobs running at once: each is an IPOPT process, and the machine has two cores.
MAX_RUNNING = 2
#: Curves sent back with a solve's result (those the problem's start has).
RESULT_CURVES = ("toe_change", "camber", "caster_trail", "roll_centre_height", "motion_ratio")


def _solve_child(root: str, path: str, text: str | None, out: str, plots: bool,
                 events) -> None:
    """The child process: every outcome goes to ``events`` as a (kind, data) pair."""
    from ..errors import DwboptError
    from ..io.layout_file import layout_yaml
    from ..io.problem_file import read_problem
    from ..io.result_folder import OutputFolder
    from ..io.yamlio import confined_to
    from ..nlp.solution import solve_transcription
    from ..nlp.structured import transcribe
    from ..report.solve import write_solution
    from .payloads import curves

    try:
        with confined_to(Path(root)):
            problem = read_problem(Path(path), text)
        tr = transcribe(problem)
        events.put(("log", f"{problem.name}: {len(problem.free)} free coordinates, "
                           f"{problem.n_points} grid points, {tr.n_variables} variables, "
                           f"{tr.n_constraints} constraints, {tr.compilation}; IPOPT ..."))

        def progress(iteration: int, objective: float, violation: float) -> None:
            events.put(("progress", {"iteration": iteration, "objective": objective,
                                     "violation": violation}))

        solution = solve_transcription(tr, progress=progress)
        with OutputFolder(Path(out), "solve", (Path(path),), True) as output:
            with output.writing() as tmp:
                write_solution(solution, tmp, plots)
        grid = problem.grid
        asked = [q for q in RESULT_CURVES]
        start, solved = (curves(lay, grid.strokes, grid.racks, asked)
                         for lay in (problem.start, solution.layout))
        events.put(("done", {
            "message": solution.message, "verified": bool(solution.verified),
            "objective": float(solution.objective), "iterations": int(solution.iterations),
            "solver_seconds": float(solution.solver_seconds),
            "binding": [{"label": b.label, "detail": b.detail} for b in solution.binding],
            "limits": [{"label": lim.label, "state": lim.state, "price": float(lim.price),
                        "unit": lim.unit} for lim in solution.limits if lim.state != "met"],
            "start_curves": start, "solution_curves": solved,
            "solution_yaml": layout_yaml(solution.layout), "folder": str(Path(out).name)}))
    except DwboptError as exc:
        events.put(("error", str(exc)))
    except Exception as exc:   # the page gets one line; the child's traceback is of no use there
        events.put(("error", f"{type(exc).__name__}: {exc}"))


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

    def start_solve(self, path: Path, text: str | None) -> Job:
        with self._lock:
            running = [j for j in self._jobs.values() if j.state == "running"]
            for j in running:
                j.drain()
            if sum(j.state == "running" for j in running) >= MAX_RUNNING:
                raise RuntimeError(f"{MAX_RUNNING} runs are going already; wait for one or "
                                   "cancel it")
            job_id = uuid.uuid4().hex[:12]
            folder = self.results / f"web-{path.stem}-{job_id}"
            events = self._context.Queue()
            process = self._context.Process(
                target=_solve_child, args=(str(self.root), str(path), text, str(folder),
                                           self.plots, events), daemon=True)
            process.start()
            job = Job(job_id, "solve", process, events, folder)
            self._jobs[job_id] = job
            return job

    def get(self, job_id: str) -> Job | None:
        with self._lock:
            job = self._jobs.get(job_id)
        if job is not None and job.state == "running":
            job.drain()
        return job

    def cancel(self, job_id: str) -> Job | None:
        job = self.get(job_id)
        if job is not None and job.state == "running":
            job.process.terminate()
            job.process.join(5)
            job.state = "cancelled"
            job.log.append(("cancelled", "cancelled from the page"))
        return job

    def shutdown(self) -> None:
        for job_id in list(self._jobs):
            self.cancel(job_id)
