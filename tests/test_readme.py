"""The README's "Python API" section runs as shown, and gives the numbers of the command line.

Its code blocks run as doctests in a temporary folder; the command-line example above it
(``forward`` then ``design --json`` on the shipped ``rodbench/data/cantilever_natural.csv``)
runs there too, and both must agree.
"""

from __future__ import annotations

import doctest
import json
import re
import shlex
from importlib.resources import files
from pathlib import Path

import numpy as np
import pytest

import rodbench
from rodbench import cli

README = Path(__file__).resolve().parents[1] / "README.md"

pytestmark = pytest.mark.skipif(not README.is_file(), reason="needs the repository's README")


def _section(title: str) -> str:
    text = README.read_text()
    start = text.index(f"\n## {title}\n")
    end = text.find("\n## ", start + 1)
    return text[start:end if end > 0 else None]


def _blocks(section: str, language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", section, flags=re.S)


def _cli_example() -> list[list[str]]:
    """The commands of the command-line section's example, one argv each."""
    block = next(b for b in _blocks(_section("Command line"), "sh") if "design" in b)
    commands = block.replace("\\\n", " ").strip().splitlines()
    shipped = str(files("rodbench") / "data" / "cantilever_natural.csv")
    return [[shipped if a == "rodbench/data/cantilever_natural.csv" else a
             for a in shlex.split(c)[3:]] for c in commands]


@pytest.fixture(scope="module")
def python_api(tmp_path_factory) -> dict:
    """Run the section's blocks as doctests, in order, in one namespace; return it."""
    folder = tmp_path_factory.mktemp("readme")
    blocks = _blocks(_section("Python API"), "python")
    assert len(blocks) >= 2 and all(">>> " in b for b in blocks)
    namespace: dict = {}
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    parser = doctest.DocTestParser()
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(folder)
        for i, block in enumerate(blocks):
            test = parser.get_doctest(block, namespace, f"README block {i}", str(README), 0)
            runner.run(test, clear_globs=False)
            namespace = test.globs  # the next block goes on in this one's namespace
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} of {result.attempted} README examples failed"
    namespace["folder"] = folder
    return namespace


def test_the_python_api_section_runs(python_api):
    folder = python_api["folder"]
    assert (folder / "design.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (folder / "results" / "merged" / "report.md").is_file()


def test_it_gives_the_numbers_of_the_command_line(python_api, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    forward_argv, design_argv = _cli_example()
    assert forward_argv[0] == "forward" and design_argv[0] == "design"
    assert cli.main(forward_argv) == 0
    sag = python_api["sag"]
    np.testing.assert_allclose(rodbench.read_shape_csv(forward_argv[3]), sag.xy,
                               rtol=0, atol=1e-15)
    capsys.readouterr()
    assert cli.main(design_argv) == 0
    summary = json.loads(capsys.readouterr().out)
    expected = python_api["result"].to_dict()
    for key in ("wall_time_s",):
        summary.pop(key), expected.pop(key)
    assert summary.keys() == expected.keys()
    for key, value in expected.items():
        assert summary[key] == (pytest.approx(value, rel=0, abs=1e-15)
                                if isinstance(value, float) else value), key
    natural = rodbench.read_shape_csv(design_argv[3])
    np.testing.assert_allclose(natural, python_api["result"].natural_xy, rtol=0, atol=1e-15)
