"""``rodbench list problems|solvers``: what the benchmark holds."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "list",
        help="list problem families and suites, or solvers",
        description="List the problem families and suites with their sizes, or the registered "
        "solvers with their family, availability and default parameters.",
    )
    p.add_argument("what", choices=("problems", "solvers"), help="what to list")
    p.set_defaults(func=run)


def _problems() -> list[str]:
    from rodbench.suites import FAMILIES, SUITES

    lines = ["families:"]
    for name, module in FAMILIES.items():
        summary = (module.__doc__ or "").strip().splitlines()[0].split(": ", 1)[-1]
        lines.append(f"  {name:<15} {len(module.instances()):>3}  {summary}")
    lines.append("suites:")
    for s in SUITES.values():
        lines.append(f"  {s.label:<15} {len(s.members):>3}  {s.description}")
    return lines


def _solvers() -> list[str]:
    from rodbench.solver import registry

    if not len(registry):
        return ["no solvers registered"]
    lines = [f"{'name':<20} {'family':<14} {'available':<9}  default parameters"]
    for name in registry:
        cls = registry[name]
        params = ", ".join(f"{k}={v!r}" for k, v in cls.parameters.items()) or "-"
        available = "yes" if cls.available() else f"no (needs {', '.join(cls.requires)})"
        lines.append(f"{name:<20} {cls.family:<14} {available:<9}  {params}")
    return lines


def run(args: argparse.Namespace) -> int:
    print("\n".join(_problems() if args.what == "problems" else _solvers()))
    return 0
