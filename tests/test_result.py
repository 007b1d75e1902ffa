"""Result: read-only arrays, CSV and AnyBody export."""

import numpy as np
import pytest

import musclelab as ml


@pytest.fixture
def res(p):
    return ml.simulate(ml.Isometric(0.423, 0.048, 1.0), p, duration=0.5, samples=51)


def test_arrays_are_read_only(res):
    with pytest.raises(ValueError):
        res.muscle_length[0] = 1.0
    assert res.status == 0 and res.ok and res.stats["steps"] > 0


def test_as_dict_has_every_column(res):
    d = res.as_dict()
    assert list(d) == list(ml.COLUMNS)
    assert d["tendon_force"] is res.tendon_force


def test_csv_round_trip(res, tmp_path):
    path = tmp_path / "run.csv"
    res.to_csv(path)
    header = path.read_text().splitlines()[0]
    assert header.startswith("t [s],muscle_length [m],tendon_length [m]")
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    assert data.shape == (51, len(ml.COLUMNS))
    np.testing.assert_allclose(data[:, 1], res.muscle_length, rtol=1e-9)


def test_anybody_two_columns(res, tmp_path):
    path = tmp_path / "act.txt"
    res.to_anybody(path, "tendon_force")
    data = np.loadtxt(path)
    assert data.shape == (51, 2)
    np.testing.assert_allclose(data[:, 1], res.tendon_force, rtol=1e-9)
    with pytest.raises(ValueError, match="quantity must be one of"):
        res.to_anybody(path, "nonsense")
