"""The activation a prescribed ankle movement needs (model.md §12): the round trip through a
joint run, the soleus pushing said in words, bad movements refused."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

import musclelab as ml

#: Away from the activation's corners and the ends: the angle's spline differentiated twice
#: there (model.md §12) is good to this in phi on 1001 samples a second (worst seen 1.2e-3 in
#: 150 random ramps; 2.6e-3 when the run's angular velocity had an atol of 1e-6 rad/s).
INTERIOR_TOLERANCE, CORNER_MARGIN = 2e-3, 0.02


def _interior(t, corners):
    away = (t > CORNER_MARGIN) & (t < t[-1] - CORNER_MARGIN)
    for c in corners:
        away &= np.abs(t - c) > CORNER_MARGIN
    return away


@settings(max_examples=6, deadline=None)
@given(start=st.floats(0.0, 0.3), end_=st.floats(0.35, 0.7), level=st.floats(0.1, 0.9),
       initial=st.floats(0.05, 0.5), tibialis=st.floats(0.0, 0.3),
       gravity=st.sampled_from([9.81, 0.0]))
# found by Hypothesis (2.6e-3 with the run's angular velocity at atol 1e-6 rad/s)
@example(start=0.0, end_=0.5, level=0.5, initial=0.5, tibialis=0.0, gravity=9.81)
def test_round_trip_recovers_the_soleus_activation(start, end_, level, initial, tibialis,
                                                   gravity):
    """Run the joint with a ramp of the soleus, invert its angle with the same tibialis
    activation: the soleus's activation comes back."""
    ankle = ml.Ankle(gravity=gravity)
    phi = ml.ramp_activation(start, end_, level, initial=initial)
    run = ml.simulate_joint(ankle, phi, tibialis, duration=1.0, samples=1001)
    assert run.ok, run.message
    mv = ml.movement_activation(ankle, run.t, run.angle, tibialis,
                                initial_tibialis_length=run.tibialis.muscle_length[0])
    away = _interior(run.t, (start, end_))
    # where the soleus's tendon is slack its force says nothing of its length (model.md §11):
    # those spans, and the samples beside them, are left out
    slack = run.soleus.tendon_force <= 0.0
    for k in np.flatnonzero(slack):
        away &= np.abs(run.t - run.t[k]) > CORNER_MARGIN
    assert np.max(np.abs(mv.soleus.activation[away] - phi(run.t[away])),
                  initial=0.0) < INTERIOR_TOLERANCE
    # the tibialis followed the same movement as in the run
    assert np.max(np.abs(mv.tibialis.muscle_length - run.tibialis.muscle_length)) < 1e-6
    # and the soleus never had to push where it pulled in the run
    for a, b in mv.pushing:
        inside = (run.t >= a) & (run.t <= b) & away
        assert not inside.any(), (a, b, mv.message)


def test_a_movement_the_others_overdo_needs_a_push_and_says_so():
    """A hanging foot held still at the neutral angle with a passive tibialis: gravity turns
    it down (0.747 N m) and nothing but the soleus is there to hold it up, which it could only
    by pushing: spans and words."""
    ankle = ml.Ankle()
    t = np.linspace(0.0, 0.5, 501)
    mv = ml.movement_activation(ankle, t, np.zeros_like(t), 0.0)
    assert mv.pushing and mv.pushing[0][0] == 0.0
    assert not mv.ok
    assert "would have to push" in mv.message
    assert np.all(mv.soleus_force < 0)  # the equation of motion's own answer, kept as it is


@pytest.mark.parametrize("t, angle, words", [
    (np.linspace(0.0, 1.0, 3), np.zeros(3), "at least 4"),
    (np.linspace(0.1, 1.0, 11), np.zeros(11), "start at 0"),
    (np.linspace(0.0, 1.0, 11), np.full(11, np.nan), "finite"),
    (np.linspace(0.0, 1.0, 11), np.full(11, 3.0), "angle"),
    (np.linspace(0.0, 1.0, 11), np.zeros(10), "same length"),
])
def test_bad_movements_refused_in_words(t, angle, words):
    with pytest.raises(ValueError) as err:
        ml.movement_activation(ml.Ankle(), t, angle)
    assert words in str(err.value)


def test_not_an_ankle_refused():
    with pytest.raises(ValueError, match="ankle must be an ml.Ankle"):
        ml.movement_activation(ml.soleus(), np.linspace(0, 1, 5), np.zeros(5))
