"""Make the tutorial's figures: run the Python blocks of ``design-a-rod.md`` in this folder.

``python docs/tutorial/make_figures.py`` writes ``hook_design.png`` and
``hook_noisy_design.png`` beside the page; every example of the page must pass.
"""

from __future__ import annotations

import doctest
import os
import re
from pathlib import Path

HERE = Path(__file__).resolve().parent
PAGE = HERE / "design-a-rod.md"


def main() -> None:
    """Run the page's ``python`` blocks as doctests, in order, in one namespace, in ``HERE``."""
    blocks = re.findall(r"```python\n(.*?)```", PAGE.read_text(), flags=re.S)
    parser, runner = doctest.DocTestParser(), doctest.DocTestRunner()
    namespace: dict = {}
    os.chdir(HERE)
    for i, block in enumerate(blocks):
        test = parser.get_doctest(block, namespace, f"{PAGE.name} block {i}", str(PAGE), 0)
        runner.run(test, clear_globs=False)
        namespace = test.globs
    failed, attempted = runner.summarize(verbose=False)
    if failed:
        raise SystemExit(f"{failed} of {attempted} examples of {PAGE.name} failed")
    print(f"{attempted} examples passed; figures in {HERE}")


if __name__ == "__main__":
    main()
