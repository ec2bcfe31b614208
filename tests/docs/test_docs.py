"""The manual's code runs as shown: the Python and shell blocks of ``docs/*.md``.

Every page's ``python`` blocks run in a temporary folder: blocks of ``>>>`` examples as
doctests, in order, in one namespace per page; plain blocks as scripts. Two kinds are not run
here: copies of the example plug-ins (``examples/``), which the conformance tests install and
run, and the cluster page's block, which needs a SLURM cluster (it must compile). Every
``python -m rodbench`` line of a shell block must parse with the command line's own parser,
and the cheap ones (``forward``, ``design``, ``list``) run. The "Python API" page and the
command-line example give the same numbers; the API reference names every public name.
"""

from __future__ import annotations

import doctest
import importlib
import json
import re
import shlex
from importlib.resources import files
from pathlib import Path

import numpy as np
import pytest
from shared_inputs import ROOT

import rodbench
from rodbench import cli
from rodbench.commands._common import MISSED_STATUS
from rodbench.runner.store import schema_markdown

DOCS = ROOT / "docs"
PAGES = sorted(DOCS.rglob("*.md")) if DOCS.is_dir() else []
EXAMPLE_SOURCES = [p.read_text() for p in sorted((ROOT / "examples").rglob("*.py"))]
TUTORIAL = DOCS / "tutorial" / "design-a-rod.md"
COMPILE_ONLY = {"guide/clusters.md": "starts a SLURM cluster"}
"""Pages whose plain Python blocks need what a test machine has not, with the reason."""
NEEDS = {"guide/interop.md": "ioh"}
"""Pages whose examples need an optional extra (``.ci/run`` installs it); skipped without."""
CHEAP_COMMANDS = {"forward", "design", "list"}
"""Commands that a shell block's line runs in the tests (seconds each); the others parse only."""
SHIPPED = "rodbench/data/"
PLUGIN_CONTRACT = (
    "rodbench.benchmark.solver.Solver",
    "rodbench.benchmark.solver.SolveResult",
    "rodbench.benchmark.solver.run_solver",
    "rodbench.benchmark.objective",
    "rodbench.benchmark.problem.Problem",
    "rodbench.benchmark.family.ProblemFamily",
    "rodbench.benchmark.registry.Registry",
)
"""What the API reference's section on the plug-in contract shows."""
"""Shell blocks name the shipped shapes by their path in a clone; tests use the installed ones
(and their own folder for the blocks' ``/tmp/`` files)."""

pytestmark = pytest.mark.skipif(not PAGES, reason="needs the repository's docs/")


def _name(page: Path) -> str:
    return page.relative_to(DOCS).as_posix()


def _blocks(text: str, language: str) -> list[str]:
    return re.findall(rf"^```{language}\n(.*?)^```", text, flags=re.S | re.M)


def _pages_with(language: str) -> list[Path]:
    return [p for p in PAGES if _blocks(p.read_text(), language)]


def _commands(block: str) -> list[list[str]]:
    """The ``python -m rodbench`` lines of a shell block (continuations joined), as argv."""
    lines = block.replace("\\\n", " ").splitlines()
    return [shlex.split(line, comments=True)[3:] for line in lines
            if line.startswith("python -m rodbench ")]


def _local(argv: list[str], folder: Path) -> list[str]:
    """``argv`` with the shipped shapes' installed paths, and ``/tmp/`` files in ``folder``."""
    data = files("rodbench") / "data"
    return [str(data / a.removeprefix(SHIPPED)) if a.startswith(SHIPPED)
            else str(folder / a.removeprefix("/tmp/")) if a.startswith("/tmp/") else a
            for a in argv]


def run_doctests(page: Path, folder: Path) -> dict:
    """Run a page's ``>>>`` blocks as doctests in ``folder``, in one namespace; return it."""
    blocks = [b for b in _blocks(page.read_text(), "python") if ">>> " in b]
    namespace: dict = {}
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    parser = doctest.DocTestParser()
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(folder)
        for i, block in enumerate(blocks):
            test = parser.get_doctest(block, namespace, f"{_name(page)} block {i}", str(page), 0)
            runner.run(test, clear_globs=False)
            namespace = test.globs  # the next block goes on in this one's namespace
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed"
    return namespace


@pytest.fixture(scope="module")
def doctested(tmp_path_factory):
    """``doctested(page)``: the namespace and folder of the page's doctests, run once."""
    runs: dict[Path, tuple[dict, Path]] = {}

    def run(page: Path) -> tuple[dict, Path]:
        if page not in runs:
            folder = tmp_path_factory.mktemp(page.stem)
            runs[page] = run_doctests(page, folder), folder
        return runs[page]

    return run


@pytest.mark.slow
@pytest.mark.parametrize("page", _pages_with("python"), ids=_name)
def test_python_blocks_run(page, doctested, tmp_path, monkeypatch):
    if _name(page) in NEEDS:
        pytest.importorskip(NEEDS[_name(page)])
    blocks = _blocks(page.read_text(), "python")
    if any(">>> " in b for b in blocks):
        doctested(page)
    monkeypatch.chdir(tmp_path)
    for i, block in enumerate(b for b in blocks if ">>> " not in b):
        if any(block in source for source in EXAMPLE_SOURCES):
            continue  # an example plug-in, run by the conformance tests
        code = compile(block, f"{_name(page)} script {i}", "exec")
        if _name(page) not in COMPILE_ONLY:
            exec(code, {"__name__": "__docs__"})


def test_the_tutorial_writes_its_figures(doctested):
    _, folder = doctested(TUTORIAL)
    for name in ("hook_design.png", "hook_noisy_design.png"):
        assert (folder / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert (DOCS / "tutorial" / name).is_file()  # the committed figure the page shows


@pytest.mark.parametrize("page", _pages_with("sh"), ids=_name)
def test_shell_blocks_parse_and_the_cheap_ones_run(page, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    parser = cli.build_parser()
    for block in _blocks(page.read_text(), "sh"):
        for argv in (_local(a, tmp_path) for a in _commands(block)):
            parser.parse_args(argv)  # exits (fails the test) on an option that does not exist
            if argv[0] in CHEAP_COMMANDS:
                status = cli.main(argv)  # a page's example of a design that misses exits 5
                assert status == 0 or (argv[0] == "design" and status == MISSED_STATUS), (
                    " ".join(argv))
    capsys.readouterr()


def test_the_tutorial_commands_design_what_its_python_does(doctested, tmp_path, monkeypatch,
                                                           capsys):
    namespace, _ = doctested(TUTORIAL)
    monkeypatch.chdir(tmp_path)
    (block,) = _blocks(TUTORIAL.read_text(), "sh")
    forward_argv, design_argv = (_local(a, tmp_path) for a in _commands(block))
    assert cli.main(forward_argv) == 0
    np.testing.assert_allclose(rodbench.read_shape_csv(forward_argv[3]), namespace["sag"].xy,
                               rtol=0, atol=1e-15)
    assert cli.main(design_argv) == 0
    summary = json.loads(capsys.readouterr().out.splitlines()[-1])
    assert summary["solver"] == namespace["result"].to_dict()["solver"]
    np.testing.assert_allclose(rodbench.read_shape_csv(design_argv[3]),
                               namespace["result"].natural_xy, rtol=0, atol=1e-15)


@pytest.fixture(scope="module")
def python_api(doctested) -> dict:
    """The namespace of the "Python API" page's examples."""
    return doctested(DOCS / "guide" / "python-api.md")[0]


def test_the_python_api_page_runs(doctested):
    folder = doctested(DOCS / "guide" / "python-api.md")[1]
    assert (folder / "design.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (folder / "results" / "merged" / "report.md").is_file()


def test_it_gives_the_numbers_of_the_command_line(python_api, tmp_path, capsys, monkeypatch):
    """The command-line page's example (``forward`` then ``design --json`` on the shipped
    cantilever) answers what the Python API page's example answers."""
    monkeypatch.chdir(tmp_path)
    block = next(b for b in _blocks((DOCS / "guide" / "command-line.md").read_text(), "sh")
                 if "design" in b)
    forward_argv, design_argv = (_local(a, tmp_path) for a in _commands(block))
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


def test_the_api_reference_names_every_public_name():
    named = re.findall(r"^::: rodbench\.(\w+)$", (DOCS / "api.md").read_text(), flags=re.M)
    assert sorted(named) == sorted(rodbench.__all__)


def test_the_api_reference_shows_the_plugin_contract_and_every_entry_exists():
    """The solver base, its result and runner, the counted objective's module (its budget
    too), problems, families and the registry; each entry imports."""
    named = re.findall(r"^::: ([\w.]+)$", (DOCS / "api.md").read_text(), flags=re.M)
    assert set(PLUGIN_CONTRACT) <= set(named)
    for name in named:
        module, _, attribute = name.rpartition(".")
        try:
            importlib.import_module(name)
        except ModuleNotFoundError:
            assert hasattr(importlib.import_module(module), attribute), name


def test_the_results_schema_page_is_the_schema():
    assert schema_markdown() in (DOCS / "guide" / "results-schema.md").read_text()


def test_every_page_is_in_the_nav():
    nav = (ROOT / "mkdocs.yml").read_text()
    assert {_name(p) for p in PAGES} <= set(re.findall(r"([\w/-]+\.md)$", nav, flags=re.M))


def test_the_home_page_links_every_guide_page():
    linked = set(re.findall(r"\]\((guide/[\w-]+\.md)", (DOCS / "index.md").read_text()))
    assert {_name(p) for p in sorted((DOCS / "guide").glob("*.md"))} <= linked


def test_the_copy_button_copies_code_that_runs_when_pasted(tmp_path, monkeypatch):
    """The page's copy script (docs/javascripts/copy-code.js, run by Node) turns the scenes
    page's first session into its code alone, which runs as a script."""
    import shutil
    import subprocess

    script = DOCS / "javascripts" / "copy-code.js"
    config = (ROOT / "mkdocs.yml").read_text()
    assert "content.code.copy" in config and "javascripts/copy-code.js" in config
    node = shutil.which("node")
    if node is None:
        pytest.skip("needs Node.js to run the page's script")
    session = re.search(r"```python\n(>>> .*?)```", (DOCS / "guide" / "scenes.md").read_text(),
                        flags=re.S).group(1)
    copied = subprocess.run(
        [node, "-e", "process.stdout.write(require(process.argv[1]).codeOfSession("
         "require('fs').readFileSync(0, 'utf8')))", str(script)],
        input=session, capture_output=True, text=True, check=True).stdout
    assert ">>>" not in copied and "[0.424, -0.394]" not in copied
    assert copied.splitlines() == [line[4:] for line in session.splitlines()
                                   if line.startswith((">>> ", "... "))]
    monkeypatch.chdir(tmp_path)
    exec(compile(copied, "copied", "exec"), {})


def test_every_reference_to_the_physics_names_a_section_of_it():
    """Each "docs/physics.md, section N" (or "sections N-M") of the code and docs exists."""
    headings = set(re.findall(r"^##+ (\d+(?:\.\d+)?) ", (DOCS / "physics.md").read_text(),
                              flags=re.M))
    sources = [p for d in ("rodbench", "solvers", "problems", "tests", "docs")
               for p in (ROOT / d).rglob("*") if p.suffix in {".py", ".md"}]
    cited = set()
    for path in sources:
        for first, last in re.findall(r"docs/physics\.md,\s+sections?\s+(\d+(?:\.\d+)?)"
                                      r"(?:-(\d+))?", path.read_text()):
            cited |= {first, last} - {""}
    assert cited and cited <= headings
