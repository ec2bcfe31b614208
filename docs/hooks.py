"""MkDocs hook: render the Sphinx roles of rodbench's docstrings as plain code.

The docstrings cross-reference in Sphinx style (``:func:`design```, ``:class:`~rodbench.Rod```),
which mkdocstrings leaves as text. This hook drops the role and, as Sphinx does for a leading
``~``, keeps only the last part of a dotted name.
"""

from __future__ import annotations

import re

ROLE = re.compile(r":(?:func|class|meth|mod|data|attr|exc|obj):(<code>)")
SHORT = re.compile(r"<code>~(?:[\w]+\.)*([\w]+)</code>")


def on_page_content(html: str, **kwargs: object) -> str:
    """The page's HTML with every ``:role:`` before inline code removed, ``~a.b.c`` -> ``c``."""
    return SHORT.sub(r"<code>\1</code>", ROLE.sub(r"\1", html))
