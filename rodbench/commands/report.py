"""``rodbench report``: the HTML and Markdown report of a run folder, or of several merged.

A thin wrapper of :func:`rodbench.write_report`; ``--time-unit yardstick`` gives its times in
multiples of each row's yardstick (:mod:`rodbench.report.units`).
"""

from __future__ import annotations

import argparse

from rodbench.api.results import write_report
from rodbench.commands import SUMMARIES
from rodbench.commands._common import add_output_argument


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "report",
        help=SUMMARIES["report"],
        description="Read DIR/results.jsonl and write OUT/index.html (opens from disk) and "
        "OUT/report.md, with figures as PNG and SVG and tables as CSV beside them, and "
        "OUT/interactive/index.html: leaderboards per kind of target with bootstrap "
        "intervals and a ranking across families, error and time tables per suite and "
        "family, fixed-target (ERT) and fixed-budget tables, speed against error, ECDFs, "
        "anytime traces, stability and galleries. Several run folders are merged into one "
        "report when every suite they ran has the same version in all of them.",
    )
    p.add_argument("directories", nargs="+", metavar="DIR",
                   help="run folder written by `rodbench run`")
    p.add_argument("--time-unit", choices=("s", "yardstick"), default="s",
                   help="times in seconds (default) or in yardsticks: multiples of the "
                   "machine's speed each row recorded, so that runs on two machines compare")
    add_output_argument(p, metavar="OUT",
                        help="report folder (default DIR/report; required for several folders)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from rodbench.report.units import using

    with using(args.time_unit):
        index = write_report(args.directories, args.output)
    print(f"wrote {index} and {index.with_name('report.md')}")
    return 0
