"""Command line: ``python -m rodbench COMMAND ...``.

Each command lives in its own module under :mod:`rodbench.commands` and exposes
``register(subparsers)``, which adds its parser and sets ``func(args) -> int``. Bad input is
reported as one sentence on stderr with exit status 2; a failed solve with exit status 3; a run
whose worker processes cannot start with exit status 4. Every command runs with
:data:`rodbench.defaults.BLAS_THREADS` BLAS threads.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from collections.abc import Sequence

from threadpoolctl import threadpool_limits

from rodbench.defaults import BLAS_THREADS
from rodbench.errors import InputError, SolveError, WorkerError

COMMANDS = ("run", "reference", "report", "export", "design", "designable", "forward", "list",
            "show", "paper", "bench", "tune")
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


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="rodbench",
        description="Inverse design of planar clamped-free elastic rods under gravity.",
    )
    from rodbench import __version__

    parser.add_argument("--version", action="version", version=f"rodbench {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMANDS:
        importlib.import_module(f"rodbench.commands.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    argv = sys.argv[1:] if argv is None else argv
    args = build_parser().parse_args(attach_negative_numbers(argv))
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
