"""The two-muscle ankle (model.md §12) against an independent statement of it.

tests/independent_joint.py writes the four equations of §12 out again from model.md alone (the
curves of tests/independent.py) and solves them tightly (LSODA at rtol = 1e-11, kink to kink and
piece by piece across activation steps); it finds static postures by an angle scan (a different
method from §12's muscle-length parametrisation) and their stability from the eigenvalues of a
finite-difference Jacobian of its own right-hand side. Here ``ml.simulate_joint``,
``ml.static_postures`` and ``ml.holding_activations`` are held to it, and ``ml.Ankle`` to the
numbers and words of §12.
"""

from __future__ import annotations

import dataclasses
import math

import independent as ind
import independent_joint as ij
import numpy as np
import pytest
from hypothesis import example, given, note, settings
from hypothesis import strategies as st
from hypothesis.errors import InvalidArgument
from scipy.optimize import brentq

import musclelab as ml

#: simulate_joint against the tight solve, at its samples: the angle [rad] and each muscle
#: length [m] (the single muscle's accuracy claim, docs/api.md, carried over to the joint)
ANGLE_ACCURACY, LENGTH_ACCURACY = 1e-6, 2e-6
#: the angular velocity [rad/s]: the joint rings at ~100 rad/s, so an angle error e shows as
#: about 100 e in the velocity
VELOCITY_ACCURACY = 1e-4
#: static postures against the angle scan: the angle [rad], muscle lengths [m]
POSTURE_ANGLE_ACCURACY, POSTURE_LENGTH_ACCURACY = 1e-6, 1e-6
#: eigenvalues [1/s] against the finite-difference Jacobian's: this fraction of the largest
EIGENVALUE_ACCURACY = 1e-4
#: the activations of the holding line against the independent line
ACTIVATION_ACCURACY = 1e-6
#: the ends of the sampled holding line, in soleus force, against the exact ends: this many of
#: its largest spacings plus this fraction of its span
END_SPACINGS, END_FRACTION = 1.5, 0.02

GRAVITY = (9.81, 0.0)


def numbers(ankle):
    return ij.numbers_of_ankle(ankle)


def tight(ankle, soleus_activation, tibialis_activation, t, *, initial_angle=0.0,
          initial_angular_velocity=0.0, initial_muscle_lengths=None):
    """The independent tight solve at the times t, from the start simulate_joint documents
    (each muscle at its passive equilibrium at its length at the initial angle, by default)."""
    J = numbers(ankle)
    y0 = ij.initial_state(J, initial_angle, initial_angular_velocity, initial_muscle_lengths)
    return ij.solve_joint(J, soleus_activation, tibialis_activation, float(t[-1]), y0, t)


def errors(res, ref):
    """Largest |difference| of angle, soleus and tibialis muscle length, angular velocity over
    the samples both have (the reference NaN after a stop)."""
    n = min(res.t.size, int(np.sum(np.isfinite(ref.y[0]))))
    return (float(np.max(np.abs(res.angle[:n] - ref.y[0, :n]))),
            float(np.max(np.abs(res.soleus.muscle_length[:n] - ref.y[2, :n]))),
            float(np.max(np.abs(res.tibialis.muscle_length[:n] - ref.y[3, :n]))),
            float(np.max(np.abs(res.angular_velocity[:n] - ref.y[1, :n]))))


def _note(text):
    """A hypothesis note inside a property, a printed line elsewhere (shown with -s)."""
    try:
        note(text)
    except InvalidArgument:
        print(text)


def assert_matches(res, ref, label=""):
    assert res.ok, res.message
    assert ref.status == "ok"
    assert np.allclose(res.t, ref.t, rtol=0, atol=1e-12)
    e_angle, e_sol, e_ta, e_omega = errors(res, ref)
    _note(f"{label}: angle {e_angle:.2e} rad, LM_sol {e_sol:.2e} m, LM_ta {e_ta:.2e} m, "
         f"omega {e_omega:.2e} rad/s")
    assert e_angle <= ANGLE_ACCURACY, (label, "angle", e_angle)
    assert e_sol <= LENGTH_ACCURACY, (label, "soleus muscle length", e_sol)
    assert e_ta <= LENGTH_ACCURACY, (label, "tibialis muscle length", e_ta)
    assert e_omega <= VELOCITY_ACCURACY, (label, "angular velocity", e_omega)


# --- simulate_joint against the tight solve -----------------------------------------------------

RUNS = {
    "both constant": (0.3, 0.1),
    "soleus full": (1.0, 0.0),
    "tibialis full": (0.0, 1.0),
    "soleus tendon slack and taut again": (0.05, 0.3),
    "soleus step up": (ml.step_activation(0.1, 0.5), 0.1),
    "tibialis step from 0.1 to 0.8": (0.2, ml.step_activation(0.3, 0.8, initial=0.1)),
    "soleus step down to 0": (ml.step_activation(0.4, 0.0, initial=1.0), 0.05),
    "both steps, a ramp": (ml.ramp_activation(0.1, 0.3, 0.6),
                           ml.step_activation(0.55, 0.4, initial=0.2)),
}


@pytest.mark.parametrize("gravity", GRAVITY)
@pytest.mark.parametrize("name", list(RUNS))
def test_simulate_joint_matches_independent_solve(name, gravity):
    """Constant and step activations, gravity on and off: the angle within 1e-6 rad and both
    muscle lengths within 2e-6 m of the tight solve at every sample."""
    soleus_activation, tibialis_activation = RUNS[name]
    ankle = ml.Ankle(gravity=gravity)
    res = ml.simulate_joint(ankle, soleus_activation=soleus_activation,
                            tibialis_activation=tibialis_activation, duration=1.0, samples=501)
    assert res.t.size == 501 and res.t[0] == 0.0 and res.t[-1] == pytest.approx(1.0)
    ref = tight(ankle, soleus_activation, tibialis_activation, res.t)
    assert_matches(res, ref, f"{name}, g = {gravity}")


GEOMETRIES = {
    "moment arms that change with the angle": dict(soleus_moment_arm_slope=0.02,
                                                   tibialis_moment_arm_slope=-0.01),
    "other neutral lengths and arms": dict(soleus_neutral_length=0.425,
                                           tibialis_neutral_length=0.339,
                                           soleus_moment_arm=0.045, tibialis_moment_arm=0.035),
    "heavier, stiffer foot, more damping": dict(foot_mass=1.5, inertia=0.02, damping=0.5,
                                                limit_torque=2.0, limit_width=math.radians(3)),
}


@pytest.mark.parametrize("name", list(GEOMETRIES))
def test_simulate_joint_other_ankles(name):
    """Every field of §12 enters the equations as written: a run from a moving, turned start
    with a sampled activation, on ankles other than the default."""
    ankle = ml.Ankle(**GEOMETRIES[name])
    phi_ta = ml.sampled_activation([0.0, 0.2, 0.5, 0.8], [0.0, 0.7, 0.2, 0.5])
    res = ml.simulate_joint(ankle, soleus_activation=0.25, tibialis_activation=phi_ta,
                            duration=0.8, samples=161, initial_angle=-0.15,
                            initial_angular_velocity=2.0)
    ref = tight(ankle, 0.25, phi_ta, res.t, initial_angle=-0.15, initial_angular_velocity=2.0)
    assert_matches(res, ref, name)


@settings(max_examples=8)
@given(phi_sol=st.floats(0.0, 1.0), phi_ta=st.floats(0.0, 1.0),
       theta0=st.floats(math.radians(-20), math.radians(50)), omega0=st.floats(-3.0, 3.0),
       gravity=st.sampled_from(GRAVITY))
def test_simulate_joint_random_settings(phi_sol, phi_ta, theta0, omega0, gravity):
    """Random constant activations, starting angles and velocities in the range of motion."""
    ankle = ml.Ankle(gravity=gravity)
    res = ml.simulate_joint(ankle, soleus_activation=phi_sol, tibialis_activation=phi_ta,
                            duration=0.4, samples=81, initial_angle=theta0,
                            initial_angular_velocity=omega0)
    ref = tight(ankle, phi_sol, phi_ta, res.t, initial_angle=theta0,
                initial_angular_velocity=omega0)
    assert_matches(res, ref, "random")


def test_result_arrays_follow_the_equations():
    """The arrays of a run are those of §12 at its own states: total lengths from the angle,
    tendon forces from the tendon curve, speeds from the evolution law, torques r(theta) FT
    (the dorsiflexor's negative), the joint's other torques from their formulas."""
    ankle = ml.Ankle(soleus_moment_arm_slope=0.01)
    J = numbers(ankle)
    step = ml.step_activation(0.2, 0.6, initial=0.1)
    res = ml.simulate_joint(ankle, soleus_activation=step, tibialis_activation=0.2,
                            duration=0.5, samples=101, initial_angle=0.1)
    theta, sol, ta = res.angle, res.soleus, res.tibialis
    assert np.allclose(sol.total_length, ij.length_sol(J, theta), rtol=0, atol=1e-12)
    assert np.allclose(ta.total_length, ij.length_ta(J, theta), rtol=0, atol=1e-12)
    assert np.allclose(sol.tendon_length, sol.total_length - sol.muscle_length, atol=1e-12)
    assert np.allclose(ta.tendon_length, ta.total_length - ta.muscle_length, atol=1e-12)
    fs = ind.ft(sol.tendon_length, J.sol)
    fta = ind.ft(ta.tendon_length, J.ta)
    assert np.allclose(sol.tendon_force, fs, rtol=1e-9, atol=1e-9)
    assert np.allclose(ta.tendon_force, fta, rtol=1e-9, atol=1e-9)
    phi_s = np.where(res.t < 0.2, 0.1, 0.6)
    assert np.allclose(sol.activation, phi_s)
    assert np.allclose(ta.activation, 0.2)
    assert np.allclose(sol.contraction_speed, ind.speed(fs, sol.muscle_length, phi_s, J.sol),
                       rtol=1e-8, atol=1e-10)
    assert np.allclose(ta.contraction_speed, ind.speed(fta, ta.muscle_length, 0.2, J.ta),
                       rtol=1e-8, atol=1e-10)
    assert np.allclose(sol.torque, ij.moment_arm_sol(J, theta) * fs, rtol=1e-9, atol=1e-9)
    assert np.allclose(ta.torque, -ij.moment_arm_ta(J, theta) * fta, rtol=1e-9, atol=1e-9)
    assert np.allclose(res.passive_torque, ij.passive_torque(J, theta), atol=1e-12)
    assert np.allclose(res.gravity_torque, ij.gravity_torque(J, theta), atol=1e-12)
    assert np.allclose(res.damping_torque, -J.damping * res.angular_velocity, atol=1e-12)


# --- static postures against the angle scan -------------------------------------------------------

ACTIVATION_PAIRS = [(0.0, 0.0), (0.3, 0.1), (0.05, 0.3), (0.5, 0.5), (1.0, 0.0), (0.0, 1.0),
                    (0.02, 0.02), (0.0, 0.04)]


def _match_eigenvalues(mine, theirs):
    """Largest distance from each of ``mine`` to the nearest of ``theirs`` (a matching)."""
    theirs = list(np.asarray(theirs, dtype=complex))
    worst = 0.0
    for value in sorted(mine, key=lambda z: (z.real, z.imag)):
        k = int(np.argmin([abs(value - other) for other in theirs]))
        worst = max(worst, abs(value - theirs.pop(k)))
    return worst


@pytest.mark.parametrize("gravity", GRAVITY)
@pytest.mark.parametrize("phi", ACTIVATION_PAIRS, ids=lambda p: f"{p[0]}-{p[1]}")
def test_static_postures_match_angle_scan(phi, gravity):
    """As many postures as the angle scan finds, sorted by angle, at its angles within 1e-6 rad
    and its muscle lengths and forces; stable exactly where every eigenvalue of the independent
    Jacobian has a negative real part, and the eigenvalues themselves alike. Where the scan's
    Jacobian is undefined (a posture on a kink: a tendon just taut, the passive unit's whole
    interval of rest lengths) only the angle and the tibialis are compared."""
    ankle = ml.Ankle(gravity=gravity)
    J = numbers(ankle)
    mine = ij.posture_scan(J, *phi)
    theirs = ml.static_postures(ankle, *phi)
    assert len(mine) >= 1
    assert len(theirs) == len(mine), ([p.angle for p in theirs], [p.angle for p in mine])
    angles = [p.angle for p in theirs]
    assert angles == sorted(angles)
    for m, t in zip(mine, theirs):
        assert isinstance(t, ml.Posture)
        assert abs(t.angle - m.angle) <= POSTURE_ANGLE_ACCURACY, (t.angle, m.angle)
        assert abs(t.tibialis_muscle_length - m.tibialis_muscle_length) <= \
            POSTURE_LENGTH_ACCURACY
        assert t.tibialis_force == pytest.approx(m.tibialis_force, rel=1e-5, abs=1e-6)
        assert t.soleus_force == pytest.approx(m.soleus_force, rel=1e-5, abs=1e-6)
        if m.degenerate:
            continue
        assert abs(t.soleus_muscle_length - m.soleus_muscle_length) <= POSTURE_LENGTH_ACCURACY
        assert bool(t.stable) == m.stable, (t.angle, t.eigenvalues, m.eigenvalues)
        ev = np.asarray(t.eigenvalues)
        assert ev.shape == (4,)
        scale = np.max(np.abs(m.eigenvalues))
        assert _match_eigenvalues(m.eigenvalues, ev) <= EIGENVALUE_ACCURACY * scale, \
            (m.eigenvalues, ev)


@settings(max_examples=6)
@given(phi_sol=st.floats(0.0, 1.0), phi_ta=st.floats(0.0, 1.0),
       gravity=st.sampled_from(GRAVITY))
def test_static_postures_random_activations(phi_sol, phi_ta, gravity):
    """Random activation pairs: the same postures, stable alike, as the angle scan."""
    ankle = ml.Ankle(gravity=gravity)
    mine = ij.posture_scan(numbers(ankle), phi_sol, phi_ta)
    theirs = ml.static_postures(ankle, phi_sol, phi_ta)
    assert len(theirs) == len(mine), ([p.angle for p in theirs], [p.angle for p in mine])
    for m, t in zip(mine, theirs):
        assert abs(t.angle - m.angle) <= POSTURE_ANGLE_ACCURACY
        if not m.degenerate:
            assert bool(t.stable) == m.stable


@pytest.mark.parametrize("phi_ta", [0.04, 0.0405, 0.041])
def test_passive_soleus_posture_just_past_its_kink(phi_ta):
    """A passive soleus and a weak tibialis (gravity on): the foot rests just dorsiflexed, the
    soleus's tendon barely taut (0.36 N at phi_ta = 0.04, theta = -0.000601 rad), a stable
    posture with a well-defined Jacobian. It is a rest state (the run from it stays within
    1e-6 rad), and static_postures lists it."""
    ankle = ml.Ankle()
    J = numbers(ankle)
    mine = [p for p in ij.posture_scan(J, 0.0, phi_ta) if p.angle < 0]
    assert len(mine) == 1 and mine[0].stable and not mine[0].degenerate
    p = mine[0]
    res = ml.simulate_joint(ankle, 0.0, phi_ta, duration=1.0, samples=11, initial_angle=p.angle,
                            initial_muscle_lengths=(p.soleus_muscle_length,
                                                    p.tibialis_muscle_length))
    assert np.max(np.abs(res.angle - p.angle)) <= ANGLE_ACCURACY
    angles = [q.angle for q in ml.static_postures(ankle, 0.0, phi_ta)]
    assert min(abs(a - p.angle) for a in angles) <= POSTURE_ANGLE_ACCURACY, (p.angle, angles)


def test_postures_of_other_ankles():
    """Postures follow the ankle's geometry (moment arms that change with the angle, other
    neutral lengths): three postures, one unstable between two stable ones."""
    ankle = ml.Ankle(soleus_moment_arm_slope=0.02, tibialis_moment_arm_slope=-0.01,
                     soleus_neutral_length=0.425, tibialis_neutral_length=0.339)
    mine = ij.posture_scan(numbers(ankle), 0.05, 0.3)
    theirs = ml.static_postures(ankle, 0.05, 0.3)
    assert [m.stable for m in mine] == [True, False, True]
    assert len(theirs) == len(mine)
    for m, t in zip(mine, theirs):
        assert abs(t.angle - m.angle) <= POSTURE_ANGLE_ACCURACY
        assert bool(t.stable) == m.stable


def _unstable_direction(J, posture, phi):
    y = np.array([posture.angle, 0.0, posture.soleus_muscle_length,
                  posture.tibialis_muscle_length])
    w, v = np.linalg.eig(ij.jacobian(J, y, *phi))
    k = int(np.argmax(w.real))
    direction = np.real(v[:, k])
    return y, direction / direction[0]


def test_a_run_from_a_stable_posture_stays_there_and_from_an_unstable_one_leaves():
    """From each stable posture (at its muscle lengths) a run stays within 1e-6 rad and 2e-6 m
    for 1 s; nudged by 1e-4 rad along the unstable direction, a run from the unstable posture
    leaves it that way by more than 0.02 rad within 4 s, while the same nudge at a stable
    posture dies out."""
    ankle = ml.Ankle()
    phi = (0.05, 0.3)
    J = numbers(ankle)
    postures = ml.static_postures(ankle, *phi)
    assert [p.stable for p in postures] == [True, False, True]
    for p in postures:
        if not p.stable:
            continue
        res = ml.simulate_joint(ankle, *phi, duration=1.0, samples=101, initial_angle=p.angle,
                                initial_muscle_lengths=(p.soleus_muscle_length,
                                                        p.tibialis_muscle_length))
        assert res.ok, res.message
        assert np.max(np.abs(res.angle - p.angle)) <= ANGLE_ACCURACY
        assert np.max(np.abs(res.soleus.muscle_length - p.soleus_muscle_length)) <= \
            LENGTH_ACCURACY
        assert np.max(np.abs(res.tibialis.muscle_length - p.tibialis_muscle_length)) <= \
            LENGTH_ACCURACY
    unstable = postures[1]
    y, direction = _unstable_direction(J, unstable, phi)
    for sign in (1.0, -1.0):
        start = y + sign * 1e-4 * direction
        res = ml.simulate_joint(ankle, *phi, duration=4.0, samples=81, initial_angle=start[0],
                                initial_angular_velocity=start[1],
                                initial_muscle_lengths=(start[2], start[3]))
        assert res.ok, res.message
        assert sign * (res.angle[-1] - unstable.angle) > 0.02, (sign, res.angle[-1])
    stable = postures[2]
    start = np.array([stable.angle, 0.0, stable.soleus_muscle_length,
                      stable.tibialis_muscle_length]) + 1e-4 * direction
    res = ml.simulate_joint(ankle, *phi, duration=4.0, samples=81, initial_angle=start[0],
                            initial_angular_velocity=start[1],
                            initial_muscle_lengths=(start[2], start[3]))
    assert abs(res.angle[-1] - stable.angle) < 1e-5


# --- the activations that hold a posture ---------------------------------------------------------


def _line_functions(J, theta):
    """(phi_sol(F), phi_ta(F)) of the line §12 defines at theta, as functions of the soleus's
    tendon force F: its muscle length through the tendon's inverse, its activation at zero speed,
    the tibialis's force from the torque balance, its muscle length and activation alike."""
    Ls, Lt = float(ij.length_sol(J, theta)), float(ij.length_ta(J, theta))
    rest = float(ij.passive_torque(J, theta)) + float(ij.gravity_torque(J, theta))

    def soleus_phi(f):
        lm = Ls - ind.lt_of_force(f, J.sol)
        return (f - ind.fpe(lm, J.sol)) / (J.sol.F0M * ind.fl(lm, J.sol))

    def tibialis_phi(f):
        fta = (ij.moment_arm_sol(J, theta) * f + rest) / ij.moment_arm_ta(J, theta)
        lmt = Lt - ind.lt_of_force(fta, J.ta)
        return (fta - ind.fpe(lmt, J.ta)) / (J.ta.F0M * ind.fl(lmt, J.ta))

    return soleus_phi, tibialis_phi


def _independent_phi_ta(J, theta, phi_sol, phi_ta):
    """From the activations alone: every soleus tendon force F in [0, 2 F0M] giving phi_sol on
    the line (a scan and brentq; the soleus's activation need not be monotone in F beyond the
    line), and the tibialis activation that goes with it; of these, the one nearest phi_ta."""
    soleus_phi, tibialis_phi = _line_functions(J, theta)
    grid = np.linspace(0.0, 2.0 * J.sol.F0M, 20001)
    values = soleus_phi(grid) - phi_sol
    candidates = list(grid[values == 0.0])
    for i in np.nonzero(values[:-1] * values[1:] < 0)[0]:
        candidates.append(brentq(lambda x: float(soleus_phi(x)) - phi_sol, grid[i],
                                 grid[i + 1], xtol=1e-13))
    assert candidates, f"no soleus force gives the activation {phi_sol}"
    return min((float(tibialis_phi(f)) for f in candidates), key=lambda p: abs(p - phi_ta))


def _falling_stretch(soleus_activation, soleus_force) -> float:
    """The soleus force [N] over which a line's soleus activation falls as its force rises."""
    order = np.argsort(soleus_force, kind="stable")
    df, da = np.diff(soleus_force[order]), np.diff(soleus_activation[order])
    return float(np.sum(df[(df > 0) & (da < 0)]))


@settings(max_examples=15)
@given(theta=st.floats(math.radians(-20), math.radians(25)), gravity=st.sampled_from(GRAVITY))
# found by Hypothesis: the soleus's activation falls over 1.6 % of the line (the model's own)
@example(theta=-0.23046875, gravity=9.81)
def test_holding_line_is_the_independent_line(theta, gravity):
    """Every pair of the line lies in [0, 1]^2 and on the line §12 defines: at its soleus force
    the independent activations of both muscles (within 1e-6), and from its soleus activation
    alone the tibialis's; the line runs from end to end of the independent one (to within its
    own spacing, in soleus force); along it both activations rise together (co-contraction)."""
    ankle = ml.Ankle(gravity=gravity)
    J = numbers(ankle)
    line = ml.holding_activations(ankle, angle=theta)
    phis = np.asarray(line.soleus_activation)
    phit = np.asarray(line.tibialis_activation)
    force = np.asarray(line.soleus_force)
    ref_soleus, _, ref_force = ij.holding_line(J, theta, n=200001)
    assert ref_force.size >= 2, "the independent line holds the angle"
    assert phis.size == phit.size == force.size >= 2, line.message
    assert np.all((phis >= 0) & (phis <= 1) & (phit >= 0) & (phit <= 1))
    soleus_phi, tibialis_phi = _line_functions(J, theta)
    assert np.max(np.abs(soleus_phi(force) - phis)) <= ACTIVATION_ACCURACY
    assert np.max(np.abs(tibialis_phi(force) - phit)) <= ACTIVATION_ACCURACY
    for k in np.unique(np.linspace(0, phis.size - 1, 4).round().astype(int)):
        expected = _independent_phi_ta(J, theta, float(phis[k]), float(phit[k]))
        assert abs(phit[k] - expected) <= ACTIVATION_ACCURACY, (k, phis[k], phit[k], expected)
    # the line is sampled (400 points by default): its ends may fall short of the exact ones by
    # a few of its spacings where the activations change fast with the force (near the end of
    # the range of motion: -19.7 deg starts at a soleus activation of 0.020, not 0.000)
    order = np.argsort(force)
    spacing = float(np.max(np.diff(force[order])))
    slack = END_SPACINGS * spacing + END_FRACTION * (ref_force.max() - ref_force.min()) \
        + 2.0 * J.sol.F0M / 200000
    lo, hi = float(force.min()), float(force.max())
    assert ref_force.min() - slack <= lo <= ref_force.min() + slack, (lo, ref_force.min(), slack)
    assert ref_force.max() - slack <= hi <= ref_force.max() + slack, (hi, ref_force.max(), slack)
    # co-contraction: along the line (by soleus force) the tibialis's activation rises, and
    # the soleus's with it, but for a short stretch near an end where the soleus is past the
    # peak of its activation: the independent line's own stretch (0.04 % of the line's force
    # span at -13 deg, 1.6 % at -13.2 deg), to within a spacing of the line at each of its ends
    order = np.argsort(force, kind="stable")
    f, a, b = force[order], phis[order], phit[order]
    moving = np.diff(f) > 0
    assert np.all(np.diff(b)[moving] > 0), "the tibialis's activation rises along the line"
    falling = moving & (np.diff(a) < 0)
    assert np.sum(np.diff(f)[falling]) <= _falling_stretch(ref_soleus, ref_force) \
        + 2.0 * spacing, "co-contraction"
    assert a[-1] > a[0] and b[-1] > b[0]


@pytest.mark.parametrize("gravity", GRAVITY)
@pytest.mark.parametrize("theta", [-0.23046875, -0.3, 0.0, 0.2])
def test_holding_line_is_in_order_along_the_line(theta, gravity):
    """The pairs come in order along the line (their soleus force never turns back), so that
    the line drawn through them is the line. At -0.2305 rad the soleus's activation peaks just
    before the tibialis's reaches 1 (the independent line: 0.513836 at 696 N, 0.513820 at the
    end, 705 N): pairs sorted by soleus activation would double back there."""
    line = ml.holding_activations(ml.Ankle(gravity=gravity), angle=theta)
    steps = np.diff(np.asarray(line.soleus_force))
    assert np.all(steps >= 0) or np.all(steps <= 0), (
        np.nonzero(steps < 0)[0] if np.sum(steps < 0) < np.sum(steps > 0)
        else np.nonzero(steps > 0)[0])


@pytest.mark.parametrize("theta", [0.2, 0.0, -0.3])
def test_holding_line_holds_the_posture(theta):
    """At a few pairs of the line (its ends and middle), the ankle has a static posture at
    exactly that angle: by the independent angle scan and by ml.static_postures."""
    ankle = ml.Ankle()
    J = numbers(ankle)
    line = ml.holding_activations(ankle, angle=theta)
    n = len(line.soleus_activation)
    assert n >= 3
    for k in (n // 10, n // 2, n - 1 - n // 10):
        phi = (float(line.soleus_activation[k]), float(line.tibialis_activation[k]))
        found = [p.angle for p in ij.posture_scan(J, *phi, n_theta=1301)]
        assert min(abs(a - theta) for a in found) <= POSTURE_ANGLE_ACCURACY, (phi, found)
        package = [p.angle for p in ml.static_postures(ankle, *phi)]
        assert min(abs(a - theta) for a in package) <= POSTURE_ANGLE_ACCURACY, (phi, package)


def test_an_angle_the_muscles_cannot_hold_has_no_line():
    """At 0.8 rad the soleus's tendon is slack whatever its muscle does, and the stretched
    tibialis and gravity cannot be balanced with activations in [0, 1]: no pair (or a refusal in
    words)."""
    ankle = ml.Ankle()
    assert ij.holding_line(numbers(ankle), 0.8)[0].size == 0
    try:
        line = ml.holding_activations(ankle, angle=0.8)
    except ValueError as err:
        assert "angle" in str(err)
        return
    assert len(line.soleus_activation) == 0 and len(line.tibialis_activation) == 0


# --- the ankle's parameters -------------------------------------------------------------------


def test_ankle_defaults_are_the_documented_numbers():
    a = ml.Ankle()
    assert a.soleus == ml.soleus() and a.tibialis == ml.tibialis_anterior()
    assert (a.soleus_moment_arm, a.tibialis_moment_arm) == (0.05, 0.04)
    assert (a.soleus_moment_arm_slope, a.tibialis_moment_arm_slope) == (0.0, 0.0)
    assert a.foot_mass == pytest.approx(1.015) and a.foot_com_distance == pytest.approx(0.075)
    assert a.inertia == pytest.approx(1.015 * ((0.475 * 0.15) ** 2 + 0.075**2), rel=1e-9)
    assert a.gravity == 9.81 and a.damping == 0.1
    assert a.range_of_motion == pytest.approx((math.radians(-20), math.radians(50)))
    assert a.limit_torque == 1.0 and a.limit_width == pytest.approx(math.radians(5))
    assert a.soleus_length(0.0) == pytest.approx(0.048 + 0.375, abs=1e-15)
    assert a.tibialis_length(0.0) == pytest.approx(0.1176 + 0.223, abs=1e-15)
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.damping = 1.0


@pytest.mark.parametrize("changes", [{}, GEOMETRIES["moment arms that change with the angle"],
                                     GEOMETRIES["other neutral lengths and arms"],
                                     GEOMETRIES["heavier, stiffer foot, more damping"]])
def test_ankle_lengths_and_torques_are_the_formulas(changes):
    """soleus_length, tibialis_length, passive_torque, gravity_torque are §12's formulas,
    vectorised over an array of angles (inside and beyond the range of motion)."""
    a = ml.Ankle(**changes)
    J = numbers(a)
    theta = np.linspace(-1.2, 1.6, 57)
    assert np.allclose(a.soleus_length(theta), ij.length_sol(J, theta), rtol=0, atol=1e-14)
    assert np.allclose(a.tibialis_length(theta), ij.length_ta(J, theta), rtol=0, atol=1e-14)
    assert np.allclose(a.passive_torque(theta), ij.passive_torque(J, theta), rtol=1e-12,
                       atol=1e-14)
    assert np.allclose(a.gravity_torque(theta), ij.gravity_torque(J, theta), rtol=1e-12,
                       atol=1e-14)
    assert np.all(a.passive_torque(theta)[theta > J.theta_max] < 0)
    assert np.all(a.passive_torque(theta)[theta < J.theta_min] > 0)


BAD_ANKLES = [
    ("inertia", -1.0), ("inertia", 0.0), ("damping", -0.1), ("soleus_moment_arm", 0.0),
    ("tibialis_moment_arm", -0.04), ("range_of_motion", (1.0, 0.5)), ("gravity", float("nan")),
    ("gravity", -9.81), ("soleus", "x"), ("tibialis", 3.0), ("foot_mass", -1.0),
    ("limit_width", 0.0), ("limit_torque", -1.0), ("foot_com_distance", float("inf")),
]


@pytest.mark.parametrize("field, value", BAD_ANKLES, ids=lambda v: str(v))
def test_bad_ankle_refused_in_words(field, value):
    with pytest.raises(ValueError) as err:
        ml.Ankle(**{field: value})
    text = str(err.value)
    assert field in text, text
    assert "Traceback" not in text and len(text) < 1000


# --- the model's domain and the events ------------------------------------------------------------


def test_start_in_the_singular_region_is_refused():
    """model.md §5: the soleus at 0.0602 m with a slack tendon has tau + a <= 0."""
    ankle = ml.Ankle()
    J = numbers(ankle)
    y0 = ij.initial_state(J, 0.0, 0.0, (0.0602, 0.1176))
    assert ij.domain_margins(J, y0)[0][1] <= 0  # the independent statement agrees
    with pytest.raises(ml.ModelDomainError) as err:
        ml.simulate_joint(ankle, soleus_activation=0.5, tibialis_activation=0.0,
                          initial_muscle_lengths=(0.0602, 0.1176))
    assert isinstance(err.value, ValueError)
    assert "soleus" in str(err.value).lower()


SLACK_RUNS = {
    # (muscle, its name in words, initial angle, initial angular velocity)
    "soleus": ("sol", "soleus", -0.2, 0.0),
    "tibialis": ("ta", "tibialis", -0.2, 5.0),
}


@pytest.mark.parametrize("which", list(SLACK_RUNS))
def test_tendon_going_slack_is_reported(which):
    """A passive foot let go dorsiflexed swings up: the stretched soleus's tendon goes slack at
    0.0195 s (the independent solve); thrown upwards at 5 rad/s, the tibialis's goes slack at
    0.0651 s. The run reports "tendon_slack" then, naming the muscle."""
    muscle, words, theta0, omega0 = SLACK_RUNS[which]
    ankle = ml.Ankle()
    t = np.linspace(0.0, 0.12, 121)
    ref = tight(ankle, 0.0, 0.0, t, initial_angle=theta0, initial_angular_velocity=omega0)
    expected = ref.slack_times(muscle)[0]
    res = ml.simulate_joint(ankle, 0.0, 0.0, duration=0.12, samples=121, initial_angle=theta0,
                            initial_angular_velocity=omega0)
    assert res.ok, res.message
    slack = [e for e in res.events if e.name == "tendon_slack" and words in e.description.lower()]
    assert slack, [(e.name, e.time, e.description) for e in res.events]
    assert min(abs(e.time - expected) for e in slack) <= 1e-5, \
        ([(e.time, e.description) for e in slack], expected)
    for e in res.events:
        assert isinstance(e, ml.Event) and e.description


def test_a_tendon_at_the_force_limit_stops_the_run_in_words():
    """A foot thrown into plantarflexion at 100 rad/s (the largest starting speed allowed)
    stretches the tibialis anterior's tendon to 10 F0M in about 6 ms: the run stops there, at
    the time the independent solve ends by the same rule, and says so (it raised an internal
    ValueError before: the stop was looked up among new copies of the stops)."""
    ankle = ml.Ankle()
    t = np.linspace(0.0, 0.02, 201)
    ref = tight(ankle, 0.0, 0.0, t, initial_angular_velocity=100.0)
    assert ref.status == "force_ta", ref.status
    res = ml.simulate_joint(ankle, 0.0, 0.0, duration=0.02, samples=201,
                            initial_angular_velocity=100.0)
    assert not res.ok
    assert abs(res.t[-1] - ref.end) <= 1e-7, (res.t[-1], ref.end)
    assert "tibialis anterior" in res.message and "force limit" in res.message, res.message
    assert res.tibialis.tendon_force[-1] == pytest.approx(10 * ankle.tibialis.max_isometric_force,
                                                          rel=1e-9)
    assert res.events[-1].name == "force_limit_reached"


@pytest.mark.parametrize("omega0", [20.0, -20.0])
def test_a_muscle_touching_its_speed_limit_is_reported_when_the_independent_solve_does(omega0):
    """A fully active soleus on a foot thrown at +-20 rad/s: with its tendon slack its speed
    touches -vmax (v = -vmax fL phi at LM = LM_opt, phi = 1; model.md §5) without crossing it.
    The run reports "speed_limit_reached" for the soleus at the time the independent solve's
    speed is closest to -vmax (found on a 1-us grid); before, only sign changes between
    samples were looked for, and the touch went unreported."""
    ankle = ml.Ankle()
    J = numbers(ankle)
    t = np.linspace(0.0, 0.1, 100_001)
    ref = ij.solve_joint(J, 1.0, 0.0, 0.1, ij.initial_state(J, 0.0, omega0, None), t)
    v = np.array([ij.rhs(J, ref.y[:, k], 1.0, 0.0)[2] for k in range(t.size)])
    k = int(np.argmin(v))
    vmax = ankle.soleus.max_contraction_speed
    assert v[k] == pytest.approx(-vmax, rel=1e-6)  # the setting does touch the limit
    res = ml.simulate_joint(ankle, 1.0, 0.0, duration=0.1, samples=1001,
                            initial_angular_velocity=omega0)
    reached = [e for e in res.events if e.name == "speed_limit_reached"]
    assert len(reached) == 1, [(e.name, e.time) for e in res.events]
    assert "soleus" in reached[0].description and "-vmax" in reached[0].description
    assert abs(reached[0].time - t[k]) <= 5e-6, (reached[0].time, t[k])
