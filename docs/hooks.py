"""MkDocs hook: make the docstrings' cross-references read well in the API reference.

The docstrings cross-reference in Sphinx style (``:func:`design```, ``:class:`~rodbench.Rod```),
which mkdocstrings leaves as text: the role is dropped and, as Sphinx does for a leading ``~``,
only the last part of a dotted name kept. Their references to the physics,
"docs/physics.md, section N", become links to that section of the Physics page.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

ROLE = re.compile(r":(?:func|class|meth|mod|data|attr|exc|obj):(<code>)")
SHORT = re.compile(r"<code>~(?:[\w]+\.)*([\w]+)</code>")
PHYSICS_REF = re.compile(r"docs/physics\.md, section (\d+(?:\.\d+)?)")
PHYSICS = Path(__file__).with_name("physics.md")


@cache
def section_anchors() -> dict[str, str]:
    """Section number -> anchor of the Physics page's numbered headings (MkDocs' slugs)."""
    anchors = {}
    for number, title in re.findall(r"^##+ (\d+(?:\.\d+)?) (.+)$", PHYSICS.read_text(), re.M):
        slug = re.sub(r"[^\w\s-]", "", f"{number} {title}".lower())
        anchors[number] = re.sub(r"[\s]+", "-", slug.strip())
    return anchors


def _physics_link(match: re.Match, root: str) -> str:
    anchor = section_anchors().get(match.group(1))
    if anchor is None:
        return match.group(0)
    return f'<a href="{root}physics/#{anchor}">{match.group(0)}</a>'


def on_page_content(html: str, page, **kwargs: object) -> str:
    """The page's HTML with the roles dropped and the physics references linked."""
    html = SHORT.sub(r"<code>\1</code>", ROLE.sub(r"\1", html))
    if page.file.src_uri == "physics.md":
        return html
    root = "../" * page.url.count("/")
    return PHYSICS_REF.sub(lambda m: _physics_link(m, root), html)
