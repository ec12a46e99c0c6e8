"""Interrupts (harness/runtime/interrupts.py): SIGINT and SIGTERM raised, deferred, reported once."""

from __future__ import annotations

import signal
import sys


def test_an_interrupt_raised_where_python_cannot_propagate_it_is_not_printed(monkeypatch):
    # a signal that lands in a __del__ (or a callback inside numba's first compile) is an
    # "unraisable" exception: printed, it would break the one-line report; check() raises it
    from ftcsim.harness.runtime import interrupts

    reported: list[BaseException] = []
    monkeypatch.setattr(sys, "unraisablehook", lambda info: reported.append(info.exc_value))

    class RaisesInDel:
        def __init__(self, exc: BaseException) -> None:
            self.exc = exc

        def __del__(self) -> None:
            raise self.exc

    with interrupts.raising_interrupts():
        RaisesInDel(interrupts.Interrupted(signal.SIGINT))  # dropped at once: __del__ runs
        RaisesInDel(ValueError("a real bug"))  # anything else is still reported
    assert [type(e) for e in reported] == [ValueError]
    RaisesInDel(interrupts.Interrupted(signal.SIGINT))  # outside a command: reported as ever
    assert [type(e) for e in reported] == [ValueError, interrupts.Interrupted]


def test_after_an_interrupt_a_half_built_objects_finalizer_is_not_printed(monkeypatch):
    # the interrupt lands in a constructor (llvmlite's OutputString, under load): the object's
    # __del__ then fails on what was never set; before any interrupt such a failure is a bug
    from ftcsim.harness.runtime import interrupts

    reported: list[BaseException] = []
    monkeypatch.setattr(sys, "unraisablehook", lambda info: reported.append(info.exc_value))

    class HalfBuilt:
        def __del__(self) -> None:
            if self._ptr is not None:  # AttributeError: __init__ never ran to set it
                pass

    with interrupts.raising_interrupts():
        HalfBuilt()  # no interrupt yet: reported
        assert [type(e) for e in reported] == [AttributeError]
        interrupts._received.append(signal.SIGINT)  # as the handler records the first signal
        HalfBuilt()  # interrupted: its teardown is dropped
    assert [type(e) for e in reported] == [AttributeError]


def test_the_exit_code_is_the_shells_128_plus_the_signal():
    from ftcsim.harness.runtime.interrupts import Interrupted

    for sig, code, name in ((signal.SIGINT, 130, "SIGINT"), (signal.SIGTERM, 143, "SIGTERM")):
        exc = Interrupted(sig)
        assert (exc.exit_code, exc.name, exc.signum) == (code, name, int(sig))
        assert isinstance(exc, KeyboardInterrupt)  # no `except Exception` swallows it


def test_the_first_signal_raises_later_ones_wait_and_the_handlers_come_back():
    from ftcsim.harness.runtime import interrupts

    before = {s: signal.getsignal(s) for s in interrupts.SIGNALS}
    with interrupts.raising_interrupts():
        assert interrupts.received() is None
        try:
            signal.raise_signal(signal.SIGTERM)
            raise AssertionError("SIGTERM did not raise")
        except interrupts.Interrupted as exc:
            assert exc.signum == signal.SIGTERM
            assert interrupts.received() == signal.SIGTERM
            signal.raise_signal(signal.SIGINT)  # cleaning up: ignored, the cleanup goes on
        # a loop that lost the exception (compiled code swallowed it) stops at its next check
        try:
            interrupts.check()
            raise AssertionError("check() did not raise")
        except interrupts.Interrupted as exc:
            assert exc.signum == signal.SIGTERM
    assert {s: signal.getsignal(s) for s in interrupts.SIGNALS} == before
    assert interrupts.received() is None
    interrupts.check()  # outside a command: nothing to raise


def test_an_interrupted_process_exits_without_exception_ignored_reports():
    # what a pool's exit hook meets after an interrupt (a closed pipe) must not print under the
    # CLI's one line; without quiet_teardown the same finalizer prints "Exception ignored in"
    import subprocess
    import sys

    code = (
        "import os\n"
        "from ftcsim.harness.runtime.interrupts import quiet_teardown\n"
        "class Pipe:\n"
        "    def __del__(self):\n"
        "        os.write(-1, b'')\n"
        "{teardown}p = Pipe()\n"
        "del p\n"
    )
    for teardown, expect_quiet in (("quiet_teardown()\n", True), ("", False)):
        out = subprocess.run(
            [sys.executable, "-c", code.format(teardown=teardown)],
            capture_output=True,
            text=True,
            check=True,
        )
        assert ("Exception ignored" not in out.stderr) == expect_quiet, out.stderr


def test_the_cli_leaves_the_quiet_hook_in_place_after_an_interrupt(monkeypatch, capsys):
    # raising_interrupts() puts its predecessor's hook back on exit: the quiet one must come after
    import importlib
    import sys

    from ftcsim.harness.runtime.interrupts import Interrupted

    cli = importlib.import_module("ftcsim.harness.cli.main")  # the module, not its main()

    def interrupted(argv):
        raise Interrupted(15)

    monkeypatch.setattr(cli, "_dispatch", interrupted)
    monkeypatch.setattr(sys, "unraisablehook", sys.unraisablehook)  # restored after the test
    before = sys.unraisablehook
    assert cli.main([]) == 143
    assert "interrupted by SIGTERM" in capsys.readouterr().err
    assert sys.unraisablehook is not before
    monkeypatch.setattr(cli, "_dispatch", lambda argv: 0)
    monkeypatch.setattr(sys, "unraisablehook", before)
    assert cli.main([]) == 0 and sys.unraisablehook is before  # a run not interrupted: untouched
