"""The README is a front page whose commands, code and links work as shown.

Its quick start holds the two commands ``.ci/run`` reads (parsed the same way), its table of
main commands names every command with options they have, its Python block runs, and its
links point at files of the repository. The manual's own code is tested in ``test_docs.py``.
"""

from __future__ import annotations

import re

import pytest
from shared_inputs import ROOT

from rodbench import cli

README = ROOT / "README.md"
FRONT_PAGE_LINES = 200
"""The most lines of a front page; the rest belongs in ``docs/``."""

pytestmark = pytest.mark.skipif(not README.is_file(), reason="needs the repository's README")


def _section(title: str) -> str:
    text = README.read_text()
    start = text.index(f"\n## {title}\n")
    end = text.find("\n## ", start + 1)
    return text[start:end if end > 0 else None]


def _quick_start() -> list[str]:
    """The quick start's commands, read as ``.ci/run`` reads them."""
    lines, in_code = [], False
    for line in _section("Quick start").splitlines()[1:]:
        if line.startswith("```"):
            in_code = not in_code
        elif in_code and line.strip() and not line.strip().startswith("#"):
            lines.append(line)
    return lines


def test_the_quick_start_holds_the_two_commands():
    install_and_run, test_command = _quick_start()
    assert install_and_run == 'pip install -e ".[test]" && python -m rodbench run'
    assert test_command == "python -m pytest"


def test_the_main_commands_are_every_command_with_options_it_has(capsys):
    rows = re.findall(r"^\| `python -m rodbench (.+?)` \|", _section("Main commands"), flags=re.M)
    named = [row.split()[0] for row in rows]
    assert sorted(named) == sorted(cli.COMMANDS)
    for row in rows:
        with pytest.raises(SystemExit) as stop:
            cli.main([row.split()[0], "--help"])
        assert stop.value.code == 0
        usage = capsys.readouterr().out
        for option in re.findall(r"(?<![\w-])--[a-z][\w-]*", row):
            assert option in usage, f"{row}: {option}"


def test_the_python_block_runs(monkeypatch, tmp_path):
    (block,) = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile(block, "README.md", "exec"), namespace)
    assert namespace["eq"].ok


def test_links_point_at_files_of_the_repository():
    targets = re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", README.read_text())
    local = [t for t in targets if not re.match(r"[a-z]+://", t)]
    assert local
    missing = [t for t in local if not (ROOT / t).exists()]
    assert not missing


def test_it_is_a_front_page():
    assert len(README.read_text().splitlines()) <= FRONT_PAGE_LINES
