"""Following the rigid-tendon model's balance in time (model.md §9).

With the tendon rigid in speed and the total length ``L(t)`` prescribed, the muscle length
solves at each time the balance

    g(L, c, LM) = FT(L - LM) - FPE(LM) - c fL(LM) = 0,    c = phi(t) F0M fV(dL/dt),

the equilibria of model.md §7 with the activation scaled by ``fV``. :func:`follow` solves it
on a grid of times, continuously from a chosen start: Newton's method on many times at once
(:func:`newton`, every time from the stretch's first solution), and where a solution jumps
to another branch or Newton's method fails, the root nearest the last one
(:func:`near_root`) or the one the balance pushes towards (:func:`choose_root`, from the
roots of :func:`musclelab.statics.intersections`). No ODE is integrated: the model has
none where the length is prescribed.
"""

from __future__ import annotations

import numpy as np

from .roots import brentq
from .statics import intersections, muscle_line
from .trajectory import Crossing

#: A balance within this fraction of F0M counts as solved (and as pushing nowhere).
BALANCE_TOLERANCE = 1e-9
class NoBalance(Exception):
    """No solution of the balance at grid index ``index``."""

    def __init__(self, index: int):
        super().__init__(index)
        self.index = index


class Balance:
    """``g(L, c, LM)`` and its slope for one parameter set's curves (vectorised)."""

    def __init__(self, curves):
        self.curves = curves
        self.F0M = curves.parameters.max_isometric_force
        self.resting = curves.parameters.resting_muscle_length

    def value(self, L, c, LM):
        cv = self.curves
        return cv.tendon(L - LM) - cv.parallel(LM) - c * cv.force_length(LM)

    def muscle_side(self, L, c, LM):
        """``(g, M, dM/dLM)``: the balance and the force the muscle side holds,
        ``M = FPE(LM) + c fL(LM)``, with its slope (each curve's value and slope from one
        exponential; :func:`newton` solves ``FT(L - LM) = M`` in the tendon's length)."""
        cv = self.curves
        fL, dfL = cv.force_length.value_and_slope(LM)
        M, dM = c * fL, c * dfL
        if (LM > self.resting).any():  # the parallel element is slack below L0M
            FPE, dFPE = cv.parallel.value_and_slope(LM)
            M, dM = M + FPE, dM + dFPE
        return cv.tendon(L - LM) - M, M, dM

    def scalar(self, L: float, c: float):
        """``g`` at ``(L, c)`` as a function of one muscle length."""
        cv = self.curves
        ft, pe, fl = cv.tendon.scalar, cv.parallel.scalar, cv.force_length.scalar
        return lambda LM: ft(L - LM) - pe(LM) - c * fl(LM)


def choose_root(balance: Balance, load_line, L: float, c: float, ref: float) -> float:
    """The solution at ``(L, c)`` the muscle goes to from ``ref``: in the direction the
    balance pushes it (lengthening where the tendon pulls harder than the muscle holds), the
    nearest; ``ref`` itself inside an interval of rest. Raises :class:`NoBalance` (index -1)
    if there is none."""
    p = balance.curves.parameters
    roots = []
    for e in intersections(load_line, muscle_line(balance.curves, c / balance.F0M), p):
        roots.extend(e.interval if e.interval is not None else (e.muscle_length,))
    if not roots:
        raise NoBalance(-1)
    push = float(balance.value(L, c, np.asarray(ref)))
    if abs(push) <= BALANCE_TOLERANCE * balance.F0M:
        return ref
    ahead = [r for r in roots if (r - ref) * push > 0]
    return min(ahead or roots, key=lambda r: abs(r - ref))


def near_root(balance: Balance, L: float, c: float, ref: float, reach: float) -> float | None:
    """The solution at ``(L, c)`` nearest ``ref`` on the side the balance pushes it to,
    within ``reach`` (a bracket widened from 1 um, then Brent's method); None if there is
    none that near. Robust where Newton's method is not: at the kink of the tendon going
    slack, and where the balance is flat."""
    g = balance.scalar(L, c)
    g_ref = g(ref)
    if abs(g_ref) <= BALANCE_TOLERANCE * balance.F0M:
        return ref
    direction = 1.0 if g_ref > 0.0 else -1.0  # the tendon pulls harder: lengthening
    width = 1e-6
    while width <= reach:
        end = min(max(ref + direction * width, 1e-9), L - 1e-9)
        if g(end) * g_ref <= 0.0:
            lo, hi = sorted((ref, end))
            return brentq(g, lo, hi, xtol=1e-14)
        width *= 2.0
    return None


def newton(balance: Balance, L, c, x, iterations=15):
    """Newton's method on the balance for arrays of times at once: (roots, converged).

    The balance is solved in the tendon's length, ``h(LM) = (L - LM) - LT(M(LM)) = 0`` with
    ``M = FPE + c fL`` the force the muscle side holds and ``LT`` the tendon's inverse: ``h``
    has the sign of ``g`` and no exponential of the tendon in it (a logarithm instead), and
    it is smooth across the tendon's kink, so Newton's method meets its root in a few steps
    from either side where on ``g`` it would creep down the tendon's exponential a
    millimetre per step. Where ``h`` does not fall with the length (the descending limb of
    fL steeper than the tendon), the step is ``h`` itself: the muscle length where the
    tendon would take the force the muscle holds now. Each step is at most a tenth of the
    root's size (so it does not leap to another branch); a step that leaves the bracket of
    the latest iterates of either sign bisects it instead; a zero within
    BALANCE_TOLERANCE F0M is a root, a flat zero (a rest interval) included. Only the
    times not converged yet are iterated on; a time whose balance grew twice running, with
    no root bracketed, is left to the caller's bracket."""
    x = np.array(x, dtype=float)
    L, c = np.asarray(L, dtype=float), np.asarray(c, dtype=float)
    if L.shape != x.shape:
        L = np.broadcast_to(L, x.shape)
    if c.shape != x.shape:
        c = np.broadcast_to(c, x.shape)
    tol = BALANCE_TOLERANCE * balance.F0M
    tendon_length = balance.curves.tendon.length_and_compliance
    done = np.zeros(x.shape, dtype=bool)
    # the times still iterated on (their indices into x; their L, c and current x), and
    # each one's latest iterates where the balance was positive and negative (a bracket)
    active, La, ca, xa = np.arange(x.size), L.ravel(), c.ravel(), x.ravel().copy()
    xp, xn = np.full(xa.size, np.nan), np.full(xa.size, np.nan)
    last, stalls = np.full(xa.size, np.inf), np.zeros(xa.size, dtype=np.int8)
    bracketed = np.zeros(xa.size, dtype=bool)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        for _ in range(iterations):
            gx, M, dM = balance.muscle_side(La, ca, xa)
            size = np.abs(gx)
            close = size <= tol
            stalls = np.where((size >= last) & ~bracketed, stalls + 1, 0)
            far = ~close & (stalls < 2)
            if not far.all():
                done.flat[active[close]] = True
                x.flat[active[~far]] = xa[~far]
                active = active[far]
                if not active.size:
                    break
                La, ca, xa, gx, M, dM, xp, xn, size, stalls = (
                    La[far], ca[far], xa[far], gx[far], M[far], dM[far], xp[far], xn[far],
                    size[far], stalls[far])
            last = size
            LT, compliance = tendon_length(M)
            h = La - xa - LT
            slope = -1.0 - dM * compliance
            step = h / np.where(slope < 0.0, -slope, 1.0)
            cap = 0.1 * xa + 1e-6
            step = np.minimum(np.maximum(step, -cap), cap)  # an infinite step too
            step[np.isnan(step)] = 0.0
            new = np.minimum(np.maximum(xa + step, 1e-9), La - 1e-9)
            # a root between the latest iterates of either sign: a Newton step that leaves
            # that bracket bisects it instead (Newton's method alone can cycle there)
            xp, xn = np.where(gx > 0.0, xa, xp), np.where(gx < 0.0, xa, xn)
            lo, hi = np.fmin(xp, xn), np.fmax(xp, xn)
            bracketed = lo < hi
            outside = bracketed & ((new <= lo) | (new >= hi))
            if outside.any():
                new[outside] = 0.5 * (lo[outside] + hi[outside])
            xa = new
    x.flat[active] = xa
    return x, done


def follow(balance: Balance, L, c, first: float, jump: float, choose, out) -> float:
    """Solve the balance at the times ``L``, ``c`` (arrays of one stretch) into ``out``,
    starting from the solution ``first``: Newton's method on all the stretch's times at once,
    each from ``first`` (in the tendon's length it reaches the roots a stretch drifts to in a
    few steps more, and a step costs the same on a thousand times as on a hundred: a coarse
    pass for better starts costs more than it saves); at the first time whose solution jumps
    by more than ``jump`` (another branch) or does not converge, the solution nearest its
    predecessor (:func:`near_root`, or ``choose(i, ref)`` if none is near), then the rest of
    the stretch at once again from there, unless the next time's solution already follows on from it
    (converged, within ``jump``: the rest, checked time by time, still holds). Returns the
    stretch's last muscle length."""
    out[:], ok = newton(balance, L, c, np.full(L.size, first))
    steps = np.abs(np.diff(np.concatenate([[first], out])))
    bad = np.flatnonzero(~ok | (steps > jump))
    n = L.size
    while bad.size:
        i = int(bad[0])
        ref = first if i == 0 else out[i - 1]
        near = near_root(balance, float(L[i]), float(c[i]), ref, jump)
        out[i] = near if near is not None else choose(i, ref)
        if i + 1 == n:
            break
        if ok[i + 1] and abs(out[i + 1] - out[i]) <= jump:
            bad = bad[bad > i + 1]
            continue
        rest = slice(i + 1, n)
        out[rest], ok[rest] = newton(balance, L[rest], c[rest], np.full(n - i - 1, out[i]))
        steps = np.abs(np.diff(out[i:]))
        bad = i + 1 + np.flatnonzero(~ok[rest] | (steps > jump))
    keep_tendon_length_at_rest(balance, L, c, out)
    return float(out[-1])


def keep_tendon_length_at_rest(balance: Balance, L, c, out) -> None:
    """Where every force of the balance is below BALANCE_TOLERANCE F0M (a rest interval: a
    slack tendon, no active force), any muscle length there solves it; the model's own
    assumption picks one, a tendon rigid in speed: its length stays what it was at the rest
    interval's first time, ``LM = L - LT`` (the muscle moves with ``L``), wherever that is
    still a solution. ``out`` (the solutions at the times ``L``, ``c``) is changed in place."""
    cv, tol = balance.curves, BALANCE_TOLERANCE * balance.F0M
    with np.errstate(over="ignore", invalid="ignore"):
        rest = ((cv.tendon(L - out) <= tol) & (cv.parallel(out) <= tol)
                & (np.abs(c * cv.force_length(out)) <= tol))
    if not rest[1:].any():
        return
    # each rest time's anchor: the first time of its interval
    first = rest & ~np.concatenate([[False], rest[:-1]])
    anchor = np.maximum.accumulate(np.where(first, np.arange(out.size), 0))
    idx = np.flatnonzero(rest)
    LT = L[anchor[idx]] - out[anchor[idx]]
    moved = L[idx] - LT
    with np.errstate(over="ignore", invalid="ignore"):
        solves = np.abs(balance.value(L[idx], c[idx], moved)) <= tol
    out[idx[solves]] = moved[solves]


def sign_crossings(t, values: dict) -> list[Crossing]:
    """Sign changes of kink functions' ``values`` (name -> array along the times ``t``), at
    linearly interpolated times (a function exactly at zero at the start counts as crossed
    towards its first sign, as the integrator counts it)."""
    out = []
    for name, v in values.items():
        signs = np.sign(v)
        nonzero = np.flatnonzero(signs)
        if nonzero.size == 0:
            continue
        if nonzero[0] > 0:
            out.append(Crossing(name, float(t[0]), int(signs[nonzero[0]])))
        change = np.flatnonzero(signs[nonzero[:-1]] != signs[nonzero[1:]])
        for j, k in zip(nonzero[change], nonzero[change + 1]):
            frac = v[j] / (v[j] - v[k])
            out.append(Crossing(name, float(t[j] + frac * (t[k] - t[j])), int(signs[k])))
    return sorted(out, key=lambda c: c.time)
