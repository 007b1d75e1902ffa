"""Every notebook in notebooks/ runs from top to bottom and is committed without outputs."""

from __future__ import annotations

import pathlib
import re

import nbformat
import pytest
from notebook_run import run_notebook

NOTEBOOKS = sorted((pathlib.Path(__file__).parent.parent / "notebooks").glob("*.ipynb"))
TUTORIALS = ("01-isometric.ipynb", "02-isotonic.ipynb", "03-generic.ipynb",
             "04-rigid-vs-elastic.ipynb", "05-quick-release.ipynb", "06-ankle.ipynb")


def test_the_notebooks_are_there():
    names = {nb.name for nb in NOTEBOOKS}
    assert {"app.ipynb", *TUTORIALS} <= names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_committed_without_outputs(path):
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [], f"{path.name}: a code cell has outputs"
            assert cell.execution_count is None, f"{path.name}: a code cell has a count"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_executes(path):
    run = run_notebook(path)
    assert run.errors == [], f"{path.name}: {run.errors}"
    assert run.stderr == [], f"{path.name} wrote to stderr: {run.stderr}"
    assert run.widgets, f"{path.name} displays no widget"


def test_app_notebook_is_the_app_and_a_title():
    nb = nbformat.read(next(p for p in NOTEBOOKS if p.name == "app.ipynb"), as_version=4)
    kinds = [c.cell_type for c in nb.cells]
    assert kinds == ["markdown", "code"]
    assert nb.cells[0].source.startswith("# ")
    code = nb.cells[1].source
    assert "App()" in code
    # the heap is frozen where the process is prepared, once the app is built
    assert code.index("App()") < code.index("gc.freeze()")


@pytest.mark.parametrize("name", TUTORIALS)
def test_tutorials_explain_with_equations_and_hold_no_physics(name):
    nb = nbformat.read(next(p for p in NOTEBOOKS if p.name == name), as_version=4)
    markdown = "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")
    code = "\n".join(c.source for c in nb.cells if c.cell_type == "code")
    assert "$$" in markdown and "\\frac" in markdown  # display equations
    assert "## Questions" in markdown
    assert re.search(r"mui\.(Isometric|Isotonic|Generic|QuickRelease|Comparison|Ankle)Lab\(\)",
                     code)
    for physics in ("simulate", "equilibria", "numpy", "scipy", "curves", "def "):
        assert physics not in code, f"{name}: notebook code should only show the lab"
