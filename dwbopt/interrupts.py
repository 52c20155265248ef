"""Signals (SIGINT, SIGTERM, SIGHUP) as a clean stop, at any moment of a command.

Before a command has anything to clean up (start-up, imports), a signal ends the process at
once with one line and exit code 130.  Once the command runs (:func:`graceful`), a signal
raises :class:`Interrupted`, a ``BaseException`` (so that no library's ``except Exception``
swallows it), which unwinds and removes temporary folders.  The commit of a result folder
runs with the signals held back (:func:`held`), so that it is never cut in half; a signal
that arrives then is acted on right after.  Every signal received is also remembered
(:func:`received`), for code that must ask after a C library (IPOPT) has swallowed one.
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

_state = {"received": None, "graceful": False}


class Interrupted(BaseException):  # noqa: N818 - it is an interruption, not an error
    """A signal asked dwbopt to stop."""

    def __init__(self, signum: int | None = None):
        self.signum = signum
        super().__init__(signum)


def _handler(signum: int, frame: object) -> None:  # noqa: ARG001 - signal handler signature
    _state["received"] = signum
    if not _state["graceful"]:
        # Nothing to clean up yet: say so and stop now, whatever is being imported.
        os.write(2, MESSAGE.encode())
        os._exit(EXIT_CODE)
    raise Interrupted(signum)


def install() -> None:
    """Handle the stop signals (in the main thread; elsewhere the defaults stay)."""
    with contextlib.suppress(ValueError):
        for s in SIGNALS:
            signal.signal(s, _handler)


def graceful() -> None:
    """From now on a signal raises :class:`Interrupted` instead of ending the process."""
    _state["graceful"] = True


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


@contextlib.contextmanager
def held() -> Iterator[None]:
    """Hold the stop signals back for the duration; they are delivered on leaving."""
    try:
        old = signal.pthread_sigmask(signal.SIG_BLOCK, SIGNALS)
    except (AttributeError, ValueError, OSError):
        yield
        return
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def test_hook(phase: str) -> None:
    """For tests: ``DWBOPT_TEST_HOOK=phase:kill`` (or ``:term``, ``:int``) sends this process
    that signal when it reaches ``phase`` (``ipopt-iteration``, ``written``, ``commit``,
    ``aside``, ``exchanged``)."""
    spec = os.environ.get("DWBOPT_TEST_HOOK", "")
    name, _, action = spec.partition(":")
    if name == phase:
        sig = {"kill": signal.SIGKILL, "int": signal.SIGINT}.get(action, signal.SIGTERM)
        os.kill(os.getpid(), sig)


def hook_set(prefix: str) -> bool:
    return os.environ.get("DWBOPT_TEST_HOOK", "").startswith(prefix)
