"""Command line: ``python -m rodbench COMMAND ...``.

Each command lives in its own module under :mod:`rodbench.commands` and exposes
``register(subparsers)``, which adds its parser and sets ``func(args) -> int``. Bad input is
reported as one sentence on stderr with exit status 2; a failed solve with exit status 3; a run
whose worker processes cannot start with exit status 4; an answer that misses its target with
exit status 5 (:data:`rodbench.commands._common.MISSED_STATUS`); an interrupt with 130. Every
command runs with :data:`rodbench.defaults.BLAS_THREADS` BLAS threads.

:func:`main` imports the module of the command it runs only, and that module imports the model
when its command runs, so that ``rodbench --help`` and a refusal of bad input answer at once.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from collections.abc import Sequence

from rodbench.commands import SUMMARIES
from rodbench.defaults import BLAS_THREADS
from rodbench.errors import InputError, SolveError, WorkerError

COMMANDS = tuple(SUMMARIES)
"""Modules of :mod:`rodbench.commands`, in the order ``--help`` lists them."""


_NUMBER = re.compile(r"-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?|-inf|-nan", re.IGNORECASE)
"""A negative number as a token, the scientific notation included (argparse's own test takes
``-2`` and ``-2.5`` but reads ``-2e-3`` as an option)."""


def attach_negative_numbers(argv: Sequence[str]) -> list[str]:
    """``--opt -2e-3`` as ``--opt=-2e-3``, so that a negative value reaches its validator."""
    out: list[str] = []
    for token in argv:
        if (out and _NUMBER.fullmatch(token) and out[-1].startswith("--")
                and "=" not in out[-1]):
            out[-1] = f"{out[-1]}={token}"
        else:
            out.append(token)
    return out


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (``rodbench forward: error: ...``) and exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message}\n")


def named_command(argv: Sequence[str]) -> str:
    """The command ``argv`` names: its first token that is not an option (the top-level options
    take no value), or ``""``."""
    return next((token for token in argv if not token.startswith("-")), "")


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser of every command; with ``command``, that command's in full (its module
    imported) and the others by their one-line help only (:data:`rodbench.commands.SUMMARIES`),
    as :func:`main` asks for it."""
    parser = _Parser(
        prog="rodbench",
        description="Inverse design of planar clamped-free elastic rods under gravity.",
    )
    from rodbench import __version__

    parser.add_argument("--version", action="version", version=f"rodbench {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMANDS:
        if command is None or name == command:
            importlib.import_module(f"rodbench.commands.{name}").register(sub)
        else:
            sub.add_parser(name, help=SUMMARIES[name], add_help=False)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    argv = attach_negative_numbers(sys.argv[1:] if argv is None else argv)
    args = build_parser(named_command(argv)).parse_args(argv)
    from threadpoolctl import threadpool_limits

    try:
        with threadpool_limits(BLAS_THREADS, user_api="blas"):
            return int(args.func(args) or 0)
    except InputError as exc:
        print(f"rodbench {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except SolveError as exc:
        print(f"rodbench {args.command}: error: {exc}", file=sys.stderr)
        return 3
    except WorkerError as exc:
        print(f"rodbench {args.command}: error: {exc}", file=sys.stderr)
        return 4
    except KeyboardInterrupt:
        print(f"rodbench {args.command}: interrupted", file=sys.stderr)
        return 130
