"""Signals (SIGINT, SIGTERM, SIGHUP) as a clean stop, at any moment of a command.

Before a command has anything to clean up (start-up, imports), a signal ends the process at
once with one line and exit code 130.  Once the command runs (:func:`graceful`), a signal
raises :class:`Interrupted`, a ``BaseException`` (so that no library's ``except Exception``
swallows it), which unwinds and removes temporary folders.  Inside :func:`deferred` (the
commit of a result folder, IPOPT's iterations) a signal is only recorded and acted on when
the block ends, so that a commit is never cut in half and IPOPT stops at its next iteration.
(Signals are recorded rather than blocked: a blocked signal would still reach Python through
one of the other threads that numerical libraries start.)
"""

from __future__ import annotations

import contextlib
import os
import signal
from collections.abc import Iterator

SIGNALS = tuple(s for s in (getattr(signal, n, None) for n in ("SIGINT", "SIGTERM", "SIGHUP"))
                if s is not None)
EXIT_CODE = 130  # for every signal, as a shell reports Ctrl-C
MESSAGE = "dwbopt: interrupted; previous results were left untouched\n"

_state: dict = {"received": None, "mode": "exit"}   # mode: exit | raise | record


class Interrupted(BaseException):  # noqa: N818 - it is an interruption, not an error
    """A signal asked dwbopt to stop."""

    def __init__(self, signum: int | None = None):
        self.signum = signum
        super().__init__(signum)


def _handler(signum: int, frame: object) -> None:  # noqa: ARG001 - signal handler signature
    _state["received"] = signum
    if _state["mode"] == "exit":
        # Nothing to clean up yet: say so and stop now, whatever is being imported.
        os.write(2, MESSAGE.encode())
        os._exit(EXIT_CODE)
    if _state["mode"] == "raise":
        raise Interrupted(signum)
    # "record": inside a C library that polls received() (IPOPT's iteration callback).


def install() -> None:
    """Handle the stop signals (in the main thread; elsewhere the defaults stay)."""
    with contextlib.suppress(ValueError):
        for s in SIGNALS:
            signal.signal(s, _handler)


def graceful() -> None:
    """From now on a signal raises :class:`Interrupted` instead of ending the process."""
    _state["mode"] = "raise"


@contextlib.contextmanager
def deferred() -> Iterator[None]:
    """Inside, a signal is only recorded (for code that polls :func:`received`, such as
    IPOPT's iteration callback); on leaving, a recorded signal raises :class:`Interrupted`."""
    mode = _state["mode"]
    _state["mode"] = "record"
    try:
        yield
    finally:
        _state["mode"] = mode
    if mode != "exit":
        check()


def received() -> int | None:
    """The last signal received, if any."""
    return _state["received"]


def check() -> None:
    """Raise :class:`Interrupted` if a signal was received (and perhaps swallowed)."""
    if _state["received"] is not None:
        raise Interrupted(_state["received"])


def reset() -> None:
    """Forget received signals (for a new command in the same process)."""
    _state["received"] = None


def test_hook(phase: str) -> None:
    """For tests: ``DWBOPT_TEST_HOOK=phase:kill`` (or ``:term``, ``:int``) sends this process
    that signal when it reaches ``phase`` (``ipopt-iteration``, ``written``, ``commit``,
    ``aside``, ``exchanged``, ``removing``)."""
    spec = os.environ.get("DWBOPT_TEST_HOOK", "")
    name, _, action = spec.partition(":")
    if name == phase:
        sig = {"kill": signal.SIGKILL, "int": signal.SIGINT}.get(action, signal.SIGTERM)
        os.kill(os.getpid(), sig)
