"""The ``Examples`` sections of the package's docstrings run and give what they show.

Modules are found by walking the installed package, so this works from an editable and from a
regular install alike.
"""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import rodbench

PUBLIC_WITH_EXAMPLES = (
    "Rod", "design", "forward", "load_results", "gravito_bending_length",
    "dl_over_lgb_from_physical",
)
"""Public functions whose docstrings must carry an ``Examples`` section."""


def _modules() -> list[str]:
    names = [rodbench.__name__]
    for info in pkgutil.walk_packages(rodbench.__path__, prefix="rodbench."):
        names.append(info.name)
    return sorted(names)


def _examples(module) -> list[doctest.DocTest]:
    finder = doctest.DocTestFinder()
    return [test for test in finder.find(module) if test.examples]


MODULES_WITH_EXAMPLES = [name for name in _modules()
                         if _examples(importlib.import_module(name))]


def test_the_public_api_carries_examples():
    assert {"rodbench.api.natural", "rodbench.api.deformed", "rodbench.api.results",
            "rodbench.model.parameters"} <= set(MODULES_WITH_EXAMPLES)
    for name in PUBLIC_WITH_EXAMPLES:
        assert "Examples\n" in getattr(rodbench, name).__doc__, name


@pytest.mark.parametrize("name", MODULES_WITH_EXAMPLES)
def test_docstring_examples_run(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    module = importlib.import_module(name)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for test in _examples(module):
        runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.attempted > 0
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples in {name} failed"
