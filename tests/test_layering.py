"""The import layering of the package: the library, its plug-ins, and no cycles.

Three rules, checked on the source by reading every ``import`` statement (module-level and
inside functions alike) of ``rodbench/``, ``solvers/`` and ``problems/``:

1. A library module (``rodbench.*`` outside the plug-in packages) imports no plug-in: the
   registry finds the plug-ins at run time, so deleting one never breaks the library.
2. A plug-in (a module of ``rodbench.solvers`` or ``rodbench.problems``) imports the library
   and the private ``_`` helpers of its own folder only, so deleting one plug-in never breaks
   another.
3. No two modules import each other, directly or through others.
4. Imports go one way between the layers of docs/guide/layout.md: a sub-package (or a root
   module such as ``rodbench.defaults``) imports only units of a lower layer, so no two
   sub-packages import each other, directly or through others. The registry finds the
   plug-ins at run time, which is not an import.

Only imports named in the source count: ``import a.b.c`` and ``from a.b import c`` (``c`` a
module) are edges to ``a.b.c``; ``from a.b import name`` is an edge to ``a.b``. The package
``__init__`` that Python runs on the way to a submodule is not an edge, since every module
would then import the top-level package.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = {"rodbench": "rodbench", "solvers": "rodbench.solvers", "problems": "rodbench.problems"}
"""Source folder -> the package it installs as (``pyproject.toml``, ``package-dir``)."""
PLUGIN_PACKAGES = ("rodbench.solvers", "rodbench.problems")


def _module_name(path: Path) -> str:
    folder, *parts = path.relative_to(ROOT).with_suffix("").parts
    parts = parts[:-1] if parts[-1] == "__init__" else parts
    return ".".join([FOLDERS[folder], *parts])


def _sources() -> dict[str, Path]:
    """Module name -> file, for every module of the library and its plug-ins."""
    return {_module_name(path): path
            for folder in FOLDERS for path in sorted((ROOT / folder).rglob("*.py"))}


def _is_package(path: Path) -> bool:
    return path.name == "__init__.py"


def _imported(name: str, path: Path, modules: set[str]) -> set[str]:
    """The modules of ``modules`` that the file ``path`` of module ``name`` imports."""
    package = name if _is_package(path) else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                base = f"{anchor}.{base}" if base else anchor
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                found.add(sub if sub in modules else base)
    return {module for module in found if module in modules and module != name}


def _graph() -> dict[str, set[str]]:
    sources = _sources()
    return {name: _imported(name, path, set(sources)) for name, path in sources.items()}


GRAPH = _graph()


def _plugin_folder(module: str) -> str | None:
    """The plug-in package ``module`` belongs to (itself included), or None for the library."""
    for package in PLUGIN_PACKAGES:
        if module == package or module.startswith(f"{package}."):
            return package
    return None


def _is_private_helper(module: str) -> bool:
    return module.rpartition(".")[2].startswith("_")


def _strongly_connected(graph: dict[str, set[str]]) -> list[list[str]]:
    """Tarjan's strongly connected components of ``graph`` with more than one module."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for child in sorted(graph[node]):
            if child not in index:
                visit(child)
                low[node] = min(low[node], low[child])
            elif child in on_stack:
                low[node] = min(low[node], index[child])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                components.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return components


def _cycle_through(component: list[str]) -> list[str]:
    """One import cycle inside a strongly connected ``component``, as a closed path."""
    members = set(component)
    start = component[0]
    path, seen = [start], {start}
    while True:
        step = sorted(GRAPH[path[-1]] & members)
        nxt = next((module for module in step if module == start), None)
        if nxt is None:
            nxt = next((module for module in step if module not in seen), step[0])
        if nxt in seen:
            return [*path[path.index(nxt):], nxt]
        path.append(nxt)
        seen.add(nxt)


def test_the_scan_sees_the_package():
    assert {"rodbench", "rodbench.api.natural", "rodbench.benchmark.registry",
            "rodbench.solvers.cma_es", "rodbench.problems.random_smooth"} <= set(GRAPH)
    assert "rodbench.benchmark.problem" in GRAPH["rodbench.problems.random_smooth"]


def test_every_kind_of_import_is_an_edge(tmp_path):
    source = tmp_path / "mod.py"
    source.write_text(
        "import rodbench.solvers.cma_es\n"
        "from rodbench.problems import random_smooth\n"
        "from . import registry\n"
        "def late():\n"
        "    from rodbench.benchmark.problem import Problem\n"
        "    from rodbench import design\n"
    )
    assert _imported("rodbench.benchmark.mod", source, set(GRAPH)) == {
        "rodbench.solvers.cma_es", "rodbench.problems.random_smooth",
        "rodbench.benchmark.registry", "rodbench.benchmark.problem", "rodbench",
    }


def test_the_cycle_finder_finds_a_cycle():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert _strongly_connected(graph) == [["a", "b", "c"]]


@pytest.mark.parametrize("module", sorted(m for m in GRAPH if _plugin_folder(m) is None))
def test_the_library_imports_no_plugin(module):
    plugins = sorted(m for m in GRAPH[module] if _plugin_folder(m) is not None)
    assert not plugins, (f"library module {module} imports plug-in module(s) {plugins}; "
                         "find plug-ins through the registry, and move what the library "
                         "needs into the library")


@pytest.mark.parametrize("module", sorted(m for m in GRAPH if _plugin_folder(m) is not None))
def test_a_plugin_imports_no_other_plugin(module):
    own = _plugin_folder(module)
    foreign = sorted(m for m in GRAPH[module] if _plugin_folder(m) is not None
                     and not (_plugin_folder(m) == own and _is_private_helper(m)))
    assert not foreign, (f"plug-in module {module} imports plug-in module(s) {foreign}; a "
                         "plug-in imports the library and the private helpers of its own "
                         "folder only")


def test_no_import_cycles():
    cycles = [" -> ".join(_cycle_through(component))
              for component in _strongly_connected(GRAPH)]
    assert not cycles, "modules import each other:\n" + "\n".join(cycles)


LAYERS: dict[str, int] = {
    "rodbench.errors": 0,
    "rodbench.version": 0,
    "rodbench.defaults": 0,
    "rodbench.jsonable": 0,
    "rodbench.machine": 0,
    "rodbench.yardstick": 0,
    "rodbench.plotting": 0,
    "rodbench.validation": 1,
    "rodbench.provenance": 1,
    "rodbench.model": 2,
    "rodbench.inverse": 3,
    "rodbench.benchmark": 4,
    "rodbench.pipeline": 5,
    "rodbench.paper": 5,
    "rodbench.runner": 5,
    "rodbench.interop": 5,
    "rodbench.solvers": 6,
    "rodbench.problems": 6,
    "rodbench.report": 6,
    "rodbench.api": 7,
    "rodbench": 8,
    "rodbench.studies": 9,
    "rodbench.commands": 10,
    "rodbench.cli": 11,
    "rodbench.__main__": 12,
}
"""The layer of each unit (a sub-package, or a module at the package's root), lowest first:
the order docs/guide/layout.md draws. A unit imports only units of lower layers."""


def _unit(module: str) -> str:
    """The unit ``module`` belongs to: ``rodbench.X`` for a sub-package's module or a root
    module ``rodbench/X.py``, ``rodbench`` for the package's ``__init__``."""
    return ".".join(module.split(".")[:2])


def _unit_graph() -> dict[str, set[str]]:
    units: dict[str, set[str]] = {}
    for module, imported in GRAPH.items():
        units.setdefault(_unit(module), set()).update(
            _unit(other) for other in imported if _unit(other) != _unit(module))
    return units


UNIT_GRAPH = _unit_graph()


def test_every_unit_has_a_layer():
    assert set(UNIT_GRAPH) == set(LAYERS), (
        f"place {sorted(set(UNIT_GRAPH) - set(LAYERS))} in LAYERS and docs/guide/layout.md; "
        f"drop {sorted(set(LAYERS) - set(UNIT_GRAPH))}")


@pytest.mark.parametrize("unit", sorted(LAYERS))
def test_imports_go_down_the_layers(unit):
    upward = sorted(
        f"{module} imports {other}" for module, imported in GRAPH.items()
        if _unit(module) == unit for other in imported
        if _unit(other) != unit and LAYERS[_unit(other)] >= LAYERS[unit])
    assert not upward, f"{unit} (layer {LAYERS[unit]}) imports its own layer or above: {upward}"


def test_no_cycle_between_sub_packages():
    assert not _strongly_connected(UNIT_GRAPH)


def test_the_layer_check_sees_an_upward_import():
    graph = {"rodbench.model": {"rodbench.api"}, "rodbench.api": {"rodbench.model"}}
    assert _strongly_connected(graph) == [["rodbench.api", "rodbench.model"]]
    assert LAYERS["rodbench.api"] > LAYERS["rodbench.model"]


def test_the_layout_page_places_every_unit_and_module():
    page = (ROOT / "docs" / "guide" / "layout.md").read_text()
    def placed(unit: str) -> bool:
        name = unit.replace("rodbench.", "")
        return any(form in page for form in (f"`rodbench/{name}/`", f"`{name}/`", f"`{name}.py`"))

    missing = sorted(unit for unit in LAYERS if unit != "rodbench" and not placed(unit))
    assert not missing, f"docs/guide/layout.md does not place {missing}"
    modules = sorted(name.rpartition(".")[2] for name, path in _sources().items()
                     if not _is_package(path) and _unit(name) in LAYERS
                     and f"`{name.rpartition('.')[2]}`" not in page
                     and f"`{name.rpartition('.')[2]}.py`" not in page)
    assert not modules, f"docs/guide/layout.md does not show the modules {modules}"


def test_a_design_never_comes_back_up_into_the_api():
    """Followed call by call, ``rodbench.design`` goes down from the API into the pipeline and
    below, and no function of a lower layer calls back into ``rodbench.api``."""
    import sys

    import numpy as np

    import rodbench

    def unit(frame) -> str | None:
        name = frame.f_globals.get("__name__", "")
        return _unit(name) if name.startswith("rodbench") else None

    natural = rodbench.turning_to_xy(0.3 * np.sin(np.linspace(0.0, 3.0, 18)), theta0=0.4,
                                     dl=0.01)
    target = rodbench.forward(natural, dl_over_lgb=0.15).xy
    crossings: set[tuple[str, str]] = set()

    def profile(frame, event, arg) -> None:
        if event == "call" and frame.f_back is not None:
            callee, caller = unit(frame), unit(frame.f_back)
            if callee and caller and callee != caller:
                crossings.add((caller, callee))

    sys.setprofile(profile)
    try:
        result = rodbench.design(target, dl_over_lgb=0.15)
    finally:
        sys.setprofile(None)
    assert result.reached
    assert ("rodbench.api", "rodbench.pipeline") in crossings
    assert ("rodbench.pipeline", "rodbench.benchmark") in crossings
    upward = sorted((a, b) for a, b in crossings if b == "rodbench.api" and a != "rodbench")
    assert not upward, f"called back into the API from below: {upward}"


def test_no_class_name_is_defined_twice():
    """One name, one meaning: a class name is defined once in the package and its plug-ins."""
    where: dict[str, list[str]] = {}
    for name, path in _sources().items():
        for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
            if isinstance(node, ast.ClassDef):
                where.setdefault(node.name, []).append(name)
    twice = {cls: modules for cls, modules in where.items() if len(modules) > 1}
    assert not twice, f"class names defined more than once: {twice}"


ISSUE_NUMBER = re.compile(r"\bissues? ?#?\d+", re.IGNORECASE)


def test_no_file_cites_an_issue_number():
    """A reader of the repository cannot follow an issue number: code, tests and docs name the
    thing itself."""
    files = [path for folder in ("rodbench", "solvers", "problems", "tests", "docs", "examples")
             for path in (ROOT / folder).rglob("*") if path.suffix in (".py", ".md", ".toml")]
    files.append(ROOT / "README.md")
    cited = sorted(str(path.relative_to(ROOT)) for path in files
                   if ISSUE_NUMBER.search(path.read_text(errors="replace")))
    assert not cited, f"files citing an issue number: {cited}"


API_LINES = 1200
"""The most lines ``rodbench/api/`` may have: a user-facing layer over the pipeline, not one."""


def test_the_api_layer_stays_thin():
    lines = sum(len(path.read_text().splitlines())
                for path in (ROOT / "rodbench" / "api").glob("*.py"))
    assert lines <= API_LINES, f"rodbench/api/ has {lines} lines; move the logic below it"
