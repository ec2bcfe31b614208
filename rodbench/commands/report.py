"""``rodbench report``: the HTML and Markdown report of a run folder."""

from __future__ import annotations

import argparse

from rodbench.report import build_report


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "report",
        help="write the report of a run folder",
        description="Read DIR/results.jsonl and write OUT/index.html (opens from disk) and "
        "OUT/report.md, with figures as PNG and SVG and tables as CSV beside them: error and "
        "time tables per suite and family, speed against error, ECDFs, anytime traces, "
        "stability and galleries.",
    )
    p.add_argument("directory", metavar="DIR", help="run folder written by `rodbench run`")
    p.add_argument("-o", "--output", metavar="OUT", help="report folder (default DIR/report)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    index = build_report(args.directory, args.output)
    print(f"wrote {index} and {index.with_name('report.md')}")
    return 0
