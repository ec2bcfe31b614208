"""The one protocol of the studies that ``rodbench bench`` runs.

A study module defines ``STUDY``, a :class:`Study`: its name (the sub-command, and the stem of
the ``NAME.md`` and ``NAME.json`` it writes), its help, its own options and the function that
runs it. :data:`rodbench.studies.table.STUDIES` lists them; ``bench`` registers one
sub-command per row, each with ``--quick`` and ``-o/--output`` beside its own options.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Option:
    """One option of a study: ``--flag VALUE``, or a switch; its value goes to the study's
    function as the keyword :attr:`keyword` (``--repeats`` -> ``repeats``)."""

    flag: str
    help: str
    type: Callable[[str], Any] | None = None
    default: Any = None
    metavar: str | None = None
    switch: bool = False

    @property
    def keyword(self) -> str:
        """The keyword of the study's function, and the attribute of the parsed arguments."""
        return self.flag.removeprefix("--").replace("-", "_")

    def add_to(self, parser: argparse.ArgumentParser) -> None:
        """Add the option to a sub-command's parser."""
        if self.switch:
            parser.add_argument(self.flag, action="store_true", help=self.help)
        else:
            parser.add_argument(self.flag, type=self.type, default=self.default,
                                metavar=self.metavar, help=self.help)


def tables_and_files(data: dict[str, Any]) -> str:
    """What ``bench`` prints after a study: its tables, then the files it wrote."""
    return f"{data['markdown']}\n\nwrote {', '.join(data['files'])}"


@dataclass(frozen=True)
class Study:
    """A study as ``bench`` runs it.

    ``run`` is called with the options' keywords, ``quick`` (a tiny configuration that runs in
    seconds) and ``out`` (the report folder); it writes ``NAME.md`` and ``NAME.json`` there
    and returns their data, with ``markdown`` (the tables) and ``files`` (the paths written).
    ``summary`` makes the text printed from that data.
    """

    name: str
    help: str
    description: str
    run: Callable[..., dict[str, Any]]
    options: tuple[Option, ...] = ()
    summary: Callable[[dict[str, Any]], str] = tables_and_files

    def __call__(self, args: argparse.Namespace) -> int:
        """Run the study with the parsed arguments and print its summary; exit status 0."""
        keywords = {option.keyword: getattr(args, option.keyword) for option in self.options}
        print(self.summary(self.run(**keywords, quick=args.quick, out=args.output)))
        return 0
