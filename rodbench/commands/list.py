"""``rodbench list problems|solvers|instances FAMILY``: what the benchmark holds."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "list",
        help="list problem families and suites, a family's instances, or solvers",
        description="List the problem families and suites with their sizes, the instance ids "
        "of one family (with their description), or the registered solvers with their family, "
        "availability and default parameters.",
    )
    p.add_argument("what", choices=("problems", "instances", "solvers"), help="what to list")
    p.add_argument("family", nargs="?", metavar="FAMILY",
                   help="with 'instances': the family whose instances to list")
    p.set_defaults(func=run)


def _problems() -> list[str]:
    from rodbench.benchmark.family import get_family
    from rodbench.benchmark.suites import SUITES, family_names

    lines = ["families (instances: 'rodbench list instances FAMILY'):"]
    for name in family_names():
        family = get_family(name)
        lines.append(f"  {name:<15} {len(family.instances()):>3}  {family.description}")
    lines.append("suites:")
    for s in SUITES.values():
        lines.append(f"  {s.label:<15} {len(s.members):>3}  {s.description}")
    return lines


def _instances(name: str | None) -> list[str]:
    from rodbench.benchmark.family import get_family
    from rodbench.benchmark.suites import family_names
    from rodbench.errors import InputError

    if name is None:
        raise InputError(f"name the family whose instances to list: {', '.join(family_names())}")
    family = get_family(name)
    lines = [f"{'problem':<34} {'N':>4}  description"]
    for instance in family.instances():
        problem = family.make(instance)
        lines.append(f"{problem.name:<34} {problem.n_nodes:>4}  {problem.description}")
    return lines


def _solvers() -> list[str]:
    from rodbench.benchmark.solver import registry

    if not len(registry):
        return ["no solvers registered"]
    lines = [f"{'name':<20} {'family':<14} {'available':<9}  default parameters"]
    for name in registry:
        cls = registry[name]
        params = ", ".join(f"{k}={v!r}" for k, v in cls.parameters.items()) or "-"
        available = "yes" if cls.available() else f"no (needs {', '.join(cls.requires)})"
        lines.append(f"{name:<20} {cls.family:<14} {available:<9}  {params}")
    for prefix, base in registry.namespaces.items():
        lines.extend(_namespace(prefix, base))
    return lines


def _namespace(prefix: str, base: type) -> list[str]:
    """The line of a solver namespace (``ng:NAME``) and its ``names``: how to see them."""
    params = ", ".join(f"{k}={v!r}" for k, v in base.parameters.items()) or "-"
    available = "yes" if base.available() else f"no (needs {', '.join(base.requires)})"
    return [f"{prefix + ':NAME':<20} {base.family:<14} {available:<9}  {params}",
            f"  {prefix}:NAME: {base.names}"]


def run(args: argparse.Namespace) -> int:
    if args.what == "instances":
        lines = _instances(args.family)
    elif args.family is not None:
        from rodbench.errors import InputError

        raise InputError(f"'list {args.what}' takes no FAMILY; did you mean 'list instances "
                         f"{args.family}'?")
    else:
        lines = _problems() if args.what == "problems" else _solvers()
    print("\n".join(lines))
    return 0
