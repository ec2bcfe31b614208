"""Fixtures shared by the test modules.

Where the rest lives: the helper modules beside this file hold what tests import by name rather
than request as a fixture (their names are importable because this folder is on ``sys.path``
while the tests run):

- ``shared_inputs``: the checkout's folders, the ``design`` command's target, the ``forward``
  command's bad inputs, the small problems the solver contract is checked on;
- ``runner_helpers``: small problems for runs, the test solvers' registration, the run the
  resume test kills in a subprocess;
- ``runner_plugins``: the test solvers themselves (worker processes import this module);
- ``energy_reference``: the static energy in plain NumPy and finite differences.

Tests marked ``slow`` take seconds to minutes each; ``python -m pytest -m "not slow"`` leaves
them out for a quick run, ``python -m pytest`` runs every test.
"""

from __future__ import annotations

import re
import sys
import time
import tomllib
from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager, contextmanager
from pathlib import Path
from typing import Any

import pytest
from runner_helpers import plugin_solvers
from shared_inputs import EXAMPLES, write_design_target

from rodbench import cli
from rodbench.benchmark.registry import Registry


@pytest.fixture(scope="module")
def registered_test_solvers() -> Iterator[None]:
    """The test solvers of ``runner_plugins`` registered for the module's tests, removed after.

    A module that runs them asks for it in its ``pytestmark``
    (``pytest.mark.usefixtures("registered_test_solvers")``).
    """
    with plugin_solvers():
        yield


@pytest.fixture
def run_cli(capsys: pytest.CaptureFixture[str]) -> Callable[..., tuple[int, str, str]]:
    """``run_cli(command, *args)``: ``rodbench command args...`` in process; returns its exit
    status, stdout and stderr (the arguments are turned into strings)."""

    def run(*argv: object) -> tuple[int, str, str]:
        status = cli.main([str(a) for a in argv])
        out, err = capsys.readouterr()
        return status, out, err

    return run


@pytest.fixture
def target(tmp_path: Path) -> Path:
    """The design target of ``shared_inputs`` as a CSV file in metres, off the origin and with a
    tilted clamp."""
    return write_design_target(tmp_path / "target.csv")


class StepClock:
    """A stand-in for ``time.perf_counter`` that moves only when read or stepped.

    Every read advances it by ``tick`` seconds (none with a tick of 0), and so does every call of
    a function wrapped by :meth:`counting`; :meth:`advance` moves it by a given time. A time
    limit becomes a count of clock reads and counted steps, the same on every machine.
    """

    def __init__(self, tick: float, start: float = 1000.0) -> None:
        self.tick = tick
        self.now = start
        self.steps = 0

    def __call__(self) -> float:
        self.step()
        return self.now

    def step(self) -> None:
        """Advance by one tick."""
        self.steps += 1
        self.now += self.tick

    def advance(self, seconds: float) -> None:
        """Advance by ``seconds`` (not a step)."""
        self.now += seconds

    def counting(self, function: Callable[..., Any]) -> Callable[..., Any]:
        """``function`` advancing the clock by one tick on each call."""

        def counted(*args: Any, **kwargs: Any) -> Any:
            self.step()
            return function(*args, **kwargs)

        return counted


@pytest.fixture
def step_clock(monkeypatch: pytest.MonkeyPatch) -> Callable[[float], StepClock]:
    """``step_clock(tick)``: ``time.perf_counter`` replaced by a :class:`StepClock` for the test."""

    def install(tick: float) -> StepClock:
        clock = StepClock(tick)
        monkeypatch.setattr(time, "perf_counter", clock)
        return clock

    return install


@pytest.fixture
def install_example(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> Callable[[str, Registry], AbstractContextManager[dict[str, str]]]:
    """``with install_example(folder, registry) as entry_points:`` the example plug-in of
    ``examples/folder`` is installed, as ``pip install`` leaves it, inside the block.

    A ``*.dist-info`` folder generated from the plug-in's own ``pyproject.toml`` (its name,
    version and entry points) goes on ``sys.path`` beside the plug-in's folder, so that the
    registry finds it through ``importlib.metadata`` entry points exactly as it finds a
    pip-installed package. The registry is reloaded on entry (so it finds the plug-in) and on
    exit (so it forgets it), and the plug-in's own modules are unloaded after (the modules they
    imported stay: numba's, unloaded, would register their types twice when imported again).
    """

    @contextmanager
    def installed(folder: str, registry: Registry) -> Iterator[dict[str, str]]:
        project = tomllib.loads((EXAMPLES / folder / "pyproject.toml").read_text())["project"]
        entry_points = project["entry-points"][registry.group]
        dist_name = re.sub(r"[-_.]+", "_", project["name"])
        dist_info = tmp_path / f"{dist_name}-{project['version']}.dist-info"
        dist_info.mkdir()
        (dist_info / "METADATA").write_text(
            f"Metadata-Version: 2.1\nName: {project['name']}\nVersion: {project['version']}\n"
        )
        (dist_info / "entry_points.txt").write_text(
            f"[{registry.group}]\n" + "".join(f"{k} = {v}\n" for k, v in entry_points.items())
        )
        len(registry)
        modules = set(sys.modules)
        with monkeypatch.context() as patch:
            patch.syspath_prepend(str(EXAMPLES / folder))
            patch.syspath_prepend(str(tmp_path))
            registry.reload()
            try:
                yield entry_points
            finally:
                patch.undo()
                for name in set(sys.modules) - modules:
                    source = getattr(sys.modules[name], "__file__", None) or ""
                    if Path(source).resolve().is_relative_to(EXAMPLES / folder):
                        del sys.modules[name]
                registry.reload()

    return installed
