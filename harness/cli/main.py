"""The ftcsim command line: run, reproduce, regress, inspect and compare flight-control scenarios.

Each sub-command lives in its own module under :mod:`ftcsim.harness.cli.args` and provides
``add_parser(subparsers)``, which registers its arguments and sets ``func`` (args -> exit code).
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence

from ftcsim.aircraft.data import DataFileError
from ftcsim.harness.runtime.errors import InputError

__all__ = ["main"]

# Sub-command modules, in the order ``ftcsim --help`` lists them.
COMMANDS: tuple[str, ...] = (
    "run",
    "reproduce",
    "regress",
    "model",
    "compare",
    "margins",
    "campaign",
)

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_BAD_INPUT = 2


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr and exit code 2."""

    def error(self, message: str) -> None:
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


class _Version(argparse.Action):
    """``--version``: print ``ftcsim <version>`` and exit 0 (the commit asked of git only then)."""

    def __init__(
        self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None
    ):
        super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        from ftcsim.harness.runtime.project import code_version

        print(f"ftcsim {code_version()}")
        parser.exit(EXIT_OK)


def build_parser() -> argparse.ArgumentParser:
    """Return the full ``ftcsim`` argument parser."""
    parser = _Parser(prog="ftcsim", description=__doc__.splitlines()[0])
    parser.add_argument(
        "--version",
        action=_Version,
        help="print ftcsim's version (with the commit of its checkout, when it runs from one)",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name in COMMANDS:
        importlib.import_module(f"ftcsim.harness.cli.{name}").add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI and return its exit code.

    0 ok, 1 failure or regression (or outputs that could not be written), 2 bad input, 130 / 143
    interrupted by SIGINT / SIGTERM (see :mod:`ftcsim.harness.runtime.interrupts`).
    """
    from ftcsim.harness.runtime.interrupts import (
        Interrupted,
        quiet_teardown,
        raising_interrupts,
        received,
    )

    with raising_interrupts():
        try:
            code = _dispatch(argv)
            if received() is not None:  # the command handled the interrupt and said so itself
                code = 128 + received()
        except Interrupted as exc:  # the work is stopped and cleaned up by now
            print(
                f"ftcsim: interrupted by {exc.name}: stopped; complete outputs kept, "
                "partial ones removed",
                file=sys.stderr,
            )
            code = exc.exit_code
    if code >= 128:  # interrupted: after raising_interrupts() has put its own hook back
        quiet_teardown()
    return code


def _dispatch(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    from ftcsim.controllers.errors import ControllerError
    from ftcsim.harness.plants.base import PlantError
    from ftcsim.harness.runtime.errors import OutputError

    try:
        return _call(args)
    except OutputError as exc:  # a full disk, a permission: nothing half-written
        print(f"ftcsim: error: {exc}", file=sys.stderr)
        return EXIT_FAILURE
    except BrokenPipeError:  # `ftcsim ... | head`: the reader left; no traceback for that
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_FAILURE
    except (InputError, DataFileError) as exc:
        print(f"ftcsim: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (PlantError, ControllerError) as exc:  # e.g. a failed trim: named, one line
        print(f"ftcsim: {type(exc).__name__}: {exc}", file=sys.stderr)
        return EXIT_FAILURE


def _call(args: argparse.Namespace) -> int:
    from ftcsim.harness.runtime.interrupts import Interrupted, received

    try:
        return int(args.func(args))
    except Exception:
        if received() is not None:  # an interrupt that came back as another error: say only that
            raise Interrupted(received()) from None
        raise


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
