"""Interrupts: SIGINT and SIGTERM stop a command promptly and cleanly.

While a command runs (:func:`raising_interrupts`), either signal raises :class:`Interrupted` in
the main thread at the next Python instruction, so every ``finally`` and ``with`` on the way out
runs: a JSBSim plant removes its generated model folder, an output set being written is removed
and the previous one stays whole. The CLI turns it into one line and the shell's exit code for a
signal, 128 + N (130 for SIGINT, 143 for SIGTERM).

:class:`Interrupted` is a :class:`KeyboardInterrupt` (a :class:`BaseException`), so that no
``except Exception`` on the way (a run status, a suite case reported as an error) can swallow
it, and code that handles Ctrl-C (a campaign stores its finished runs and prints how to resume)
handles SIGTERM the same way. The first signal raises; signals that arrive while the command
cleans up are ignored, so a second Ctrl-C cannot cut the cleanup in two.
:func:`signals_deferred` holds both signals back over a step that must not be interrupted
half-way (swapping an output set in).
"""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager

from ftcsim.fileio.atomic import signals_deferred

__all__ = ["Interrupted", "SIGNALS", "check", "raising_interrupts", "received", "signals_deferred"]

SIGNALS = (signal.SIGINT, signal.SIGTERM)
_received: list[int] = []  # the signal the active raising_interrupts() has seen, if any


def check() -> None:
    """Raise :class:`Interrupted` again if a signal came and its exception was lost.

    An exception raised inside a callback from compiled code (JSBSim's logger) may be printed
    and dropped by that code, which then carries on; long loops call this once per step so
    that such a signal still stops them. Cheap: one list test.
    """
    if _received:
        raise Interrupted(_received[0])


def received() -> int | None:
    """The signal received while :func:`raising_interrupts` is active, or None.

    An :class:`Interrupted` raised inside a callback from compiled code (JSBSim's logger) may
    come back as that library's own error; the CLI asks here before it reports one.
    """
    return _received[0] if _received else None


class Interrupted(KeyboardInterrupt):
    """A command stopped by SIGINT or SIGTERM.

    Parameters
    ----------
    signum : int
        The signal received.
    """

    def __init__(self, signum: int) -> None:
        self.signum = int(signum)
        super().__init__(self.name)

    @property
    def name(self) -> str:
        """``"SIGINT"`` or ``"SIGTERM"``."""
        return signal.Signals(self.signum).name

    @property
    def exit_code(self) -> int:
        """128 + the signal number: 130 for SIGINT, 143 for SIGTERM (the shell's convention)."""
        return 128 + self.signum


def quiet_teardown() -> None:
    """Drop "Exception ignored" reports for the rest of this process (it is exiting interrupted).

    After an interrupt the CLI has printed its one line and returns its exit code; at interpreter
    exit, the process pools' own exit hooks (concurrent.futures' wake-up pipe, closed by the
    interrupt's clean-up) can fail and would print a traceback under it (measured: OSError EBADF
    in ``_python_exit`` after SIGTERM in the ``regress --jobs 2`` interrupt test).
    """
    sys.unraisablehook = lambda info: None


@contextmanager
def raising_interrupts() -> Iterator[None]:
    """While active, the first SIGINT or SIGTERM raises :class:`Interrupted`; later ones wait.

    The previous handlers are restored on exit. Outside the main thread (where Python cannot
    install handlers) it does nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.getsignal(s) for s in SIGNALS}
    _received.clear()

    def handler(signum: int, frame) -> None:
        if _received:  # cleaning up after the first one: let it finish
            return
        _received.append(signum)
        raise Interrupted(signum)

    previous_hook = sys.unraisablehook

    def unraisable(info) -> None:
        # raised where Python cannot propagate it (a __del__, a callback inside numba's first
        # compile): printed as "Exception ignored" it would break the one-line report, and
        # check() raises it again at the next step anyway
        if isinstance(info.exc_value, Interrupted):
            return
        # and once interrupted, an object the interrupt left half-built fails in its finalizer
        # (llvmlite's OutputString.__del__ meets no _ptr: measured under load in the regress
        # --jobs 2 interrupt test); its teardown is no news to the user
        if _received:
            return
        previous_hook(info)

    for s in SIGNALS:
        signal.signal(s, handler)
    sys.unraisablehook = unraisable
    try:
        yield
    finally:
        sys.unraisablehook = previous_hook
        for s, h in previous.items():
            signal.signal(s, h)
        _received.clear()
