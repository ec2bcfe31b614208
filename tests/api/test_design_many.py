"""``rodbench.design_many``: many targets over worker processes, answers in input order, one
failure answered in its place while the others go on."""

from __future__ import annotations

import numpy as np
import pytest

import rodbench
from rodbench.studies.strands import dl_over_lgb, strand_target

RATIO = dl_over_lgb()


@pytest.fixture(scope="module")
def strands() -> list[np.ndarray]:
    rng = np.random.default_rng(5)
    return [strand_target(rng) for _ in range(6)]


def test_answers_come_in_input_order_and_match_one_design_each(strands):
    targets = [*strands[:3], np.zeros((4, 2)), *strands[3:]]
    answers = rodbench.design_many(targets, dl_over_lgb=RATIO, workers=2)
    assert len(answers) == len(targets)
    failure = answers[3]
    assert isinstance(failure, rodbench.DesignFailure) and not failure.reached
    assert failure.index == 3 and failure.kind == "InputError" and failure.message
    for target, answer in zip(targets[:3] + targets[4:], answers[:3] + answers[4:], strict=True):
        alone = rodbench.design(target, dl_over_lgb=RATIO)
        assert answer.reached and answer.holds_margin and answer.error < 1e-9
        assert np.array_equal(answer.natural_xy, alone.natural_xy)
        assert np.array_equal(answer.target, alone.target)
        assert np.abs(answer.target - target).max() < 1e-6 * answer.length


def test_one_worker_designs_here_with_the_same_answers(strands):
    here = rodbench.design_many(strands[:2], dl_over_lgb=RATIO, workers=1)
    there = rodbench.design_many(strands[:2], dl_over_lgb=RATIO, workers=2)
    assert all(np.array_equal(a.natural_xy, b.natural_xy) for a, b in zip(here, there,
                                                                          strict=True))
    with pytest.raises(ValueError, match="at least 1"):
        rodbench.design_many(strands[:2], dl_over_lgb=RATIO, workers=0)
