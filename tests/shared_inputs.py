"""Inputs that several test modules share: the checkout's folders, the ``design`` command's
target, the bad inputs of the ``forward`` command, and the small problems the solver contract
is checked on.

The fixtures built on them are in ``conftest.py``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rodbench.benchmark.problem import Problem
from rodbench.model.geometry import turning_to_xy, write_shape_csv
from rodbench.model.inextensible import solve_static

ROOT = Path(__file__).resolve().parents[1]
"""The checkout: the folder of ``pyproject.toml``, ``docs/`` and ``examples/``."""
EXAMPLES = ROOT / "examples"
"""The example plug-ins' folder."""

DL = 0.01
ORIGIN = (0.3, -0.2)
THETA0 = 0.4
RATIO = 0.15
NATURAL = 0.3 * np.sin(np.linspace(0.0, 3.0, 18))
"""The design target: the static shape of ``NATURAL`` at ``dl/L_gb = RATIO``, clamped at
``THETA0``, in metres (edges ``DL``) from ``ORIGIN``."""


def write_design_target(path: Path) -> Path:
    """Write the design target (see :data:`NATURAL`) as CSV to ``path``; return ``path``."""
    eq = solve_static(NATURAL, RATIO, THETA0)
    write_shape_csv(path, np.asarray(ORIGIN) + DL * eq.xy)
    return path


def write_text(tmp_path: Path, text: str, name: str = "bad.csv") -> str:
    """Write ``text`` to ``tmp_path / name``; return the path as a string."""
    path = tmp_path / name
    path.write_text(text)
    return str(path)


FORWARD_BAD = {
    "missing file": (lambda p: str(p / "nope.csv"), ["--dl-over-lgb", "0.1"], "no such file"),
    "directory": (lambda p: str(p), ["--dl-over-lgb", "0.1"], "is a directory"),
    "other header": (lambda p: write_text(p, "u,v\n0,0\n1,0\n2,0\n"), ["--dl-over-lgb", "0.1"],
                     "header 'x,y' or a first point"),
    "not numeric": (lambda p: write_text(p, "x,y\n0,0\n1,a\n2,0\n"), ["--dl-over-lgb", "0.1"],
                    "not two numbers"),
    "nan": (lambda p: write_text(p, "x,y\n0,0\n1,nan\n2,0\n"), ["--dl-over-lgb", "0.1"],
            "NaN or infinite"),
    "inf": (lambda p: write_text(p, "x,y\n0,0\n1,0\ninf,0\n"), ["--dl-over-lgb", "0.1"],
            "NaN or infinite"),
    "two nodes": (lambda p: write_text(p, "x,y\n0,0\n1,0\n"), ["--dl-over-lgb", "0.1"],
                  "at least 3 nodes"),
    "repeated": (lambda p: write_text(p, "x,y\n0,0\n1,0\n1,0\n2,0\n"), ["--dl-over-lgb", "0.1"],
                 "repeated"),
    "unequal": (lambda p: write_text(p, "x,y\n0,0\n1,0\n3,0\n"), ["--dl-over-lgb", "0.1"],
                "--resample N"),
    "zero ratio": (lambda p: write_text(p, "x,y\n0,0\n1,0\n2,0\n"), ["--dl-over-lgb", "0"],
                   "positive and finite"),
    "nan ratio": (lambda p: write_text(p, "x,y\n0,0\n1,0\n2,0\n"), ["--dl-over-lgb", "nan"],
                  "positive and finite"),
    "negative modulus": (lambda p: write_text(p, "x,y\n0,0\n1,0\n2,0\n"),
                         ["--youngs-modulus", "-1", "--radius", "1e-3", "--density", "1000"],
                         "positive and finite"),
    "negative radius in scientific notation": (
        lambda p: write_text(p, "x,y\n0,0\n1,0\n2,0\n"),
        ["--youngs-modulus", "1e9", "--radius", "-2e-3", "--density", "1000"],
        "radius must be positive and finite, got -0.002"),
    "negative ratio": (lambda p: write_text(p, "x,y\n0,0\n1,0\n2,0\n"), ["--dl-over-lgb", "-.1"],
                       "dl_over_lgb must be positive and finite"),
    "partial physical": (lambda p: write_text(p, "x,y\n0,0\n1,0\n2,0\n"),
                         ["--youngs-modulus", "1e9"], "as well"),
    "no material": (lambda p: write_text(p, "x,y\n0,0\n1,0\n2,0\n"), [], "give dl_over_lgb"),
}
"""Bad inputs of ``rodbench forward``: case -> (file maker, options, words of the error)."""


def tiny_problem(n_nodes: int = 6) -> Problem:
    """A reachable target: the equilibrium of a known natural shape of ``n_nodes`` nodes."""
    if n_nodes == 6:
        natural = np.array([0.3, -0.2, 0.25, 0.1])
    else:
        natural = 0.3 * np.sin(np.linspace(0.0, 3.0, n_nodes - 2))
    eq = solve_static(natural, 0.3, 0.2)
    return Problem("conformance", "tiny", 0, eq.xy, 0.3, natural=natural)


def unreachable_problem(n_nodes: int = 8) -> Problem:
    """A soft rod asked to curl upwards: no natural shape holds it (paper Fig. 6)."""
    return Problem("conformance", "unreachable", 0, turning_to_xy(np.full(n_nodes - 2, 0.25)),
                   0.6, feasible=False)


def bench_main(argv: list[str]) -> int:
    """``rodbench bench ...`` through a parser that holds only the ``bench`` command: its
    exit status, with the exceptions a study raises left to the test."""
    from rodbench.cli import _Parser
    from rodbench.commands import bench

    parser = _Parser(prog="rodbench")
    sub = parser.add_subparsers(dest="command", parser_class=_Parser)
    sub.required = True
    bench.register(sub)
    args = parser.parse_args(argv)
    return args.func(args)
