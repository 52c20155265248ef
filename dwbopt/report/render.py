"""Writing a report's figures on both cores, with matplotlib imported while the command works.

A figure is *a job*: a module-level function that builds and saves it (:func:`job`), or a
figure already built and held back by :func:`save`.  Inside :func:`in_parallel` both are
taken; when the block ends (before anything that reads the files, such as the HTML page that
embeds them) every one is written.

* With a *renderer* (:func:`start`, called by the command line as a plotting command starts):
  a process forked at launch imports matplotlib and warms its fonts on the second core while
  this one reads, builds and solves, then forks a helper.  Each job is sent to both as it is
  taken (pickled: plain data, functions by reference), and its number down one more pipe,
  from which whichever of the two is free takes it; they draw while this process goes on
  with the rest of the block (tables, the report's text); figures held here are drawn here
  at the block's end.  This process needs no matplotlib for its jobs.
* Without one (``DWBOPT_NO_RENDERER`` set, no ``fork``, one core, or a job that cannot be
  pickled): at the block's end a forked child writes every other item while this process
  writes the rest (a fork shares what is built, so nothing is sent); with few items, they
  are written here in order.

A renderer that fails leaves its jobs to this process; an interrupt stops it (it is a process
group of its own, so that it and its helper stop together).
"""

from __future__ import annotations

import contextlib
import io
import os
import pickle
import signal
import struct
import sys
import threading
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

try:
    import fcntl
except ImportError:      # no fork there either: no renderer
    fcntl = None

#: Fewer figures than this are not worth a fork.
MIN_TO_SPLIT = 4
_HEADER = struct.Struct("!Q")      # each job's pickled length, before it on the pipe
_NUMBER = struct.Struct("!I")      # a job's number on the order pipe (atomic: < PIPE_BUF)
PIPE_SIZE = 1 << 20                # Linux's largest pipe by default


@dataclass
class _Job:
    function: Callable
    args: tuple
    kwargs: dict = field(default_factory=dict)
    sent: bool = False             # drawn by the renderer

    def run(self) -> None:
        self.function(*self.args, **self.kwargs)


@dataclass
class _Renderer:
    pid: int
    pipes: list[int]               # the write ends: every job to each drawing process
    order: int                     # the write end of the job numbers, taken by whichever is free
    sent: int = 0
    status: int | None = None      # its exit status, once it has finished

    def send(self, job: _Job) -> bool:
        """Job to both drawing processes, then its number to the first that is free; False
        (nothing sent) if it cannot be pickled or the renderer has gone."""
        try:
            payload = pickle.dumps(job, protocol=pickle.HIGHEST_PROTOCOL)
        except (pickle.PicklingError, TypeError, AttributeError):
            return False
        try:
            for fd in self.pipes:
                _write_all(fd, _HEADER.pack(len(payload)) + payload)
            _write_all(self.order, _NUMBER.pack(self.sent))   # one atomic write
        except OSError:               # it has gone (its status will say so)
            return False
        self.sent += 1
        return True

    def finish(self) -> int:
        """Say that every job is sent, close the pipes and wait for the drawing to end: its
        exit status (0: all drawn)."""
        if self.status is None:
            for fd in self.pipes:
                with contextlib.suppress(OSError):
                    _write_all(fd, _HEADER.pack(0))
            for fd in (*self.pipes, self.order):
                with contextlib.suppress(OSError):
                    os.close(fd)
            _, self.status = os.waitpid(self.pid, 0)
        return self.status

    def stop(self) -> None:
        """End it and its helper now (a helper outliving a failed renderer included; after
        a clean end, when the renderer has waited for its helper, there is nothing to end)."""
        if self.status != 0:
            with contextlib.suppress(OSError):
                os.killpg(self.pid, signal.SIGKILL)
        self.finish()


_held: list[_Job] | None = None
_renderer: _Renderer | None = None


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


def job(function: Callable, *args: object, **kwargs: object) -> None:
    """``function(*args, **kwargs)``, a module-level function that builds and saves one
    figure: now, or inside :func:`in_parallel` by the block's end, perhaps in the renderer."""
    if _held is None:
        function(*args, **kwargs)
        return
    item = _Job(function, args, kwargs)
    item.sent = _renderer is not None and _renderer.status is None and _renderer.send(item)
    _held.append(item)


def _savefig(fig, path: Path, **kwargs: object) -> None:
    fig.savefig(path, **kwargs)


def save(fig, path: Path, **kwargs: object) -> None:
    """``fig.savefig(path, **kwargs)``, now or when the enclosing :func:`in_parallel` ends."""
    if _held is not None:
        _held.append(_Job(_savefig, (fig, path), kwargs))
    else:
        fig.savefig(path, **kwargs)


def _plain_text() -> None:
    """Text in figures is text: a layout's name such as ``$\\foo$`` would otherwise be read
    as mathtext and fail to parse (dwbopt writes no mathtext of its own)."""
    import matplotlib

    matplotlib.rcParams["text.parse_math"] = False


def figure(**kwargs: object):
    """A new ``matplotlib.figure.Figure`` (matplotlib is imported here, by what draws)."""
    from matplotlib.figure import Figure

    _plain_text()
    return Figure(**kwargs)


@contextmanager
def in_parallel() -> Iterator[None]:
    """Take every :func:`job` and :func:`save` of the block and have them all written by its
    end, on two cores (a nested block writes its own at its own end: what follows it may read
    them)."""
    global _held
    outer, _held = _held, []
    try:
        yield
        items, _held = _held, outer
        _write(items)
    finally:
        _held = outer


def _two_cores() -> bool:
    return hasattr(os, "fork") and (os.cpu_count() or 1) >= 2


def start() -> None:
    """Fork the renderer (see the module's text), unless ``DWBOPT_NO_RENDERER`` is set or this
    machine cannot use one."""
    global _renderer
    if _renderer is not None or os.environ.get("DWBOPT_NO_RENDERER") or not _two_cores():
        return
    pipes = [os.pipe(), os.pipe()]
    order = os.pipe()
    for _, write in pipes:   # room for the jobs sent before the renderer reads (Linux)
        with contextlib.suppress(AttributeError, OSError):
            fcntl.fcntl(write, fcntl.F_SETPIPE_SZ, PIPE_SIZE)
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:
        code = 1
        try:
            for _, write in (*pipes, order):
                os.close(write)
            code = _serve([read for read, _ in pipes], order[0])
        except BaseException:      # an interrupt or a failure: the command draws its own
            pass
        os._exit(code)
    with contextlib.suppress(OSError):   # here too, so that it is a group before it runs
        os.setpgid(pid, pid)
    for read, _ in (*pipes, order):
        os.close(read)
    _renderer = _Renderer(pid, [write for _, write in pipes], order[1])


def stop() -> None:
    """End a renderer that is still running (a command that stopped before its figures)."""
    global _renderer
    if _renderer is not None:
        _renderer.stop()
        _renderer = None


def _warm_up() -> None:
    """Import matplotlib and draw a little text, so that fonts and glyphs are loaded."""
    from matplotlib.figure import Figure

    _plain_text()
    fig = Figure(figsize=(2.0, 1.0), dpi=50)
    ax = fig.add_subplot(1, 1, 1)
    ax.plot([0.0, 1.0], [0.0, 1.0], label="warm-up 0123456789")
    ax.set_title("Warm-up: camber [deg] (top outward +)")
    ax.legend()
    fig.savefig(io.BytesIO(), format="png")


def _serve(reads: list[int], order: int) -> int:
    """The renderer: warm up, fork its helper, and each draws the jobs whose numbers it takes
    from ``order``, as it becomes free (so that neither waits while the other has work)."""
    with contextlib.suppress(OSError):
        os.setpgid(0, 0)
    if not os.environ.get("DWBOPT_DEBUG"):
        # Not a word from it: library warnings (missing glyphs, an unwritable matplotlib
        # cache) are not the user's to act on, and a failure is the command's to redo.
        warnings.simplefilter("ignore")
        quiet = os.open(os.devnull, os.O_WRONLY)
        os.dup2(quiet, 1)
        os.dup2(quiet, 2)
    for s in (signal.SIGINT, signal.SIGTERM, getattr(signal, "SIGHUP", signal.SIGTERM)):
        signal.signal(s, signal.SIG_DFL)   # a stop ends it at once
    _warm_up()
    helper = os.fork()
    if helper == 0:
        code = 1
        try:
            os.close(reads[0])
            code = _draw(reads[1], order)
        except BaseException:
            pass
        os._exit(code)
    os.close(reads[1])
    code = _draw(reads[0], order)
    _, status = os.waitpid(helper, 0)
    return code or (1 if status else 0)


def _draw(read: int, order: int) -> int:
    """Draw the jobs whose numbers this process takes from ``order`` (every job comes down
    ``read``, a thread reading them as they come, so that the command never waits on a full
    pipe), until ``order`` closes.  0 if the command said every job was sent (the end mark, a
    job of no length); a command that has gone without it leaves the rest undrawn (1)."""
    jobs: dict[int, bytes] = {}
    state = {"ended": False, "done": False}
    arrived = threading.Condition()

    def reader() -> None:
        count = 0
        with os.fdopen(read, "rb") as pipe:
            while len(header := pipe.read(_HEADER.size)) == _HEADER.size:
                size = _HEADER.unpack(header)[0]
                payload = pipe.read(size) if size else b""
                with arrived:
                    if size:            # the other process's jobs stay here, unused
                        jobs[count] = payload
                        count += 1
                    else:
                        state["ended"] = True
                    arrived.notify_all()
                if not size:
                    break
        with arrived:
            state["done"] = True
            arrived.notify_all()

    threading.Thread(target=reader, daemon=True).start()
    while len(record := os.read(order, _NUMBER.size)) == _NUMBER.size:
        number = _NUMBER.unpack(record)[0]
        with arrived:
            arrived.wait_for(lambda number=number: number in jobs or state["done"])
            payload = jobs.pop(number, None)
        if payload is None:
            return 1
        pickle.loads(payload).run()
    with arrived:
        arrived.wait_for(lambda: state["done"])
    return 0 if state["ended"] else 1


def _run_all(jobs: list[_Job]) -> None:
    for j in jobs:
        j.run()


def _split(jobs: list[_Job]) -> None:
    """Every other job in a forked child, the rest here (a failed child's half here too)."""
    if len(jobs) < MIN_TO_SPLIT or not _two_cores():
        _run_all(jobs)
        return
    mine, theirs = jobs[0::2], jobs[1::2]
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:                      # the child: its share, then out without cleanup
        code = 0
        try:
            _run_all(theirs)
        except BaseException:         # an interrupt or a failure: the parent will know
            code = 1
        os._exit(code)
    try:
        _run_all(mine)
    except BaseException:
        os.kill(pid, signal.SIGTERM)
        os.waitpid(pid, 0)
        raise
    _, status = os.waitpid(pid, 0)
    if status != 0:
        _run_all(theirs)


def _write(items: list[_Job]) -> None:
    sent = [j for j in items if j.sent]
    here = [j for j in items if not j.sent]
    if not sent:
        _split(here)
        return
    renderer = _renderer              # one batch per command: it ends here, later jobs stay
    try:
        _run_all(here)
        status = renderer.finish()
    except BaseException:             # an interrupt or a failure here: stop it and its helper
        renderer.stop()
        raise
    if status != 0:   # nothing of it may still write while its jobs are drawn here
        renderer.stop()
        _run_all(sent)
