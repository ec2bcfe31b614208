"""``rodbench list problems|solvers|instances FAMILY``: what the benchmark holds.

The rows are :func:`rodbench.list_families`, :func:`rodbench.list_suites`,
:func:`rodbench.list_instances` and :func:`rodbench.list_solvers`; this module lays them out.
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping
from typing import Any

from rodbench.benchmark.catalogue import (
    SolverEntry,
    list_families,
    list_instances,
    list_solvers,
    list_suites,
)
from rodbench.benchmark.suites import family_names
from rodbench.commands import SUMMARIES
from rodbench.errors import InputError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "list",
        help=SUMMARIES["list"],
        description="List the problem families and suites with their sizes, the instance ids "
        "of one family (with their description), or the registered solvers with their family, "
        "availability and default parameters.",
    )
    p.add_argument("what", choices=("problems", "instances", "solvers"), help="what to list")
    p.add_argument("family", nargs="?", metavar="FAMILY",
                   help="with 'instances': the family whose instances to list")
    p.set_defaults(func=run)


def _problems() -> list[str]:
    lines = ["families (instances: 'rodbench list instances FAMILY'):"]
    lines.extend(f"  {f.name:<15} {f.n_instances:>3}  {f.description}" for f in list_families())
    lines.append("suites:")
    lines.extend(f"  {s.label:<15} {len(s.members):>3}  {s.description}" for s in list_suites())
    return lines


def _instances(family: str | None) -> list[str]:
    if family is None:
        raise InputError(f"name the family whose instances to list: {', '.join(family_names())}")
    return [f"{'problem':<34} {'N':>4}  description",
            *(f"{i.name:<34} {i.n_nodes:>4}  {i.description}" for i in list_instances(family))]


def _parameters(parameters: Mapping[str, Any]) -> str:
    return ", ".join(f"{k}={v!r}" for k, v in parameters.items()) or "-"


def _solver_lines(entry: SolverEntry) -> list[str]:
    """A solver's line; a namespace's (``ng:NAME``) with a second saying which names it takes."""
    available = "yes" if entry.available else f"no (needs {', '.join(entry.requires)})"
    lines = [f"{entry.name:<20} {entry.family:<14} {available:<9}  "
             f"{_parameters(entry.parameters)}"]
    if entry.names is not None:
        lines.append(f"  {entry.name}: {entry.names}")
    return lines


def _solvers() -> list[str]:
    entries = list_solvers()
    if not entries:
        return ["no solvers registered"]
    lines = [f"{'name':<20} {'family':<14} {'available':<9}  default parameters"]
    for entry in entries:
        lines.extend(_solver_lines(entry))
    return lines


def run(args: argparse.Namespace) -> int:
    if args.what == "instances":
        lines = _instances(args.family)
    elif args.family is not None:
        raise InputError(f"'list {args.what}' takes no FAMILY; did you mean 'list instances "
                         f"{args.family}'?")
    else:
        lines = _problems() if args.what == "problems" else _solvers()
    print("\n".join(lines))
    return 0
