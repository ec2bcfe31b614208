"""The suites' descriptions are true: the families a suite says it leaves out are those of the
registry it has no instance of, and the counts the docs give are the registry's."""

from __future__ import annotations

import re

import pytest
from shared_inputs import ROOT

from rodbench.benchmark.family import family_registry
from rodbench.benchmark.suites import BUILTIN_FAMILIES, IN_NO_SUITE, SMOKE_LEAVES_OUT, SUITES

LEAVES_OUT = re.compile(r"; it leaves out (?P<names>[^;]+)$")
"""How a description names the shipped families its suite has no instance of."""
WORDS = ("zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten")


def _families(name: str) -> set[str]:
    return {family for family, _, _ in SUITES[name].members}


def _left_out(description: str) -> set[str] | None:
    match = LEAVES_OUT.search(description)
    if match is None:
        return None
    return set(re.split(r", | and ", match["names"]))


@pytest.mark.parametrize("name", sorted(SUITES))
def test_a_suite_that_says_what_it_leaves_out_names_every_family_it_leaves_out(name):
    left_out = _left_out(SUITES[name].description)
    if name in ("smoke", "full"):
        assert left_out is not None, f"{name}: its description names no family it leaves out"
    if left_out is not None:
        assert left_out == set(family_registry) - _families(name)


def test_smoke_full_and_the_families_in_no_suite_are_what_the_registry_says():
    registered = set(family_registry)
    smoke = _families("smoke")
    assert set(SMOKE_LEAVES_OUT) == registered - smoke
    assert f"instances of {WORDS[len(smoke)]} families" in SUITES["smoke"].description
    assert set(IN_NO_SUITE) == registered - set().union(*map(_families, SUITES))
    assert set(BUILTIN_FAMILIES) == _families("full") == registered - set(IN_NO_SUITE)


@pytest.mark.parametrize("page", ["README.md", "docs/getting-started.md"])
def test_the_quick_start_counts_the_families_of_smoke(page):
    text = " ".join((ROOT / page).read_text().split())
    smoke = SUITES["smoke"]
    assert (f"the `smoke` suite ({len(smoke.members)} instances, of {len(_families('smoke'))} of "
            f"the {len(family_registry)} families;") in text
