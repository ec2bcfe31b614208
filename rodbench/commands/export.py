"""``rodbench export``: a run folder in another tool's format (IOHprofiler's, for
IOHanalyzer). A thin wrapper of :func:`rodbench.report.ioh_export.export_ioh`."""

from __future__ import annotations

import argparse
import os

from rodbench.commands import SUMMARIES
from rodbench.commands._common import add_output_argument
from rodbench.errors import InputError

FORMATS = ("ioh",)
"""The formats ``export`` writes."""


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "export",
        help=SUMMARIES["export"],
        description="Write the tasks of one or more run folders in IOHprofiler's format: one "
        "folder per solver, with an IOHprofiler_f*_NAME.json per problem and a data file "
        "per problem and dimension whose runs are the tasks' anytime traces (forward solves "
        "and best error so far). Zip OUT, or a solver's folder, to upload it to IOHanalyzer.",
    )
    p.add_argument("directories", nargs="+", metavar="DIR",
                   help="run folder written by `rodbench run`")
    p.add_argument("--format", default="ioh", metavar="FORMAT",
                   help=f"output format: {', '.join(FORMATS)} (default ioh)")
    add_output_argument(p, metavar="OUT", help="output folder (default DIR/ioh)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.format not in FORMATS:
        raise InputError(f"--format must be one of {', '.join(FORMATS)}, got {args.format!r}")
    from rodbench.report.ioh_export import export_ioh

    out = args.output or os.path.join(args.directories[0], "ioh")
    done = export_ioh(args.directories, out)
    left = f"; {done.n_left_out} tasks without a trace left out" if done.n_left_out else ""
    print(f"wrote {done.n_runs} runs of {len(done.algorithms)} solvers to {done.directory}"
          f"{left}")
    return 0
