"""The docstring examples run, and every public function documents itself."""

import dataclasses
import doctest
import importlib
import inspect
import pkgutil
import re
from pathlib import Path

import numpy as np
import pytest

import musclelab as ml

CORE_MODULES = [m.name for m in pkgutil.iter_modules(ml.__path__, "musclelab.")
                if m.name not in ("musclelab.__main__",) and not m.ispkg]
# the joint's modules too (a subpackage of the solver, no widgets)
CORE_MODULES += [m.name for m in pkgutil.iter_modules(ml.joint.__path__, "musclelab.joint.")]


@pytest.mark.parametrize("name", ["musclelab", *CORE_MODULES])
def test_doctests(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert result.failed == 0


@pytest.mark.parametrize("name", ml.__all__)
def test_public_names_have_docstrings(name):
    obj = getattr(ml, name)
    if inspect.isfunction(obj) or inspect.isclass(obj):
        assert inspect.getdoc(obj), name


def test_model_does_not_import_widgets():
    """The model never imports ipywidgets (style.md): only musclelab.ui does."""
    import subprocess
    import sys

    code = ("import sys, musclelab, musclelab.cli; "
            "print(any(m.split('.')[0] in ('ipywidgets', 'bqplot', 'voila') for m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


REPO = Path(__file__).resolve().parents[1]
MODEL_MD = REPO / "docs" / "model.md"
#: "model.md §5", "model.md §3–§6": a reference into docs/model.md from code, tests, notebooks.
SECTION_REFERENCE = re.compile(r"model\.md`*\s*§(\d+)(?:\s*[–-]\s*§?(\d+))?")


def _cited_sections() -> dict[int, set[str]]:
    cited: dict[int, set[str]] = {}
    paths = [REPO / "README.md"]
    for folder in ("musclelab", "tests", "notebooks", "benchmarks"):
        paths += [p for p in (REPO / folder).rglob("*") if p.suffix in (".py", ".ipynb", ".md")]
    for path in paths:
        for match in SECTION_REFERENCE.finditer(path.read_text(encoding="utf-8")):
            first, last = int(match[1]), int(match[2] or match[1])
            for number in range(first, last + 1):
                cited.setdefault(number, set()).add(str(path.relative_to(REPO)))
    return cited


def test_every_cited_model_section_is_in_docs_model_md():
    """The code's "model.md §N" mean docs/model.md's section N: each one cited is there."""
    sections = {int(n) for n in re.findall(r"^## (\d+)\. ", MODEL_MD.read_text(), flags=re.M)}
    cited = _cited_sections()
    assert len(cited) >= 5, cited  # the search itself works: the code cites many sections
    missing = {n: sorted(where) for n, where in cited.items() if n not in sections}
    assert not missing, f"sections cited but not in docs/model.md: {missing}"


def test_model_md_glossary_has_every_parameter_and_result_array(p):
    text = MODEL_MD.read_text()
    glossary = text[text.index("## Glossary"):]
    names = set(re.findall(r"^\| `(\w+)`", glossary, flags=re.M))
    res = ml.simulate(ml.Isometric(0.423, 0.048, 1.0), p, duration=0.1, samples=11)
    arrays = [f.name for f in dataclasses.fields(res)
              if isinstance(getattr(res, f.name), np.ndarray)]
    assert len(arrays) >= 12, arrays
    missing = [n for n in (*ml.parameters.PARAMETER_NAMES, *arrays) if n not in names]
    assert not missing, f"docs/model.md's glossary lacks {missing}"
