"""``rodbench paper``: regenerate the paper's figures that need no solver.

Figures go to ``results/paper`` (:data:`~rodbench.defaults.PAPER_OUT`, ignored by git) unless
``-o`` names another folder; ``-o reports/paper --full`` refreshes the committed reproduction.
Each figure prints a line on stderr with its time as it is done.
"""

from __future__ import annotations

import argparse
import sys

from rodbench.commands import SUMMARIES
from rodbench.commands._common import add_output_argument
from rodbench.defaults import PAPER_OUT
from rodbench.errors import InputError
from rodbench.paper._plot import FigureResult


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "paper",
        help=SUMMARIES["paper"],
        description="Write the paper's figures (PNG and SVG) and a README.md comparing each "
        "with the paper's figure into the output folder, with a line on stderr per figure as "
        "it is done.",
    )
    add_output_argument(p, default=PAPER_OUT, metavar="DIR", old_spelling=True,
                        help=f"output folder (default: {PAPER_OUT}, outside the tracked files; "
                        "reports/paper is the committed one)")
    p.add_argument("--figures", nargs="+", metavar="NAME",
                   help="only these figures (fig2, fig3, fig6, ...; default all); the README "
                   "keeps the sections of figures made earlier")
    p.add_argument("--full", action="store_true",
                   help="Fig. 9 with its searches that have the DER model in the loop (several "
                   "minutes more), as in the committed reports/paper")
    p.set_defaults(func=run)


def _report(result: FigureResult, seconds: float) -> None:
    print(f"{result.name}: {seconds:.1f} s, " + ", ".join(str(f) for f in result.files),
          file=sys.stderr, flush=True)


def run(args: argparse.Namespace) -> int:
    from rodbench.paper.figures import FIGURES, make_figures

    names = args.figures or list(FIGURES)
    print(f"paper: {len(names)} figure{'s' * (len(names) > 1)} into {args.output}"
          f"{'' if args.full else ' (Fig. 9 without its DER-in-the-loop searches: --full)'}",
          file=sys.stderr, flush=True)
    try:
        make_figures(args.output, args.figures, progress=_report, full=args.full)
    except OSError as exc:
        raise InputError(f"{args.output}: cannot write the report ({exc.strerror})") from None
    print(f"wrote {args.output}/README.md")
    return 0
