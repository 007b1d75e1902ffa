"""Accuracy against an independent tight-tolerance solve, and meaning against the thesis's code."""

import csv
from collections import defaultdict
from pathlib import Path

import independent as ind
import numpy as np
import pytest

import musclelab as ml

#: The issue's accuracy claim: every muscle length within 2e-6 m of an rtol = 1e-11 solve.
ACCURACY = 2e-6
#: The thesis's code ran ode15s at default tolerances; tests/data/README.md reports it off by up
#: to ~6e-4 m in fast transients against a tight solve. A wrong sign or initial condition
#: would differ by millimetres, so 1e-3 m separates "same meaning" from "different model".
SEED_CODE_TOLERANCE = 1e-3
#: Runs of the thesis's own code (where they come from: tests/data/README.md).
SEED_CSV = Path(__file__).resolve().parent / "data" / "seed-code-runs.csv"

CASES = [
    ("isometric", 0.423, 0.048, 1.0), ("isometric", 0.423, 0.035, 1.0),
    ("isometric", 0.423, 0.054, 1.0), ("isometric", 0.407, 0.052, 1.0),
    ("isometric", 0.434875, 0.03, 1.0), ("isometric", 0.434875, 0.054, 1.0),
    ("isometric", 0.4349, 0.06, 1.0), ("isometric", 0.423, 0.035, 0.0),
    ("isometric", 0.45, 0.05, 0.3), ("isotonic", 1300.0, 0.025, 1.0),
    ("isotonic", 1300.0, 0.046, 1.0), ("isotonic", 1300.0, 0.05, 1.0),
    ("isotonic", 0.0, 0.05, 1.0), ("isotonic", 2500.0, 0.045, 0.5),
]


@pytest.mark.parametrize("kind,value,lm0,phi", CASES)
def test_matches_tight_solve(p, kind, value, lm0, phi):
    exp = (ml.Isometric(value, lm0, phi) if kind == "isometric"
           else ml.Isotonic(value, lm0, phi))
    res = ml.simulate(exp, p, duration=1.0, samples=1001)
    t, lm = ind.tight_solve(kind, value, lm0, phi)
    assert res.ok
    np.testing.assert_allclose(res.t, t)
    assert np.max(np.abs(res.muscle_length - lm)) < ACCURACY
    # the speed follows from the state: check it against the independent law too
    f = ind.ft(value - lm) if kind == "isometric" else np.full_like(lm, value)
    np.testing.assert_allclose(res.contraction_speed, ind.speed(f, lm, phi), atol=1e-3,
                               rtol=1e-3)


def test_generic_matches_tight_solve(p):
    exp = ml.Generic(ml.exponential_length(0.415, 0.405, rate=8.0), activation=1.0)
    res = ml.simulate(exp, p, duration=1.0)
    L = lambda t: (0.415 - 0.405) * np.exp(-8.0 * t) + 0.405  # noqa: E731
    lm0 = ml.passive_equilibrium(0.415, p)
    t, lm = ind.tight_solve("generic", None, lm0, 1.0, length=L)
    assert np.max(np.abs(res.muscle_length - lm)) < ACCURACY


def test_activation_step_matches_piecewise_tight_solve(p):
    """A step in activation is a breakpoint: integrate across it as two tight solves."""
    exp = ml.Isometric(0.423, 0.048, ml.step_activation(0.3, level=1.0, initial=0.2))
    res = ml.simulate(exp, p, duration=1.0, samples=1001)
    t1, lm1 = ind.tight_solve("isometric", 0.423, 0.048, 0.2, t_end=0.3, samples=301)
    t2, lm2 = ind.tight_solve("isometric", 0.423, lm1[-1], 1.0, t_end=0.7, samples=701)
    lm = np.concatenate([lm1, lm2[1:]])
    assert np.max(np.abs(res.muscle_length - lm)) < ACCURACY


def _seed_runs():
    runs = defaultdict(list)
    with open(SEED_CSV) as f:
        reader = csv.DictReader(f)
        for row in reader:
            runs[row["case"]].append([float(row[k]) for k in reader.fieldnames[1:]])
    return {k: np.array(v) for k, v in runs.items()}


def _seed_experiment(case):
    parts = case.split("_")
    if parts[0] == "iso":
        return ml.Isometric(float(parts[1][1:]), float(parts[2][3:]), float(parts[3][1:]))
    return ml.Isotonic(1300.0, float(parts[1][3:]), float(parts[2][1:]))


def test_same_meaning_as_the_thesis_code(p):
    runs = _seed_runs()
    assert len(runs) == 11
    for case, data in runs.items():
        res = ml.simulate(_seed_experiment(case), p, duration=1.0, samples=101)
        np.testing.assert_allclose(res.t, data[:, 0], atol=1e-12)
        for col, name in [(1, "muscle_length"), (2, "tendon_length")]:
            err = np.max(np.abs(getattr(res, name) - data[:, col]))
            assert err < SEED_CODE_TOLERANCE, (case, name, err)
        # forces and speed: same signs and the same end state
        assert np.sign(res.contraction_speed[0]) == np.sign(data[0, 5]), case
        assert res.tendon_force[-1] == pytest.approx(data[-1, 3], abs=5.0), case


def test_tight_solve_radau_stretches_agree_with_dop853(p, monkeypatch):
    """The reference's stiff fallback: with DOP853's budget cut so that every stretch goes
    to Radau, the tight solve agrees with DOP853's own (the thesis's stiffest isometric case,
    the tendon going slack on the way, and the generic case)."""
    cases = [("isometric", 0.4349, 0.03, None), ("isometric", 0.407, 0.052, None),
             ("generic", None, 0.0314, lambda t: (0.415 - 0.405) * np.exp(-8 * t) + 0.405)]
    for kind, value, lm0, length in cases:
        _, dop853 = ind.tight_solve(kind, value, lm0, length=length)
        monkeypatch.setattr(ind, "DOP853_BUDGET", 10)
        _, radau = ind.tight_solve(kind, value, lm0, length=length)
        monkeypatch.undo()
        assert np.max(np.abs(radau - dop853)) < 1e-9
