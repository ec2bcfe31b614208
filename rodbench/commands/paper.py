"""``rodbench paper``: regenerate the paper's figures that need no solver."""

from __future__ import annotations

import argparse

from rodbench.defaults import PAPER_OUT
from rodbench.errors import InputError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "paper",
        help="regenerate the paper's figures into reports/paper",
        description="Write the paper's figures (PNG and SVG) and a README.md comparing each "
        "with the paper's figure into the output folder.",
    )
    p.add_argument("--out", default=PAPER_OUT, metavar="DIR",
                   help=f"output folder (default: {PAPER_OUT})")
    p.add_argument("--figures", nargs="+", metavar="NAME",
                   help="only these figures (fig2, fig3, fig6, ...; default all); the README "
                   "keeps the sections of figures made earlier")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from rodbench.paper.figures import make_figures

    try:
        results = make_figures(args.out, args.figures)
    except OSError as exc:
        raise InputError(f"{args.out}: cannot write the report ({exc.strerror})") from None
    for result in results:
        print(f"{result.name}: " + ", ".join(str(f) for f in result.files))
    print(f"wrote {args.out}/README.md")
    return 0
