"""``design_many``: :func:`rodbench.design` of many targets over the machine's cores."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from rodbench.api.natural import design
from rodbench.pipeline.many import design_in_order


def design_many(targets: Sequence[Any], *, workers: int | None = None,
                **kwargs: Any) -> list[Any]:
    """:func:`design` of every target with the same ``kwargs``, over ``workers`` processes
    (default: every core), the answers in input order; a target whose design raises is
    answered by a :class:`~rodbench.pipeline.many.DesignFailure` and the others go on
    (:func:`rodbench.pipeline.many.design_in_order`)."""
    return design_in_order(design, targets, workers, **kwargs)
