"""The docstring examples run, and every public function documents itself."""

import doctest
import importlib
import inspect
import pkgutil

import pytest

import musclelab as ml

CORE_MODULES = [m.name for m in pkgutil.iter_modules(ml.__path__, "musclelab.")
                if m.name not in ("musclelab.__main__",) and not m.ispkg]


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
