"""The ``musclelab`` command line: in-process through ``main([...])``, plus a few real processes."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import musclelab as ml
from musclelab import cli
from musclelab import io as mlio
from musclelab.result import COLUMNS

ISOMETRIC = ["simulate", "isometric", "--total-length", "0.423", "--initial-length", "0.048",
             "--activation", "1", "--duration", "1", "--samples", "1001"]
ISOTONIC = ["simulate", "isotonic", "--load", "1300", "--initial-length", "0.025",
            "--activation", "1"]
GENERIC = ["simulate", "generic", "--initial-total-length", "0.415", "--final-total-length",
           "0.405", "--rate", "8"]


def run(capsys, *argv):
    status = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


def read_csv(path):
    lines = Path(path).read_text().splitlines()
    header = lines[0].split(",")
    table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, table


def assert_one_error_line(status, out, err, *words):
    assert status == 2, (status, out, err)
    assert "Traceback" not in err
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("musclelab: error: "), err
    for w in words:
        assert w in lines[0], (w, err)


# --- simulate -----------------------------------------------------------------------------


def test_isometric_csv(tmp_path, capsys):
    out_file = tmp_path / "result.csv"
    status, out, err = run(capsys, *ISOMETRIC, "--out", out_file)
    assert status == 0 and err == ""
    assert "Wrote 1001 samples" in out and "Steady state" in out
    header, table = read_csv(out_file)
    assert header == [f"{n} [{u}]" for n, u in COLUMNS.items()]
    assert table.shape == (1001, len(COLUMNS))
    col = {name: table[:, i] for i, name in enumerate(COLUMNS)}
    assert col["t"][-1] == pytest.approx(1.0)
    assert round(col["tendon_force"][-1]) == 1434  # model.md §8
    assert round(col["muscle_length"][-1], 4) == 0.0323


def test_isotonic_and_generic_csv(tmp_path, capsys):
    for argv, check in [
        (ISOTONIC, lambda c: round(c["muscle_length"][-1], 4) == 0.0318),  # ends at A
        (GENERIC, lambda c: c["total_length"][0] == pytest.approx(0.415)),
    ]:
        out_file = tmp_path / f"{argv[1]}.csv"
        status, _, err = run(capsys, *argv, "--out", out_file)
        assert status == 0 and err == ""
        header, table = read_csv(out_file)
        assert header[4] == "tendon_force [N]" and table.shape == (1001, len(COLUMNS))
        assert check({name: table[:, i] for i, name in enumerate(COLUMNS)})


def test_isotonic_load_is_the_tendon_force(tmp_path, capsys):
    out_file = tmp_path / "r.csv"
    assert run(capsys, *ISOTONIC, "--samples", "11", "--out", out_file)[0] == 0
    _, table = read_csv(out_file)
    np.testing.assert_allclose(table[:, 4], 1300.0)


def test_anybody_format(tmp_path, capsys):
    out_file = tmp_path / "force.txt"
    status, _, _ = run(capsys, *ISOMETRIC, "--out", out_file, "--format", "anybody",
                       "--quantity", "tendon_force")
    assert status == 0
    rows = [line.split() for line in out_file.read_text().splitlines()]
    assert len(rows) == 1001 and all(len(r) == 2 for r in rows)
    assert float(rows[-1][0]) == pytest.approx(1.0) and round(float(rows[-1][1])) == 1434
    t, F = ml.io.read_two_column(out_file)  # what musclelab writes it reads back
    assert t.size == 1001 and round(F[-1]) == 1434


def test_out_dash_writes_to_stdout(capsys):
    status, out, _ = run(capsys, *ISOMETRIC[:6], "--samples", "5", "--out", "-")
    assert status == 0
    lines = out.splitlines()
    assert lines[0].startswith("t [s],muscle_length [m]") and len(lines) == 6


def test_summary_without_out(capsys):
    status, out, err = run(capsys, *ISOMETRIC)
    assert status == 0 and err == ""
    assert "Isometric experiment with soleus: total length 423.0 mm" in out
    assert "Steady state: muscle length 32.3 mm, tendon force 1434 N." in out
    assert re.search(r"muscle length\s+32\.32 mm", out)
    assert re.search(r"tendon force\s+1433\.9 N", out)
    assert re.search(r"muscle speed\s+-?\d+\.\d+ mm/s", out)
    assert "Events:" in out and "steady state" in out and "at t = 0.000 s the tendon" in out


def test_activation_shapes(tmp_path, capsys):
    status, out, _ = run(capsys, *ISOMETRIC, "--activation-step", "0.2", "--activation", "0.5")
    assert status == 0 and "activation 0 then 0.5 from t = 0.2 s" in out
    status, out, _ = run(capsys, *ISOMETRIC, "--activation-ramp", "0.1", "0.3",
                         "--activation-initial", "0.2")
    assert status == 0 and "activation 0.2 ramped to 1 from t = 0.1 to 0.3 s" in out
    act = tmp_path / "act.txt"
    act.write_text("# AnyBody export\nt activity\n0 0\n0.1 0.5\n0.2 1.2\n")
    out_file = tmp_path / "r.csv"
    status, _, err = run(capsys, *ISOMETRIC[:6], "--activation-file", act, "--out", out_file)
    assert status == 2 and "line 5: activation 1.2 is outside [0, 1]" in err
    status, out, _ = run(capsys, *ISOMETRIC[:6], "--activation-file", act, "--clip-activation",
                         "--out", out_file)
    assert status == 0
    _, table = read_csv(out_file)
    phi = table[:, list(COLUMNS).index("activation")]
    assert phi[0] == 0.0 and phi[100] == pytest.approx(0.5) and phi[-1] == 1.0  # clipped


def test_step_activation_matches_the_library(tmp_path, capsys):
    out_file = tmp_path / "r.csv"
    run(capsys, *ISOTONIC, "--activation-step", "0.1", "--samples", "51", "--out", out_file)
    _, table = read_csv(out_file)
    res = ml.simulate(ml.Isotonic(1300.0, 0.025, ml.step_activation(0.1, 1.0)), ml.soleus(),
                      samples=51)
    np.testing.assert_allclose(table[:, 1], res.muscle_length, rtol=1e-9)


def test_generic_length_file(tmp_path, capsys):
    length = tmp_path / "L.csv"
    length.write_text("t [s], L [m]\n0, 0.415\n0.25, 0.407\n1, 0.405\n")
    out_file = tmp_path / "r.csv"
    status, _, _ = run(capsys, "simulate", "generic", "--length-file", length,
                       "--initial-length", "0.035", "--out", out_file)
    assert status == 0
    _, table = read_csv(out_file)
    assert table[0, 1] == pytest.approx(0.035)  # muscle length at t = 0
    assert table[0, 3] == pytest.approx(0.415) and table[-1, 3] == pytest.approx(0.405)


def test_preset_and_param(tmp_path, capsys):
    out_file = tmp_path / "r.csv"
    status, _, _ = run(capsys, *ISOMETRIC, "--param", "max_isometric_force=3000",
                       "--param", "c1=20", "--samples", "11", "--out", out_file)
    assert status == 0
    _, table = read_csv(out_file)
    p = ml.soleus()
    import dataclasses

    p = dataclasses.replace(p, max_isometric_force=3000.0, pe_c1=20.0)
    res = ml.simulate(ml.Isometric(0.423, 0.048), p, samples=11)
    np.testing.assert_allclose(table[:, 4], res.tendon_force, rtol=1e-9, atol=1e-9)
    for spelling, name in [("gastrocnemius medialis", "gastrocnemius medialis"),
                           ("gastrocnemius-medialis", "gastrocnemius medialis"),
                           ("Soleus_Delp1990", "soleus (Delp 1990)")]:
        status, out, _ = run(capsys, *ISOTONIC, "--preset", spelling)
        assert status == 0, spelling
        assert out.startswith(f"Isotonic experiment with {name}: load 1300 N")


def test_stopped_early_exits_1(monkeypatch, tmp_path, capsys):
    real = ml.simulate

    def stopped(*a, **kw):
        res = real(*a, **kw)
        return res.replace(ok=False, message="Stopped at t = 0.500 s: test.")

    monkeypatch.setattr(ml, "simulate", stopped)
    status, out, _ = run(capsys, *ISOMETRIC)
    assert status == 1 and "Stopped at t = 0.500 s: test." in out
    status, out, _ = run(capsys, *ISOMETRIC, "--out", tmp_path / "r.csv")
    assert status == 1 and "Stopped at t = 0.500 s: test." in out
    status, _, err = run(capsys, *ISOMETRIC, "--out", "-")
    assert status == 1 and err.strip() == "musclelab: stopped early: Stopped at t = 0.500 s: test."


# --- equilibria and presets ---------------------------------------------------------------


def test_equilibria_isotonic(capsys):
    status, out, err = run(capsys, "equilibria", "isotonic", "--load", "1300", "--activation",
                           "1")
    assert status == 0 and err == ""
    lines = out.splitlines()
    assert len(lines) == 3
    assert re.fullmatch(r"A: muscle length 31\.8 mm, force 1300 N, stable, physical", lines[0])
    assert re.fullmatch(r"B: muscle length 48\.2 mm, force 1300 N, unstable, physical", lines[1])
    assert re.match(r"C: muscle length 63\.0 mm, force 1300 N, stable, beyond \[LM_min, LM_max\]",
                    lines[2])


def test_equilibria_isometric_and_generic(capsys):
    status, out, _ = run(capsys, "equilibria", "isometric", "--total-length", "0.4349")
    assert status == 0 and re.search(r"A: muscle length 40\.0 mm, force 2830 N, stable", out)
    status, out, _ = run(capsys, "equilibria", "isometric", "--total-length", "0.407",
                         "--activation", "0")
    assert status == 0
    assert out.strip() == ("A: muscle length 32.0 mm to 48.0 mm (a whole interval), force 0 N, "
                           "neutral, physical")
    status, out, _ = run(capsys, "equilibria", "generic", "--initial-total-length", "0.415",
                         "--final-total-length", "0.423")
    assert status == 0 and "force 1434 N, stable" in out  # long run: L = 0.423
    # --at-time: before the step the activation is 0 (passive)
    status, out, _ = run(capsys, "equilibria", "isometric", "--total-length", "0.407",
                         "--activation-step", "0.5", "--at-time", "0.1")
    assert status == 0 and "neutral" in out


def test_presets(capsys):
    status, out, _ = run(capsys, "presets")
    assert status == 0
    for name in ml.PRESETS:
        assert f"{name}:" in out
    assert "max_isometric_force" in out and "2830 N" in out and "vmax = 0.4 m/s" in out
    assert "--preset 'soleus (Delp 1990)'" in out


# --- help ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "argv, units",
    [
        ([], ["m", "N", "s"]),
        (["simulate"], ["m", "N", "s"]),
        (["simulate", "isometric"], ["[m]", "[s]", "[1]"]),
        (["simulate", "isotonic"], ["[N]", "[m]", "[s]", "[1]"]),
        (["simulate", "generic"], ["[m]", "[1/s]", "[s]", "[1]"]),
        (["equilibria"], ["m", "N"]),
        (["equilibria", "isometric"], ["[m]", "[1]"]),
        (["equilibria", "isotonic"], ["[N]", "[1]"]),
        (["equilibria", "generic"], ["[m]", "[1/s]"]),
        (["presets"], ["m", "N"]),
    ],
)
def test_help_mentions_units(capsys, argv, units):
    status, out, err = run(capsys, *argv, "--help")
    assert status == 0 and err == ""
    assert out.startswith("usage: musclelab")
    assert "Units: lengths in m, forces in N, times in s" in out
    for u in units:
        assert u in out, u


def test_simulate_help_documents_every_option_and_exit_status(capsys):
    _, out, _ = run(capsys, "simulate", "isometric", "--help")
    for option in ["--total-length", "--initial-length", "--activation", "--activation-step",
                   "--activation-ramp", "--activation-file", "--preset", "--param",
                   "--duration", "--samples", "--out", "--format", "--quantity"]:
        assert option in out
    assert "Exit status: 0 success; 1 the simulation stopped early" in out
    assert "2 invalid input" in out


def test_version(capsys):
    status, out, _ = run(capsys, "--version")
    assert status == 0 and out.strip() == f"musclelab {ml.__version__}"


# --- bad input: status 2, one line naming the option or quantity --------------------------

BAD = [
    (["--total-length", "nan"], ["--total-length", "finite"]),
    (["--initial-length", "inf"], ["--initial-length", "finite"]),
    (["--duration", "-inf"], ["--duration"]),  # argparse reads -inf as an option: still an error
    (["--duration=-inf"], ["--duration", "finite"]),
    (["--activation", "1.5"], ["--activation", "1.5", "0 <= value <= 1"]),
    (["--activation", "-0.1"], ["--activation"]),
    (["--activation", "abc"], ["--activation", "must be a number"]),
    (["--initial-length", "0.423"], ["--initial-length", "initial_muscle_length", "0.423 m"]),
    (["--initial-length", "0.5"], ["--initial-length", "< 0.423 m"]),
    (["--initial-length", "0"], ["--initial-length"]),
    (["--preset", "quadriceps"], ["--preset", "unknown preset 'quadriceps'", "soleus"]),
    (["--param", "foo=1"], ["--param", "unknown muscle parameter 'foo'", "pe_c1"]),
    (["--param", "max_isometric_force"], ["--param", "NAME=VALUE"]),
    (["--param", "=3"], ["--param", "NAME=VALUE"]),
    (["--param", "pe_c1="], ["--param", "NAME=VALUE"]),
    (["--param", "pe_c1=abc"], ["--param", "pe_c1", "must be a number"]),
    (["--param", "pe_c1=nan"], ["--param", "pe_c1", "finite"]),
    (["--param", "max_isometric_force=-3"], ["--param", "max_isometric_force", "out of range"]),
    (["--param", "max_muscle_length=0.03"], ["--param", "max_muscle_length"]),
    (["--samples", "1"], ["--samples"]),
    (["--samples", "10.5"], ["--samples"]),
    (["--duration", "0"], ["--duration"]),
    (["--duration", "1e5"], ["--duration", "10000 s"]),
    (["--activation-ramp", "0.5", "0.2"], ["--activation-ramp", "0.5 s"]),
    (["--activation-step", "-1"], ["--activation-step"]),
    (["--activation-initial", "0.5"], ["--activation-initial", "--activation-step"]),
    (["--activation-step", "0.1", "--activation-ramp", "0", "1"],
     ["--activation-ramp", "not allowed with argument --activation-step"]),
    (["--format", "anybody", "--out", "x.txt"], ["--quantity"]),
    (["--quantity", "tendon_force", "--out", "x.txt"], ["--quantity", "--format anybody"]),
    (["--format", "csv"], ["--out"]),
    (["--quantity", "speed", "--format", "anybody", "--out", "x"], ["--quantity", "speed"]),
    (["--out", "/nonexistent-dir/r.csv"], ["--out", "/nonexistent-dir/r.csv"]),
    (["--bogus", "1"], ["unrecognized arguments: --bogus"]),
]


@pytest.mark.parametrize("extra, words", BAD, ids=[" ".join(b[0]) for b in BAD])
def test_bad_isometric_input(capsys, extra, words, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    status, out, err = run(capsys, *ISOMETRIC, *extra)  # a repeated option: the last one counts
    assert_one_error_line(status, out, err, *words)
    assert not (tmp_path / "x.txt").exists()


#: Numbers Python's float() reads but a person did not mean (finding 9 of the reliability
#: issue): each is refused in one line with the option, the value as typed and what is allowed.
NOT_PLAIN_NUMBERS = [
    (ISOMETRIC, ["--duration", "1_0"],
     ["argument --duration: duration must be a plain decimal number", "'1_0'", "value > 0 s"]),
    (ISOMETRIC, ["--duration", "\u0661"],  # ARABIC-INDIC DIGIT ONE
     ["argument --duration:", "plain decimal number", "'\u0661'", "value > 0 s"]),
    (ISOMETRIC, ["--activation", "\uff11"],  # FULLWIDTH DIGIT ONE
     ["argument --activation:", "plain decimal number", "0 <= value <= 1"]),
    (ISOTONIC, ["--load", "1e400"],
     ["argument --load: load must be a finite number (in N), got '1e400'", "e.g. 1300"]),
    (ISOMETRIC[:2], ["--total-length", "nan", "--initial-length", "0.048"],
     ["argument --total-length: total length must be a finite number (in m), got 'nan'"]),
    (ISOMETRIC, ["--samples", "1_001"], ["argument --samples:", "whole number", "'1_001'"]),
    (ISOMETRIC, ["--param", "pe_c1=1_5"],
     ["argument --param: pe_c1 must be a plain decimal number", "'1_5'",
      "0.001 <= value <= 100000 N m"]),
    (ISOMETRIC, ["--activation-step", "inf"], ["argument --activation-step:", "finite", "'inf'"]),
]


@pytest.mark.parametrize("argv, extra, words", NOT_PLAIN_NUMBERS,
                         ids=[" ".join(b[1]) for b in NOT_PLAIN_NUMBERS])
def test_numbers_are_plain_decimal_numbers(capsys, argv, extra, words):
    status, out, err = run(capsys, *argv, *extra)
    assert_one_error_line(status, out, err, *words)


def test_singular_start(capsys):
    status, out, err = run(capsys, "simulate", "isometric", "--total-length", "0.4349",
                           "--initial-length", "0.0602")
    assert_one_error_line(status, out, err, "singular", "60.0 mm")
    assert out == ""


@pytest.mark.parametrize(
    "argv, words",
    [
        (["simulate", "isotonic", "--load", "-5", "--initial-length", "0.025"],
         ["--load", "-5 N", ">= 0 N"]),
        (["simulate", "isotonic", "--load", "inf", "--initial-length", "0.025"],
         ["--load", "finite"]),
        (["simulate", "isotonic", "--initial-length", "0.025"], ["--load", "required"]),
        (["simulate", "generic", "--initial-total-length", "0.415"], ["--final-total-length"]),
        (["simulate", "generic"], ["--initial-total-length", "--length-file"]),
        (["simulate", "generic", "--initial-total-length", "0.3", "--final-total-length", "0.4"],
         ["--initial-total-length", "0.375 m"]),
        (["simulate", "generic", "--initial-total-length", "0.415", "--final-total-length",
          "0.405", "--rate", "0"], ["--rate", "1/s"]),
        (["simulate", "generic", "--initial-total-length", "0.415", "--final-total-length",
          "0.405", "--length-file", "L.txt"], ["--length-file", "do not combine"]),
        (["simulate", "generic", "--length-file", "missing.txt"],
         ["--length-file", "missing.txt",
          "cannot read the total-length file: no such file; check the name"]),
        (["simulate", "isometric", "--total-length", "0.423", "--initial-length", "0.048",
          "--activation-file", "missing.txt"],
         ["--activation-file", "missing.txt",
          "cannot read the activation file: no such file; check the name"]),
        (["equilibria", "isotonic", "--load", "nan"], ["--load", "finite"]),
        (["equilibria", "isometric", "--total-length", "0.423", "--initial-length", "0.04"],
         ["unrecognized arguments: --initial-length", "equilibria isometric --help"]),
        (["equilibria", "isometric", "--total-length", "0.423", "--preset", "x"], ["--preset"]),
        (["simulate", "isobaric"], ["invalid choice: 'isobaric'"]),
        (["simulate"], ["EXPERIMENT"]),
        ([], ["COMMAND"]),
    ],
)
def test_bad_input_other_commands(capsys, argv, words, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    status, out, err = run(capsys, *argv)
    assert_one_error_line(status, out, err, *words)


@pytest.mark.parametrize(
    "text, words",
    [
        ("0 0\n0.5 1\n0.3 1\n", ["line 3", "strictly increasing"]),
        ("0 0\n0.5 1 2\n", ["line 2", "expected 2 columns"]),
        ("0 0\n0.5 x\n", ["line 2", "'x' is not a number"]),
        ("0 0\n0.5 nan\n", ["line 2", "finite"]),
        ("0 0\n", ["at least 2 data rows"]),
    ],
    ids=["unsorted", "three-columns", "not-a-number", "nan", "one-row"],
)
def test_bad_activation_file(capsys, tmp_path, text, words):
    path = tmp_path / "act.txt"
    path.write_text(text)
    status, out, err = run(capsys, *ISOMETRIC[:6], "--activation-file", path)
    assert_one_error_line(status, out, err, "--activation-file", str(path), *words)


def test_bad_length_file(capsys, tmp_path):
    path = tmp_path / "L.txt"
    path.write_text("0 0.415\n0.5 -0.1\n")
    status, out, err = run(capsys, "simulate", "generic", "--length-file", path)
    assert_one_error_line(status, out, err, "--length-file", "line 2", "> 0 m")


def test_activation_file_excludes_activation_level(capsys, tmp_path):
    path = tmp_path / "act.txt"
    path.write_text("0 0\n1 1\n")
    status, out, err = run(capsys, *ISOMETRIC, "--activation-file", path)  # ISOMETRIC has it
    assert_one_error_line(status, out, err, "--activation-file", "--activation")


# --- real processes (a handful: each costs about half a second) ---------------------------


def _proc(args, cwd):
    env = dict(os.environ, PYTHONWARNINGS="error::RuntimeWarning")
    return subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=120, env=env)


def test_module_simulates_to_csv(tmp_path):
    r = _proc([sys.executable, "-m", "musclelab.cli", *ISOMETRIC, "--out", "result.csv"],
              tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""
    header, table = read_csv(tmp_path / "result.csv")
    assert header[0] == "t [s]" and header[4] == "tendon_force [N]"
    assert table.shape[0] == 1001 and round(table[-1, 4]) == 1434


def test_python_m_musclelab_is_the_command_line(tmp_path):
    r = _proc([sys.executable, "-m", "musclelab", "equilibria", "isotonic", "--load", "1300"],
              tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("A: muscle length 31.8 mm, force 1300 N, stable, physical")

def test_module_errors_are_one_line(tmp_path):
    r = _proc([sys.executable, "-m", "musclelab.cli", "simulate", "isometric",
               "--total-length", "0.4349", "--initial-length", "0.0602"], tmp_path)
    assert r.returncode == 2 and r.stdout == ""
    assert "Traceback" not in r.stderr
    assert len(r.stderr.splitlines()) == 1
    assert r.stderr.startswith("musclelab: error: ") and "singular" in r.stderr
    r = _proc([sys.executable, "-m", "musclelab.cli", "simulate", "isotonic", "--load", "1300",
               "--initial-length", "0.025", "--param", "bogus=1"], tmp_path)
    assert r.returncode == 2 and len(r.stderr.splitlines()) == 1
    assert r.stderr.startswith("musclelab: error: argument --param: unknown muscle parameter")


def _console_script():
    found = shutil.which("musclelab", path=str(Path(sys.executable).parent))
    if found is None:
        pytest.skip("console script musclelab not installed next to the interpreter")
    return found


def test_console_script_equilibria(tmp_path):
    r = _proc([_console_script(), "equilibria", "isotonic", "--load", "1300"], tmp_path)
    assert r.returncode == 0, r.stderr
    assert "A: muscle length 31.8 mm, force 1300 N, stable, physical" in r.stdout
    assert "B: muscle length 48.2 mm, force 1300 N, unstable, physical" in r.stdout
    assert "C: muscle length 63.0 mm, force 1300 N, stable, beyond [LM_min, LM_max]" in r.stdout


def test_console_script_help_and_bad_file(tmp_path):
    r = _proc([_console_script(), "simulate", "isometric", "--help"], tmp_path)
    assert r.returncode == 0 and "[m]" in r.stdout and "[s]" in r.stdout
    (tmp_path / "act.txt").write_text("0 0\n0.5 1\n0.2 1\n")
    r = _proc([_console_script(), "simulate", "isometric", "--total-length", "0.423",
               "--initial-length", "0.048", "--activation-file", "act.txt"], tmp_path)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert len(r.stderr.splitlines()) == 1
    assert r.stderr.startswith("musclelab: error: --activation-file: act.txt, line 3")


# --- the comparison and AnyBody's files (model.md §9) ----------------------------------------


def test_simulate_with_another_formulation(capsys):
    status, out, _ = run(capsys, *ISOMETRIC, "--model", "rigid_hill")
    assert status == 0 and "tendon force" in out
    status, _, err = run(capsys, *ISOMETRIC[:6], "--activation", "0", "--model", "elastic_hill")
    assert status == 2 and err.count("\n") == 1 and "has no muscle speed" in err


def test_compare_prints_the_three_formulations_and_the_thesis_figures(capsys, tmp_path):
    status, out, _ = run(capsys, "compare", *ISOMETRIC[1:], "--out", tmp_path / "cmp")
    assert status == 0
    rows = {line.split()[0]: line.split() for line in out.splitlines()
            if line.split() and line.split()[0] in ("evolution", "elastic_hill", "rigid_hill")}
    assert set(rows) == {"evolution", "elastic_hill", "rigid_hill"}
    assert all(row[2] == "1434" for row in rows.values())  # the same steady state A
    assert float(rows["rigid_hill"][3]) == 0.0 and float(rows["evolution"][3]) > 50  # rise [ms]
    assert "re-run with its activation lags by" in out and "N·s" in out
    assert "the second law holds at every sample" in out
    written = sorted(p.name for p in (tmp_path / "cmp").iterdir())
    assert written == ["elastic_hill.csv", "evolution.csv", "required_activation.csv",
                       "rigid_hill.csv"]
    header = (tmp_path / "cmp" / "required_activation.csv").read_text().splitlines()[0]
    assert header == "t [s],activation [1],required_activation [1],virtual_activation [1]"


def test_compare_says_which_formulation_did_not_run(capsys):
    status, out, _ = run(capsys, "compare", *ISOMETRIC[1:6], "--activation", "0")
    assert status == 0 and "elastic_hill   not run: At the start the classic Hill" in out


def test_export_anybody_writes_the_two_files(capsys, tmp_path):
    status, out, _ = run(capsys, "export-anybody", *ISOMETRIC[1:6], "--samples", "11",
                         "--out", tmp_path / "ab")
    assert status == 0 and "timepos.txt" in out
    t, L = mlio.read_two_column(tmp_path / "ab" / "timepos.txt")
    assert t.size == 11 and np.all(L == 0.423)
    t, F = mlio.read_two_column(tmp_path / "ab" / "timeforce.txt")
    assert F[0] == 0.0 and F[-1] > 1000.0


@pytest.mark.parametrize("args,match", [
    (("export-anybody", "isometric", "--total-length", "0.423", "--initial-length", "0.048"),
     "the following arguments are required: --out"),
    (("compare", "isometric", "--total-length", "abc", "--initial-length", "0.048"),
     "total length must be a number"),
    (("compare", "isotonic", "--load", "1e9", "--initial-length", "0.03"),
     "--load: load = 1e+09 N is out of range"),
    (("simulate", "isometric", "--total-length", "0.423", "--initial-length", "0.048",
      "--model", "hill"), "invalid choice: 'hill'"),
    (("simulate", "isometric", "--total-length", "0.423", "--initial-length", "0.048",
      "--clip-activation"), "--clip-activation applies to --activation-file only"),
])
def test_bad_input_to_the_new_commands_is_one_line(capsys, args, match):
    status, _, err = run(capsys, *args)
    assert status == 2 and match in err and err.count("\n") == 1
    assert "Traceback" not in err
