"""The report as a document: sections of paragraphs, tables and figures, written as a
self-contained ``index.html`` and a ``report.md`` that link to the files beside them."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from rodbench.report.markup import inline_html, plain_text
from rodbench.report.tables import Table

FIGURES_DIR = "figures"
TABLES_DIR = "tables"
_STYLE = """
body { font-family: system-ui, sans-serif; max-width: 1200px; margin: 2em auto; padding: 0 1em;
       color: #222; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: right; }
th:first-child, td:first-child { text-align: left; }
thead { background: #f2f2f2; }
figure { margin: 1em 0; }
figure img { max-width: 100%; }
figcaption, .note { font-size: 0.85em; color: #555; }
code { font-family: ui-monospace, monospace; font-size: 0.92em; background: #f4f4f4;
       padding: 0 0.2em; }
"""


def slug(text: str) -> str:
    """File- and anchor-safe form of a name."""
    return re.sub(r"[^A-Za-z0-9._-]+", "-", text).strip("-").lower() or "x"


@dataclass(frozen=True)
class FigureRef:
    """A figure saved as ``figures/NAME.png`` and ``figures/NAME.svg``."""

    name: str
    caption: str

    @property
    def png(self) -> str:
        return f"{FIGURES_DIR}/{self.name}.png"

    @property
    def svg(self) -> str:
        return f"{FIGURES_DIR}/{self.name}.svg"


@dataclass(frozen=True)
class Link:
    """A paragraph that ends in a link to a file of the report (``href`` relative to it)."""

    text: str
    href: str
    label: str


Block = str | Table | FigureRef | Link
"""A paragraph, a table, a figure or a paragraph with a link."""


@dataclass
class Section:
    """A titled part of the report; its anchor is the slug of its title."""

    title: str
    blocks: list[Block] = field(default_factory=list)

    @property
    def anchor(self) -> str:
        return slug(self.title)


def _table_csv(table: Table) -> str:
    return f"{TABLES_DIR}/{table.name}.csv"


def _html_block(block: Block) -> str:
    if isinstance(block, Table):
        note = f"{inline_html(block.note)} " if block.note else ""
        return (f"<h3>{inline_html(block.title)}</h3>\n{block.html()}\n"
                f'<p class="note">{note}<a href="{_table_csv(block)}">CSV</a></p>')
    if isinstance(block, FigureRef):
        return (f'<figure><a href="{block.svg}"><img src="{block.png}" '
                f'alt="{plain_text(block.caption)}"></a>'
                f'<figcaption>{inline_html(block.caption)} (<a href="{block.png}">PNG</a>, '
                f'<a href="{block.svg}">SVG</a>)</figcaption></figure>')
    if isinstance(block, Link):
        return (f'<p>{inline_html(block.text)} <a href="{block.href}">'
                f"{inline_html(block.label)}</a>.</p>")
    return f"<p>{inline_html(block)}</p>"


def _markdown_block(block: Block) -> str:
    if isinstance(block, Table):
        note = f"{block.note} " if block.note else ""
        return (f"### {block.title}\n\n{block.markdown()}\n\n"
                f"{note}[CSV]({_table_csv(block)})")
    if isinstance(block, FigureRef):
        return f"![{block.caption}]({block.png})\n\n{block.caption} ([SVG]({block.svg}))"
    if isinstance(block, Link):
        return f"{block.text} [{block.label}]({block.href})."
    return block


def write_html(path: Path, title: str, sections: list[Section]) -> None:
    """A single HTML page with a table of contents; images and CSVs by relative links."""
    toc = "\n".join(f'<li><a href="#{s.anchor}">{inline_html(s.title)}</a></li>'
                    for s in sections)
    body = "\n".join(
        f'<h2 id="{s.anchor}">{inline_html(s.title)}</h2>\n'
        + "\n".join(_html_block(b) for b in s.blocks)
        for s in sections
    )
    path.write_text(
        f'<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{plain_text(title)}</title>\n<style>{_STYLE}</style>\n</head>\n<body>\n"
        f"<h1>{inline_html(title)}</h1>\n<ul>\n{toc}\n</ul>\n{body}\n</body>\n</html>\n"
    )


def write_markdown(path: Path, title: str, sections: list[Section]) -> None:
    """The same report as Markdown."""
    parts = [f"# {title}"]
    for s in sections:
        parts.append(f"## {s.title}")
        parts.extend(_markdown_block(b) for b in s.blocks)
    path.write_text("\n\n".join(parts) + "\n")


def write_tables(directory: Path, sections: list[Section]) -> None:
    """Every table of the report as ``tables/NAME.csv``."""
    for s in sections:
        for block in s.blocks:
            if isinstance(block, Table):
                block.write_csv(directory / _table_csv(block))
