"""The studies that ``rodbench bench`` runs, one row each, in the order ``--help`` lists them.

Adding a study is a module that defines its ``STUDY`` (:class:`~rodbench.studies.study.Study`)
and a row here.
"""

from __future__ import annotations

from rodbench.studies import (
    bottom_up,
    branch,
    convergence,
    designable,
    forward,
    measured,
    objective,
    peer_designs,
    solvers,
    spaces,
    stability,
    strands,
)
from rodbench.studies.study import Study

STUDIES: tuple[Study, ...] = (
    forward.STUDY,
    stability.STUDY,
    solvers.STUDY,
    branch.STUDY,
    objective.STUDY,
    measured.STUDY,
    designable.STUDY,
    spaces.STUDY,
    bottom_up.STUDY,
    convergence.STUDY,
    peer_designs.STUDY,
    strands.STUDY,
)
"""Every study of ``rodbench bench``; each row's ``name`` is its sub-command."""
