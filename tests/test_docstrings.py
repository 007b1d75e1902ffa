"""Every public name has a numpydoc docstring with its Parameters and Returns, as numpydoc's
own validation (``numpydoc.validate``) reads it.

The public names are those of the modules in MODULES' ``__all__`` that are functions or
classes. The checks kept are those that say whether the docstring documents the call
(numpydoc's codes: no docstring, no or a bad summary, a parameter missing or unknown or without
a type or description, no Returns or a Returns without a description); the style checks (a See
Also section, examples everywhere, the summary's mood and length) are left to review.
"""

from __future__ import annotations

import importlib
import inspect

import pytest

numpydoc_validate = pytest.importorskip("numpydoc.validate")

#: numpydoc.validate's error codes this project holds every public name to.
REQUIRED = {
    "GL08": "no docstring",
    "SS01": "no summary",
    "SS02": "summary not starting with a capital letter",
    "SS03": "summary not ending with a period",
    "PR01": "parameters not documented",
    "PR02": "unknown parameters documented",
    "PR03": "parameters in the wrong order",
    "PR04": "a parameter without a type",
    "PR07": "a parameter without a description",
    "RT01": "no Returns section",
    "RT03": "a return value without a description",
}
MODULES = ("musclelab", "musclelab.io", "musclelab.ui")


def public_names():
    names = []
    for module_name in MODULES:
        module = importlib.import_module(module_name)
        for name in module.__all__:
            obj = getattr(module, name)
            if inspect.isfunction(obj) or inspect.isclass(obj):
                names.append(f"{module_name}.{name}")
    return names


def test_the_public_names_are_found():
    names = public_names()
    assert "musclelab.simulate" in names and "musclelab.Result" in names and len(names) > 30


def _is_protocol(name: str) -> bool:
    """A typing.Protocol: a description of members, with no constructor to document."""
    module, _, attribute = name.rpartition(".")
    obj = getattr(importlib.import_module(module), attribute)
    return inspect.isclass(obj) and getattr(obj, "_is_protocol", False)


@pytest.mark.parametrize("name", public_names())
def test_public_name_has_a_numpydoc_docstring(name):
    result = numpydoc_validate.validate(name)
    skip = {"PR01"} if _is_protocol(name) else set()
    errors = [f"{code} ({REQUIRED[code]}): {message}" for code, message in result["errors"]
              if code in REQUIRED and code not in skip]
    assert not errors, f"{name}:\n" + "\n".join(errors)
