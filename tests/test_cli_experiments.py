"""The command line's experiment options are built from the experiments' descriptions: a
registered experiment gets its sub-commands, options, help and messages with no CLI code."""

import ast
import dataclasses
from pathlib import Path

import numpy as np
import pytest

import musclelab as ml
from musclelab import cli
from musclelab.cli import errors
from musclelab.experiments import ExperimentDescription, FileInput, Input
from musclelab.experiments.isometric import initial_muscle_length

G = 9.81  # m/s^2: the dummy experiment's weight is its mass times this


def _hanging_weight(values, activation):
    return ml.Isotonic(values["mass"] * G, values["initial_muscle_length"], activation)


#: A fourth experiment the command line has never heard of (an isotonic load given as a mass),
#: with an underscore in its name: the sub-command is ``hanging-weight``.
HANGING_WEIGHT = ExperimentDescription(
    name="hanging_weight", title="Hanging weight", summary="a mass hanging on the tendon",
    text="A mass hangs on the tendon; its weight is the load.",
    prescribes="the weight m g on the tendon",
    inputs=(Input("mass", "m", "kg", "mass", "mass hanging on the tendon", "--mass", "mass",
                  lambda p: p.max_isometric_force / 2 / G, lambda p: (0.0, 300.0), 1.0),
            initial_muscle_length(lambda p: 0.625 * p.optimal_muscle_length)),
    response="muscle_length", load_label="weight", build=_hanging_weight)


@pytest.fixture
def hanging_weight(monkeypatch):
    monkeypatch.setitem(ml.EXPERIMENTS, HANGING_WEIGHT.name, HANGING_WEIGHT)


def run(capsys, *argv):
    status = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


def test_a_registered_experiment_is_simulated(hanging_weight, capsys):
    mass = 1300.0 / G
    status, out, err = run(capsys, "simulate", "hanging-weight", "--mass", mass,
                           "--initial-length", "0.025", "--samples", "11", "--out", "-")
    assert status == 0 and err == ""
    table = np.loadtxt(out.splitlines()[1:], delimiter=",")
    expected = ml.simulate(ml.Isotonic(1300.0, 0.025), ml.soleus(), samples=11)
    np.testing.assert_allclose(table[:, 1], expected.muscle_length, rtol=1e-9)
    status, out, _ = run(capsys, "simulate", "hanging-weight", "--mass", mass,
                         "--initial-length", "0.025")
    assert status == 0
    assert out.startswith("Hanging weight experiment with soleus: mass 132.518 kg, initial "
                          "muscle length 25.0 mm; activation 1")


def test_a_registered_experiment_has_every_command(hanging_weight, capsys, tmp_path):
    status, out, _ = run(capsys, "equilibria", "hanging-weight", "--mass", 1300.0 / G)
    assert status == 0 and out.startswith("A: muscle length 31.8 mm, force 1300 N, stable")
    status, out, _ = run(capsys, "compare", "hanging-weight", "--mass", 100,
                         "--initial-length", "0.025", "--samples", "51")
    assert status == 0 and "evolution" in out and "rigid_hill" in out
    status, out, _ = run(capsys, "export-anybody", "hanging-weight", "--mass", 100,
                         "--initial-length", "0.025", "--samples", "11", "--out", tmp_path)
    assert status == 0 and (tmp_path / "timeforce.txt").exists()


def test_a_registered_experiment_has_help_and_messages(hanging_weight, capsys):
    status, out, _ = run(capsys, "simulate", "--help")
    assert status == 0 and "hanging-weight" in out and "a mass hanging on the tendon" in out
    status, out, _ = run(capsys, "simulate", "hanging-weight", "--help")
    assert status == 0
    out = " ".join(out.split())  # help lines are wrapped
    assert "--mass m" in out and "mass hanging on the tendon [kg]" in out
    assert "e.g. 144.2 for soleus" in out  # its default for soleus, 2830 N / 2 / g
    status, out, _ = run(capsys, "equilibria", "hanging-weight", "--help")
    assert status == 0 and "--mass" in out and "--initial-length" not in out
    status, _, err = run(capsys, "simulate", "hanging-weight", "--initial-length", "0.025")
    assert status == 2 and "the following arguments are required: --mass" in err
    status, _, err = run(capsys, "simulate", "hanging-weight", "--mass", "1_0",
                         "--initial-length", "0.025")
    assert status == 2 and "argument --mass: mass must be a plain decimal number" in err
    status, _, err = run(capsys, "simulate", "hanging-weight", "--mass", "100",
                         "--initial-length", "0.5")
    assert status == 2 and err.startswith("musclelab: error: --initial-length: "
                                          "initial_muscle_length = 0.5 m is out of range")


def _file_experiment():
    """The isometric experiment with its total length also from a file (as generic has)."""
    base = ml.EXPERIMENTS["isometric"]

    def build(values, activation):
        length = values["total_length"]
        if not isinstance(length, float):  # the profile read from --length-samples
            length = float(length.value_range()[1])
        return base.build({**values, "total_length": length}, activation)

    return dataclasses.replace(
        base, name="held_length", build=build,
        files=(FileInput("total_length", "--length-samples", "length", ("total_length",),
                         "the total length from a file: its largest sample"),))


def test_a_file_input_replaces_what_it_says(monkeypatch, capsys, tmp_path):
    monkeypatch.setitem(ml.EXPERIMENTS, "held_length", _file_experiment())
    samples = tmp_path / "L.txt"
    samples.write_text("0 0.42\n1 0.423\n")
    status, out, _ = run(capsys, "simulate", "held-length", "--length-samples", samples,
                         "--initial-length", "0.048")
    assert status == 0 and "Steady state: muscle length 32.3 mm, tendon force 1434 N." in out
    assert f"total length from {samples} (2 samples)" in out
    status, _, err = run(capsys, "simulate", "held-length", "--length-samples", samples,
                         "--total-length", "0.423", "--initial-length", "0.048")
    assert status == 2 and "--length-samples gives the whole total length; do not combine it " \
                           "with --total-length" in err
    status, _, err = run(capsys, "simulate", "held-length", "--initial-length", "0.048")
    assert status == 2 and ("held-length needs the total length: give --total-length "
                            "(missing: --total-length), or --length-samples") in err
    status, out, _ = run(capsys, "simulate", "held-length", "--help")
    out = " ".join(out.split())
    assert "instead of --total-length: the total length from a file" in out
    assert "required unless --length-samples" in out


@pytest.mark.parametrize("command", ["simulate", "equilibria", "compare", "export-anybody"])
@pytest.mark.parametrize("name", list(ml.EXPERIMENTS))
def test_help_offers_every_input_of_every_experiment(command, name, capsys):
    description = ml.EXPERIMENTS[name]
    status, out, _ = run(capsys, command, name.replace("_", "-"), "--help")
    assert status == 0
    for item in description.inputs:
        offered = command != "equilibria" or not item.start
        assert (item.option in out) == offered, item.option
        if offered:
            assert f"[{item.unit}]" in out
    for file in description.files:
        assert file.option in out


def test_the_error_type_is_a_leaf():
    """musclelab.cli.errors imports nothing of musclelab: any module may raise its errors."""
    tree = ast.parse(Path(errors.__file__).read_text())
    imports = [node for node in ast.walk(tree) if isinstance(node, (ast.Import, ast.ImportFrom))]
    assert all(isinstance(node, ast.ImportFrom) and node.module == "__future__"
               for node in imports), [ast.dump(node) for node in imports]
