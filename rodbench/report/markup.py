"""The report's text as HTML: its paragraphs, captions, notes and cells are Markdown whose only
markup is inline code between single backticks."""

from __future__ import annotations

import html
import re

_CODE = re.compile(r"`([^`]+)`")
"""Inline code: a run of characters between single backticks."""


def inline_html(text: str) -> str:
    """``text`` as HTML: escaped, with each `` `x` `` as ``<code>x</code>``."""
    return _CODE.sub(r"<code>\1</code>", html.escape(text))


def plain_text(text: str) -> str:
    """``text`` without its inline-code backticks, escaped for an HTML attribute."""
    return html.escape(_CODE.sub(r"\1", text))
