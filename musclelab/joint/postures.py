"""Static postures of the ankle and the activations that hold one (model.md §12).

At rest (``omega = 0``, both muscle speeds zero) each muscle's tendon carries its force at
zero speed, ``M(LM) = FPE(LM) + phi F0M fL(LM)``, and its unit is ``LM + LT(M(LM))`` long:
each muscle's states at rest are a curve parametrised by its own muscle length, drawn on the
torque–angle plane (:func:`torque_curves`). The postures are where the soleus's curve meets
the other torques' (:func:`static_postures`); :func:`holding_activations` walks the other way,
from an angle to the activation pairs that hold it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..domain import StateOutOfDomain
from ..profiles import ConstantActivation
from ..validation import check_range
from .ankle import Ankle
from .dynamics import JointDynamics

#: Muscle lengths of each curve, as fractions of the set's LM_min .. LM_max scale: from
#: 0.3 LM_min (fL below 2e-6 for every preset: the muscle makes no force) to 2 LM_max.
CURVE_RANGE, CURVE_POINTS = (0.3, 2.0), 800
#: And this many within KINK_SPREAD (relative) of L0M.
KINK_POINTS, KINK_SPREAD = 801, 0.02
#: Segments per run when the two curves are searched for crossings (:func:`_crossings`).
CHUNK = 32
#: Newton on the two curves' meeting: iterations and the tolerance on the angle [rad].
NEWTON_ITERATIONS, ANGLE_TOLERANCE = 40, 1e-12


@dataclass(frozen=True)
class Posture:
    """A static posture: the joint at rest with both muscles at zero speed (model.md §12).

    Parameters
    ----------
    angle : float
        theta [rad].
    soleus_muscle_length, tibialis_muscle_length : float
        LM of each muscle [m] (the soleus's shortest curve length where it is slack).
    soleus_force, tibialis_force : float
        Each tendon's force [N].
    stable : bool
        True where every eigenvalue has a negative real part.
    eigenvalues : numpy.ndarray
        The four equations' Jacobian's eigenvalues there [1/s] (NaN next to the singular
        region).
    """

    angle: float
    soleus_muscle_length: float
    tibialis_muscle_length: float
    soleus_force: float
    tibialis_force: float
    stable: bool
    eigenvalues: np.ndarray

    @property
    def kind(self) -> str:
        """"stable" or "unstable"."""
        return "stable" if self.stable else "unstable"


@dataclass(frozen=True)
class TorqueCurves:
    """The torque–angle plane of model.md §12 for two activations, each curve parametrised by
    its muscle's length.

    Parameters
    ----------
    soleus_length, soleus_angle, soleus_torque : numpy.ndarray
        LM_sol [m] and, at rest there, theta [rad] and ``r_sol FT_sol`` [N m].
    tibialis_length, other_angle, other_torque : numpy.ndarray
        LM_ta [m] and, at rest there, theta [rad] and ``r_ta FT_ta - tau_p - tau_g`` [N m].
    """

    soleus_length: np.ndarray
    soleus_angle: np.ndarray
    soleus_torque: np.ndarray
    tibialis_length: np.ndarray
    other_angle: np.ndarray
    other_torque: np.ndarray


def _level(name, value):
    return check_range(name, value, 0.0, 1.0)


def _rest_curve(m, phi, LM):
    """Along muscle lengths ``LM``: the force at rest ``M`` and the unit's length."""
    c = m.curves
    force = c.parallel(LM) + phi * m.F0M * c.force_length(LM)
    return force, LM + c.tendon.length(force)


class _Plane:
    """The two rest curves as functions of each muscle's length (for the Newton refinement)."""

    def __init__(self, ankle, phi_sol, phi_ta):
        self.ankle = ankle
        self.dyn = JointDynamics(ankle, ConstantActivation(phi_sol), ConstantActivation(phi_ta))
        self.sol, self.ta = self.dyn.muscles
        self.phi = (phi_sol, phi_ta)

    def soleus(self, LM):
        force, L = _rest_curve(self.sol, self.phi[0], LM)
        theta = self.ankle.angle_of_soleus_length(L)
        return theta, self.ankle.soleus_moment_arm_at(theta) * force, force

    def other(self, LM):
        a = self.ankle
        force, L = _rest_curve(self.ta, self.phi[1], LM)
        theta = a.angle_of_tibialis_length(L)
        torque = a.tibialis_moment_arm_at(theta) * force - a.passive_torque(theta) \
            - a.gravity_torque(theta)
        return theta, torque, force


def _lengths(p):
    """The muscle lengths a rest curve is drawn through: evenly spread, and dense about the
    kink at L0M (the parallel element taut; with no activation also the tendon), where
    postures lie close together and the curve turns."""
    lo, hi = CURVE_RANGE
    L0M = p.resting_muscle_length
    near = L0M * (1.0 + KINK_SPREAD * np.linspace(-1.0, 1.0, KINK_POINTS))
    return np.unique(np.concatenate([
        np.linspace(lo * p.min_muscle_length, hi * p.max_muscle_length, CURVE_POINTS),
        near, [L0M]]))


def torque_curves(ankle, soleus_activation, tibialis_activation) -> TorqueCurves:
    """Both rest curves of the torque–angle plane (model.md §12) for constant activations.

    Parameters
    ----------
    ankle : Ankle
        The joint.
    soleus_activation, tibialis_activation : float
        Constant activations in [0, 1].

    Returns
    -------
    TorqueCurves
        Each curve's points, within the joint's angle span.
    """
    plane = _plane(ankle, soleus_activation, tibialis_activation)
    ls, lt = _lengths(ankle.soleus), _lengths(ankle.tibialis)
    th_s, T_s, _ = plane.soleus(ls)
    th_t, T_t, _ = plane.other(lt)
    return TorqueCurves(ls, th_s, T_s, lt, th_t, T_t)


def _plane(ankle, phi_sol, phi_ta):
    if not isinstance(ankle, Ankle):
        raise ValueError(f"ankle must be an ml.Ankle, got {type(ankle).__name__}")
    return _Plane(ankle, _level("soleus_activation", phi_sol),
                  _level("tibialis_activation", phi_ta))


def _crossings(x1, y1, x2, y2, chunk: int = CHUNK):
    """:func:`_segment_crossings` of the two polylines, tried only between runs of ``chunk``
    segments whose bounding boxes overlap (the curves meet in a few places: a few pairs of
    runs instead of every pair of segments)."""
    def boxes(x, y):
        starts = np.arange(0, max(x.size - 1, 1), chunk)
        ends = np.minimum(starts + chunk, x.size - 1)
        box = np.array([[x[a:b + 1].min(), x[a:b + 1].max(), y[a:b + 1].min(),
                         y[a:b + 1].max()] for a, b in zip(starts, ends)])
        return starts, ends, box

    if x1.size < 2 or x2.size < 2:
        return (np.zeros(0, int),) * 2 + (np.zeros(0),) * 2
    s1, e1, b1 = boxes(x1, y1)
    s2, e2, b2 = boxes(x2, y2)
    overlap = ((b1[:, None, 0] <= b2[None, :, 1]) & (b2[None, :, 0] <= b1[:, None, 1])
               & (b1[:, None, 2] <= b2[None, :, 3]) & (b2[None, :, 2] <= b1[:, None, 3]))
    found = [[], [], [], []]
    for c1, c2 in zip(*np.nonzero(overlap)):
        a1, z1, a2, z2 = s1[c1], e1[c1], s2[c2], e2[c2]
        i, j, u, w = _segment_crossings(x1[a1:z1 + 1], y1[a1:z1 + 1], x2[a2:z2 + 1],
                                        y2[a2:z2 + 1])
        for part, values in zip(found, (i + a1, j + a2, u, w)):
            part.append(values)
    if not found[0]:
        return (np.zeros(0, int),) * 2 + (np.zeros(0),) * 2
    return tuple(np.concatenate(part) for part in found)


def _segment_crossings(x1, y1, x2, y2):
    """Index pairs (i, j) and fractions where segment i of curve 1 crosses segment j of
    curve 2 (both polylines, NaN points dropped by the caller)."""
    ax, ay, bx, by = x1[:-1, None], y1[:-1, None], x1[1:, None], y1[1:, None]
    cx, cy, dx, dy = x2[None, :-1], y2[None, :-1], x2[None, 1:], y2[None, 1:]
    rx, ry, sx, sy = bx - ax, by - ay, dx - cx, dy - cy
    den = rx * sy - ry * sx
    with np.errstate(divide="ignore", invalid="ignore"):
        u = ((cx - ax) * sy - (cy - ay) * sx) / den
        w = ((cx - ax) * ry - (cy - ay) * rx) / den
    # closed at both ends (a posture on a shared vertex, two passive muscles just taut at the
    # same angle, is found from any pair of segments there; the duplicates are dropped later)
    edge = 1e-12
    hit = (den != 0) & (u >= -edge) & (u <= 1 + edge) & (w >= -edge) & (w <= 1 + edge)
    i, j = np.nonzero(hit)
    return i, j, u[i, j], w[i, j]


def _refine(plane, ls, lt):
    """Newton on ``theta_sol(ls) = theta_ta(lt)``, ``T_sol(ls) = T_other(lt)``."""
    def residual(a, b):
        th1, T1, _ = plane.soleus(np.array([a]))
        th2, T2, _ = plane.other(np.array([b]))
        return np.array([th1[0] - th2[0], (T1[0] - T2[0]) / 100.0])

    x = np.array([ls, lt])
    for _ in range(NEWTON_ITERATIONS):
        r = residual(*x)
        if not np.all(np.isfinite(r)):
            return None
        d = 1e-9 * np.maximum(np.abs(x), 1e-3)
        J = np.column_stack([(residual(x[0] + d[0], x[1]) - r) / d[0],
                             (residual(x[0], x[1] + d[1]) - r) / d[1]])
        try:
            step = np.linalg.solve(J, -r)
        except np.linalg.LinAlgError:
            return None
        x = x + step
        if abs(step[0]) < 1e-14 and abs(step[1]) < 1e-14 or \
                np.max(np.abs(residual(*x))) < ANGLE_TOLERANCE:
            break
    return x if np.all(np.isfinite(residual(*x))) else None


def static_postures(ankle, soleus_activation, tibialis_activation) -> list[Posture]:
    """The ankle's static postures for constant activations, sorted by angle (model.md §12).

    Parameters
    ----------
    ankle : Ankle
        The joint.
    soleus_activation, tibialis_activation : float
        Constant activations in [0, 1].

    Returns
    -------
    list of Posture
        Every angle within the joint's span (its range of motion and 45 deg beyond) where the
        torques balance with both muscles at rest, with the muscle lengths, the tendon forces
        and the stability.

    Examples
    --------
    >>> import musclelab as ml
    >>> [(round(p.angle, 4), p.kind) for p in ml.static_postures(ml.Ankle(), 0.3, 0.1)]
    [(0.4445, 'stable')]
    """
    plane = _plane(ankle, soleus_activation, tibialis_activation)
    ls, lt = _lengths(ankle.soleus), _lengths(ankle.tibialis)
    th_s, T_s, F_s = plane.soleus(ls)
    th_t, T_t, F_t = plane.other(lt)
    low, high = ankle.angle_span
    # within the span, and below the force limit (model.md §5)
    ok_s = np.isfinite(th_s) & (th_s >= low) & (th_s <= high) & (F_s < plane.sol.force_limit)
    ok_t = np.isfinite(th_t) & (th_t >= low) & (th_t <= high) & (F_t < plane.ta.force_limit)
    # each curve is kept where it lies in the span; the soleus's runs out at short lengths
    # (its tendon slack, no force): it goes on as zero torque to the span's end
    xs, ys, ls_kept = _extend_slack(th_s[ok_s], T_s[ok_s], ls[ok_s], low, high)
    i, j, u, w = _crossings(xs, ys / 100.0, th_t[ok_t], T_t[ok_t] / 100.0)
    lt_kept = lt[ok_t]
    found = []
    for a, b, fu, fw in zip(i, j, u, w):
        start = (ls_kept[a] + fu * (ls_kept[a + 1] - ls_kept[a]),
                 lt_kept[b] + fw * (lt_kept[b + 1] - lt_kept[b]))
        x = _refine(plane, *start) if np.isfinite(start[0]) else None
        if x is None:  # on the slack tail: the soleus carries no force
            theta = float(xs[a] + fu * (xs[a + 1] - xs[a]))
            x = (np.nan, start[1])
            theta = _tail_angle(plane, start[1], theta)
        else:
            theta = float(plane.soleus(np.array([x[0]]))[0][0])
        if not low <= theta <= high or any(abs(theta - p[0]) < 1e-9 for p in found):
            continue
        found.append((theta, float(x[0]), float(x[1])))
    return [_posture(plane, *item) for item in sorted(found)]


def _extend_slack(theta, torque, LM, low, high):
    """The soleus's curve with a zero-torque tail from its last point to the span's end on
    the side where its unit gets shorter (its length there is NaN: not at rest)."""
    if theta.size == 0:
        return np.array([low, high]), np.zeros(2), np.full(2, np.nan)
    k = int(np.argmax(theta))
    if theta[k] < high and torque[k] < 1e-6 * max(1.0, float(np.max(np.abs(torque)))) \
            and k in (0, theta.size - 1):
        at = 0 if k == 0 else theta.size
        theta, torque, LM = (np.insert(theta, at, high), np.insert(torque, at, 0.0),
                             np.insert(LM, at, np.nan))
    return theta, torque, LM


def _tail_angle(plane, lt, guess):
    """The angle where the other torques alone balance (the soleus slack), by Newton in the
    tibialis's muscle length."""
    x = lt
    with np.errstate(all="ignore"):
        return _tail_newton(plane, x, guess)


def _tail_newton(plane, x, guess):
    for _ in range(NEWTON_ITERATIONS):
        T = plane.other(np.array([x]))[1][0]
        d = 1e-9 * max(abs(x), 1e-3)
        slope = (plane.other(np.array([x + d]))[1][0] - T) / d
        if slope == 0 or not np.isfinite(slope):
            return guess
        x -= T / slope
        if abs(T) < 1e-10:
            break
    return float(plane.other(np.array([x]))[0][0])


def _posture(plane, theta, ls, lt) -> Posture:
    a = plane.ankle
    sol, ta = plane.sol, plane.ta
    if not np.isfinite(ls):  # the soleus slack: as short as its curve goes
        ls = float(_lengths(a.soleus)[0])
    F_s = float(sol.curves.tendon.scalar(float(a.soleus_length(theta)) - ls))
    F_t = float(ta.curves.tendon.scalar(float(a.tibialis_length(theta)) - lt))
    try:
        eig = np.linalg.eigvals(plane.dyn.jacobian([theta, 0.0, ls, lt]))
    except StateOutOfDomain:  # next to the singular region: no linearisation
        eig = np.full(4, np.nan, dtype=complex)
    return Posture(theta, ls, lt, F_s, F_t, bool(np.max(eig.real) < 0.0), eig)


@dataclass(frozen=True)
class HoldingLine:
    """The activation pairs that hold the ankle still at one angle (model.md §12).

    Parameters
    ----------
    angle : float
        theta [rad].
    soleus_activation, tibialis_activation : numpy.ndarray
        The pairs, both in [0, 1], in order of the soleus's activation.
    soleus_force, tibialis_force : numpy.ndarray
        The tendon forces each pair holds [N].
    """

    angle: float
    soleus_activation: np.ndarray
    tibialis_activation: np.ndarray
    soleus_force: np.ndarray
    tibialis_force: np.ndarray

    @property
    def message(self) -> str:
        """What the line says, in words."""
        if self.soleus_activation.size == 0:
            return (f"No pair of activations in [0, 1] holds the ankle at "
                    f"{math.degrees(self.angle):.1f} deg.")
        return (f"{self.soleus_activation.size} activation pairs hold the ankle at "
                f"{math.degrees(self.angle):.1f} deg, from (soleus {self.soleus_activation[0]:.3f}"
                f", tibialis {self.tibialis_activation[0]:.3f}) to "
                f"({self.soleus_activation[-1]:.3f}, {self.tibialis_activation[-1]:.3f}).")


def holding_activations(ankle, angle, *, points: int = 400) -> HoldingLine:
    """The activation pairs that hold the ankle still at ``angle`` (model.md §12).

    Parameters
    ----------
    ankle : Ankle
        The joint.
    angle : float
        theta [rad], within the range of motion and 45 deg beyond.
    points : int
        Soleus muscle lengths tried along its possible range.

    Returns
    -------
    HoldingLine
        The pairs with both activations in [0, 1], in order of the soleus's activation.
    """
    if not isinstance(ankle, Ankle):
        raise ValueError(f"ankle must be an ml.Ankle, got {type(ankle).__name__}")
    low, high = ankle.angle_span
    theta = check_range("angle", angle, low, high, unit="rad")
    if isinstance(points, bool) or not isinstance(points, int) or not 2 <= points <= 100_000:
        raise ValueError(f"points must be a whole number from 2 to 100000, got {points!r}")
    sol_p = ankle.soleus
    dyn = JointDynamics(ankle, ConstantActivation(0.0), ConstantActivation(0.0))
    sol, ta = dyn.muscles
    L_s, L_t = float(ankle.soleus_length(theta)), float(ankle.tibialis_length(theta))
    # the soleus's lengths from its tendon just slack (every shorter one is the same pair:
    # no force, no activation) down to the shortest
    lo = 0.3 * sol_p.min_muscle_length
    hi = min(L_s - sol_p.tendon_slack_length, 2 * sol_p.max_muscle_length)
    if hi <= lo:  # the soleus is slack at any length: one pair at most
        lo = hi = max(min(L_s - sol_p.tendon_slack_length, hi), 1e-6)
    # a fine pass finds the soleus lengths with both activations in [0, 1], the ends of that
    # span are narrowed together, and the line is drawn with ``points`` lengths across it
    def inside(LM):
        return _holding(ankle, sol, ta, theta, L_s, L_t, LM)[-1]

    grid = np.linspace(lo, hi, 20 * points) if hi > lo else np.array([hi])
    keep = inside(grid)
    if keep.any():
        first, last = np.flatnonzero(keep)[[0, -1]]
        ends = grid[[first, last]].copy()
        # the ends with a length outside the span beside them (not the grid's own ends)
        open_ = np.array([first > 0, last < grid.size - 1])
        if open_.any():
            outside = grid[[max(first - 1, 0), min(last + 1, grid.size - 1)]]
            ends[open_] = _edges(inside, outside[open_], ends[open_])
        a, b = ends
        grid = np.linspace(a, b, points) if b > a else np.array([a])
    LM_s, F_s, phi_s, F_t, phi_t, keep = _holding(ankle, sol, ta, theta, L_s, L_t, grid)
    # along the line: in order of the soleus's force (its length falling)
    order = np.argsort(F_s[keep], kind="stable")
    return HoldingLine(theta, phi_s[keep][order], phi_t[keep][order], F_s[keep][order],
                       F_t[keep][order])


def _edges(inside, outside, inner, passes: int = 5, points: int = 64):
    """Each bracket from a length ``outside`` the line's span to one ``inner`` narrowed to the
    span's end: ``points`` lengths across every bracket in one call of ``inside`` per pass
    (each pass shrinks a bracket ``points - 1`` times; five take 2400 grid spacings of a
    soleus's range below 1e-12 m)."""
    out, inn = np.array(outside, dtype=float), np.array(inner, dtype=float)
    x = np.linspace(0.0, 1.0, points)
    rows = np.arange(out.size)
    for _ in range(passes):
        across = out[:, None] + (inn - out)[:, None] * x
        keep = inside(across.ravel()).reshape(across.shape)
        keep[:, -1] = True  # the inner end is inside (rounding aside)
        j = np.argmax(keep, axis=1)  # the first length inside, from the outer end
        out = np.where(j > 0, across[rows, np.maximum(j - 1, 0)], out)
        inn = across[rows, j]
    return inn


def _holding(ankle, sol, ta, theta, L_s, L_t, LM_s):
    """Along soleus lengths ``LM_s``: its force and activation at rest, the tibialis's force
    and activation the torque balance needs, and where both activations are in [0, 1]."""
    F_s = sol.curves.tendon(L_s - LM_s)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        phi_s = (F_s - sol.curves.parallel(LM_s)) / (sol.F0M * sol.curves.force_length(LM_s))
        F_t = (float(ankle.soleus_moment_arm_at(theta)) * F_s + ankle.passive_torque(theta)
               + ankle.gravity_torque(theta)) / float(ankle.tibialis_moment_arm_at(theta))
        LM_t = L_t - ta.curves.tendon.length(F_t)
        phi_t = (F_t - ta.curves.parallel(LM_t)) / (ta.F0M * ta.curves.force_length(LM_t))
    keep = (np.isfinite(phi_s) & np.isfinite(phi_t) & (phi_s >= 0) & (phi_s <= 1)
            & (phi_t >= 0) & (phi_t <= 1) & (F_t >= 0) & (LM_t > 0))
    return LM_s, F_s, phi_s, F_t, phi_t, keep
