"""docs/api.md against the package, both ways: every public name (and every public attribute of
the objects the API returns) is written there, and every name written there exists."""

from __future__ import annotations

import dataclasses
import inspect
import re
from pathlib import Path

import pytest

import musclelab as ml

API_MD = Path(__file__).resolve().parents[1] / "docs" / "api.md"
TEXT = API_MD.read_text(encoding="utf-8")
CODE = "\n".join(re.findall(r"```python\n(.*?)```", TEXT, flags=re.S))


def _written(prefix: str) -> set[str]:
    """The names written as ``prefix.name`` in the page (code and text)."""
    return set(re.findall(rf"(?<![\w.]){re.escape(prefix)}\.(\w+)", TEXT))


@pytest.mark.parametrize("module,prefix", [(ml, "ml"), (ml.io, "ml.io")])
def test_every_public_name_is_written_in_api_md(module, prefix):
    missing = sorted(set(module.__all__) - _written(prefix))
    assert not missing, f"docs/api.md does not mention {prefix}.{missing}"


def test_every_name_written_in_api_md_exists():
    for prefix, module in (("ml", ml), ("ml.io", ml.io), ("ml.ui", None)):
        for name in _written(prefix):
            if prefix == "ml" and name in ("io", "ui"):
                continue
            if module is None:
                import musclelab.ui as module_ui

                assert name in module_ui.__all__, f"{prefix}.{name}"
            else:
                assert hasattr(module, name), f"{prefix}.{name} is in docs/api.md, not in musclelab"


@pytest.fixture(scope="module")
def objects():
    """The objects the page's variables stand for."""
    p = ml.soleus()
    experiment = ml.Isometric(0.423, 0.048, 1.0)
    res = ml.simulate(experiment, p, duration=0.3, samples=31)
    c = ml.compare(experiment, p, duration=0.3, samples=31)
    return {"res": res, "e": ml.equilibria(ml.Isotonic(1300.0, 0.025), p)[0], "c": c,
            "s": c.summary, "r": ml.rigid_tendon_analysis(res), "a": ml.energy_audit(res),
            "p": p, "d": ml.EXPERIMENTS["isometric"], "q": ml.required_activation(res),
            "fv": ml.force_velocity(p, 0.4349, 0.04, 0.3, loads=[0.0, 849.0]), **_joint()}


def _joint():
    j = ml.Ankle()
    jr = ml.simulate_joint(j, 0.3, 0.1, duration=0.2)
    return {"j": j, "jr": jr, "po": ml.static_postures(j, 0.3, 0.1)[0],
            "tc": ml.torque_curves(j, 0.3, 0.1), "hl": ml.holding_activations(j, 0.2),
            "mv": ml.movement_activation(j, jr.t, jr.angle, 0.1)}


#: Whose public attributes must all be on the page (the others: what is written must exist).
BOTH_WAYS = ("res", "e", "c", "s", "r", "a", "q", "fv", "j", "jr", "po", "tc", "hl", "mv")


def _public_attributes(obj) -> set[str]:
    names = {f.name for f in dataclasses.fields(obj)} if dataclasses.is_dataclass(obj) else set()
    for name, member in inspect.getmembers(type(obj)):
        public = not name.startswith("_")
        if public and (isinstance(member, property) or inspect.isfunction(member)):
            names.add(name)
    return names


@pytest.mark.parametrize("var", ["res", "e", "c", "s", "r", "a", "p", "d", "q", "fv", "j", "jr",
                                 "po", "tc", "hl", "mv"])
def test_the_attributes_written_exist_and_all_are_written(objects, var):
    obj = objects[var]
    written = set(re.findall(rf"(?<![\w.]){var}\.(\w+)", CODE))
    assert written, f"no {var}.attribute in docs/api.md"
    unknown = sorted(n for n in written if not hasattr(obj, n))
    assert not unknown, f"docs/api.md writes {var}.{unknown}, which {type(obj).__name__} lacks"
    if var in BOTH_WAYS:
        missing = sorted(_public_attributes(obj) - written)
        assert not missing, f"docs/api.md does not write {var}.{missing} ({type(obj).__name__})"
