"""What a row says about the code and the machine that ran it: the commit and the yardstick."""

from __future__ import annotations

import subprocess

import pytest

from rodbench import yardstick
from rodbench.provenance import provenance
from rodbench.version import __version__


def test_the_yardstick_is_the_same_computation_in_every_release():
    # The value pins the workload: an edit of it (which would make old and new yardsticks
    # measure different things) changes the number.
    assert yardstick.workload() == pytest.approx(388263.56726704224, rel=1e-9)


def test_the_yardstick_is_a_median_of_positive_times(monkeypatch):
    times = iter([0.0, 1.0, 0.0, 4.0, 0.0, 2.0, 0.0, 3.0])
    monkeypatch.setattr(yardstick.time, "perf_counter", lambda: next(times))
    monkeypatch.setattr(yardstick, "workload", lambda: 0.0)
    assert yardstick.measure(repeats=4) == pytest.approx(2.5)


def test_the_commit_outside_a_checkout_is_the_version(tmp_path):
    (tmp_path / "rodbench").mkdir()
    assert provenance(tmp_path) == (f"v{__version__}", None)


def test_a_checkout_gives_its_commit_and_whether_it_changed(tmp_path):
    def git(*args: str) -> str:
        return subprocess.run(["git", "-C", str(tmp_path), *args], check=True,
                              capture_output=True, text=True).stdout.strip()

    git("init", "-q")
    (tmp_path / "a.txt").write_text("one")
    git("add", "a.txt")
    git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "one")
    clean = provenance(tmp_path)
    assert clean == (git("rev-parse", "HEAD"), False)
    (tmp_path / "a.txt").write_text("two")
    provenance.cache_clear()
    assert provenance(tmp_path) == (clean.commit, True)
    (tmp_path / "sub").mkdir()
    assert provenance(tmp_path / "sub").commit == f"v{__version__}"


def test_the_version_has_one_source(capsys):
    import tomllib
    from pathlib import Path

    from rodbench import cli

    root = Path(__file__).parents[2]
    project = tomllib.loads((root / "pyproject.toml").read_text())
    assert "version" not in project["project"] and "version" in project["project"]["dynamic"]
    assert project["tool"]["setuptools"]["dynamic"]["version"] == {
        "attr": "rodbench.version.__version__"}
    with pytest.raises(SystemExit):
        cli.main(["--version"])
    assert capsys.readouterr().out.strip() == f"rodbench {__version__}"
    assert f"## {__version__}" in (root / "CHANGELOG.md").read_text()
