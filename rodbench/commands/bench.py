"""``rodbench bench``: speed (``forward``, ``solvers``, ``objective``, ``bottom-up``),
robustness (``stability``, ``branch``), measured shapes (``measured``) and design spaces
(``spaces``).

One sub-command per row of :data:`rodbench.studies.table.STUDIES`, each with the study's own
options, ``--quick`` and ``-o/--output``.
"""

from __future__ import annotations

import argparse
import functools
from pathlib import Path

from rodbench.commands import SUMMARIES
from rodbench.commands._common import add_output_argument
from rodbench.defaults import BENCH_OUT
from rodbench.errors import InputError
from rodbench.studies.study import Study
from rodbench.studies.table import STUDIES


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "bench",
        help=SUMMARIES["bench"],
        description="Benchmarks of the forward models. Each writes NAME.md and NAME.json "
        "under -o/--output and prints the tables.",
    )
    benches = p.add_subparsers(dest="benchmark", metavar="BENCHMARK", parser_class=type(p))
    benches.required = True
    for study in STUDIES:
        _register_study(benches, study)


def _register_study(benches: argparse._SubParsersAction, study: Study) -> None:
    """A study's sub-command: its options, ``--quick`` and ``-o/--output``."""
    parser = benches.add_parser(study.name, help=study.help, description=study.description)
    for option in study.options:
        option.add_to(parser)
    parser.add_argument("--quick", action="store_true",
                        help="a tiny configuration that runs in seconds (a smoke test, not "
                        "numbers)")
    add_output_argument(parser, default=BENCH_OUT, metavar="DIR", old_spelling=True,
                        help=f"report folder (default {BENCH_OUT})")
    parser.set_defaults(func=functools.partial(_run, study))


def _run(study: Study, args: argparse.Namespace) -> int:
    """Make the report folder (a folder that cannot be made is one sentence), run the study."""
    try:
        Path(args.output).mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"-o {args.output}: cannot write to it ({exc.strerror})") from None
    return study(args)
