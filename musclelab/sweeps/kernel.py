""":func:`integrate_lanes`: :func:`musclelab.integrator.integrate` on many lanes at once.

Each lane is the scalar integrator's run, decision for decision: its own step size and error
control (Dormand–Prince 5(4), Radau IIA where the stiffness switch says so, with full Newton
iterations: the state is one number per lane, so each iteration is a 3×3 solve per lane), its
own kinks (no step straddles one: the step is redone onto it) and stops. The lanes advance
together in numpy, one attempted step per lane per pass; a lane leaves the passes when it ends.
The constants and the order of the operations are :mod:`musclelab.integrator`'s, so a lane
ends where :func:`musclelab.simulate` ends the same run, to rounding
(``tests/test_sweep.py``).

Covered: a held length or a constant load, an activation with breakpoints (a step, a ramp:
each lane's segments end there and start afresh); the
kinks and stops of :class:`~.model.LaneModel`, linear in the state.
"""

from __future__ import annotations

import numpy as np

from ..formulations.base import CHANGE_WINDOW_SIGMAS, MAX_CHANGE_SIGMAS
from ..integrator.crossings import PEAK_XTOL, PROBE_SPACING, PROBES
from ..integrator.driver import KINK_PASSES, MAX_FACTOR, MAX_STEPS, MIN_FACTOR, SAFETY
from ..integrator.radau import MAX_FACTOR as R_MAX_FACTOR
from ..integrator.radau import MAX_ITERATIONS
from ..integrator.radau import MIN_FACTOR as R_MIN_FACTOR
from ..integrator.radau import SAFETY as R_SAFETY
from ..integrator.steps import START_FRACTION
from ..integrator.stiffness import (
    NONSTIFF_BOUND,
    NONSTIFF_RESET,
    NONSTIFF_STEPS,
    STIFF_BOUND,
    STIFF_STEPS,
)
from ..integrator.tableaux import (
    A2,
    A3,
    A4,
    A5,
    A6,
    DENSE_P,
    RADAU_A,
    RADAU_C,
    RADAU_E,
    RADAU_GAMMA,
    RADAU_P,
    B,
    C,
    E,
)
from ..roots import GOLDEN
from ..trajectory import StopReason

_EPS = 2.220446049250313e-16
#: Why a lane ended: codes of the ``reason`` array (TAIL: left to the scalar integrator;
#: REFUSED: its loading after its switch cannot start where the loading before left it).
COMPLETED, DOMAIN, STOPPED, MAX, TAIL, REFUSED = 0, 1, 2, 3, 4, 5
#: When this few lanes are left, a pass costs more than running them one by one: the kernel
#: leaves them (reason TAIL) to :func:`musclelab.simulate`.
TAIL_LANES = 8
#: How a step attempt failed: none, Newton did not converge, the state left the domain (SKIP:
#: the lane had ended, its attempt is ignored).
OK, NO_CONVERGENCE, OUT, SKIP = 0, 1, 2, 3
#: The passes gather the active lanes afresh when fewer than this fraction of those they run
#: on are active.
COMPACT = 0.7


class LaneEnd:
    """Where each lane ended: ``t``, ``y``, ``f`` (the right-hand side there), ``reason``
    (:data:`COMPLETED`, :data:`DOMAIN`, :data:`STOPPED` by stop ``stop``, :data:`MAX` steps,
    :data:`TAIL`, :data:`REFUSED`), ``steps``, ``n_rhs``, ``near`` (some stage of an accepted
    step had a speed within ``near_speed`` vmax of -vmax) and the accepted steps (``log``:
    lane, start, length, start state, four dense coefficients) where asked for. The lanes
    that reached their switch (``switched``) have the end of the run before it as ``first``
    (a LaneEnd whose ``reason`` is :data:`COMPLETED`; ``t``, ``y``, ``f``, ``steps``,
    ``n_rhs`` and ``near`` there), and those counts after it here."""

    def __init__(self, t, y, f, reason, stop, steps, n_rhs, near, log, switched=None,
                 first=None):
        self.t, self.y, self.f, self.reason, self.stop = t, y, f, reason, stop
        self.steps, self.n_rhs, self.near, self.log = steps, n_rhs, near, log
        self.switched, self.first = switched, first

    def stop_reason(self, i: int, stop_reasons) -> StopReason:
        """Lane ``i``'s :class:`~musclelab.trajectory.StopReason` (``stop_reasons[k]``: the
        reason of stop ``k``)."""
        code = self.reason[i]
        if code == COMPLETED:
            return StopReason.COMPLETED
        if code == MAX:
            return StopReason.MAX_STEPS
        if code == DOMAIN:
            return StopReason.DOMAIN
        return stop_reasons[self.stop[i]]


def _dopri(m, t, y, h, k1, rtol, atol):
    """Dormand–Prince steps of the lanes of ``m`` (:func:`~musclelab.integrator.steps.
    dopri_step`): stages, new state, scaled error, ``h |df/dy|`` and the ``bad`` flags."""
    k2, b2 = m.rhs(t + C[1] * h, y + h * A2[0] * k1)
    k3, b3 = m.rhs(t + C[2] * h, y + h * (A3[0] * k1 + A3[1] * k2))
    k4, b4 = m.rhs(t + C[3] * h, y + h * (A4[0] * k1 + A4[1] * k2 + A4[2] * k3))
    k5, b5 = m.rhs(t + C[4] * h, y + h * (A5[0] * k1 + A5[1] * k2 + A5[2] * k3 + A5[3] * k4))
    y6 = y + h * (A6[0] * k1 + A6[1] * k2 + A6[2] * k3 + A6[3] * k4 + A6[4] * k5)
    k6, b6 = m.rhs(t + h, y6)
    y_new = y + h * (B[0] * k1 + B[2] * k3 + B[3] * k4 + B[4] * k5 + B[5] * k6)
    k7, b7 = m.rhs(t + h, y_new)
    err_abs = h * (E[0] * k1 + E[2] * k3 + E[3] * k4 + E[4] * k5 + E[5] * k6 + E[6] * k7)
    scale = atol + rtol * np.maximum(np.abs(y), np.abs(y_new))
    dy = y_new - y6
    safe = np.where(dy != 0.0, dy, 1.0)
    h_lambda = np.where(dy != 0.0, np.abs(h * (k7 - k6) / safe), 0.0)
    bad = b2 | b3 | b4 | b5 | b6 | b7
    return (k1, k2, k3, k4, k5, k6, k7), y_new, np.abs(err_abs) / scale, h_lambda, bad


def _dense(k):
    """Dormand–Prince dense coefficients of stages ``k`` (:func:`~musclelab.integrator.
    steps.dense_coefficients`)."""
    k1, _, k3, k4, k5, k6, k7 = k
    P1, P3, P4, P5, P6, P7 = (DENSE_P[i] for i in (0, 2, 3, 4, 5, 6))
    return tuple(k1 * P1[j] + k3 * P3[j] + k4 * P4[j] + k5 * P5[j] + k6 * P6[j] + k7 * P7[j]
                 for j in range(4))


def _dense_value(y0, h, q, x):
    return y0 + h * x * (q[0] + x * (q[1] + x * (q[2] + x * q[3])))


def _locate(c0, c1, t0, y0, h, q, s_old, x_hi, before):
    """The fraction x in (0, x_hi] (``x_hi`` per lane, or one for all) of each lane's step
    where ``g = c0 + c1 y`` leaves the sign ``s_old`` on the dense output, to the bracket of
    :func:`~musclelab.integrator.crossings.locate` (``(hi - lo) |h| < 1e-14 max(1, |t0|)``):
    the first fraction past the crossing, or where ``before`` (per lane, or one for all) the
    last one still inside.

    Newton's method on the polynomial ``g(x)`` inside a bracket kept by the signs (a step
    outside it bisects); once a step is below the tolerance the bracket is closed around the
    iterate by two evaluations. Where it is not closed within 60 evaluations, the bracket so
    far is taken (as the scalar search does after its 60 iterations)."""
    n = len(c0)
    lo = np.zeros(n)
    hi = np.array(np.broadcast_to(np.asarray(x_hi, dtype=float), (n,)))
    g_lo = c0 + c1 * y0
    g_hi = c0 + c1 * _dense_value(y0, h, q, hi)
    at_zero = g_lo == 0.0
    positive_old = s_old > 0
    tol = 1e-14 * np.maximum(1.0, np.abs(t0)) / np.abs(h)
    delta = 0.45 * tol
    same = g_hi != g_lo
    x = np.where(same, (lo * g_hi - hi * g_lo) / np.where(same, g_hi - g_lo, 1.0),
                 0.5 * (lo + hi))
    x = np.where((lo < x) & (x < hi), x, 0.5 * (lo + hi))
    # the lanes still searching, their numbers gathered once and narrowed as they finish
    r = np.flatnonzero(~at_zero & ~(hi - lo < tol))
    xr, lo_r, hi_r, tol_r, delta_r = x[r], lo[r], hi[r], tol[r], delta[r]
    c0r, c1r, y0r, hr, pos_r = c0[r], c1[r], y0[r], h[r], positive_old[r]
    b0, b1, b2, b3 = (part[r] for part in q)
    for _ in range(60):
        if r.size == 0:
            break
        poly = b0 + xr * (b1 + xr * (b2 + xr * b3))
        gx = c0r + c1r * (y0r + hr * xr * poly)
        slope = c1r * hr * (b0 + xr * (2.0 * b1 + xr * (3.0 * b2 + xr * 4.0 * b3)))
        inside = ((gx > 0) == pos_r) & (gx != 0.0)
        lo_r = np.where(inside, xr, lo_r)
        hi_r = np.where(inside, hi_r, xr)
        step = np.where(slope != 0.0, gx / np.where(slope != 0.0, slope, 1.0), np.inf)
        root = xr - step
        small = np.abs(step) < delta_r
        nxt = np.where((lo_r < root) & (root < hi_r), root, 0.5 * (lo_r + hi_r))
        # a step below the tolerance: close the bracket around Newton's root
        c = np.flatnonzero(small & ~(hi_r - lo_r < tol_r))
        if c.size:
            qc = (b0[c], b1[c], b2[c], b3[c])
            lo_c, hi_c = lo_r[c], hi_r[c]
            for probe in (root[c] - delta_r[c], root[c] + delta_r[c]):
                probe = np.clip(probe, lo_c, hi_c)
                gp = c0r[c] + c1r[c] * _dense_value(y0r[c], hr[c], qc, probe)
                keep = ((gp > 0) == pos_r[c]) & (gp != 0.0)
                lo_c = np.where(keep, np.maximum(lo_c, probe), lo_c)
                hi_c = np.where(keep, hi_c, np.minimum(hi_c, probe))
            lo_r[c], hi_r[c] = lo_c, hi_c
        closed = hi_r - lo_r < tol_r
        xr = nxt
        if closed.any():
            lo[r[closed]], hi[r[closed]] = lo_r[closed], hi_r[closed]
            go = ~closed
            r, xr, lo_r, hi_r, tol_r, delta_r = r[go], xr[go], lo_r[go], hi_r[go], tol_r[go], \
                delta_r[go]
            c0r, c1r, y0r, hr, pos_r = c0r[go], c1r[go], y0r[go], hr[go], pos_r[go]
            b0, b1, b2, b3 = b0[go], b1[go], b2[go], b3[go]
    lo[r], hi[r] = lo_r, hi_r  # those the 60 evaluations left open
    return np.where(at_zero, 0.0, np.where(before, lo, hi))


class _Radau:
    """The :class:`~musclelab.integrator.radau.Radau` state of every lane, and its steps on
    a subset of lanes."""

    def __init__(self, n, rtol, atol):
        self.rtol, self.atol = rtol, atol
        self.newton_tol = max(10.0 * _EPS / rtol, min(0.03, rtol**0.5))
        self.iterations = np.zeros(n, dtype=np.int64)
        self.eta = np.ones(n)
        self.has_last = np.zeros(n, bool)
        self.last_t = np.full(n, np.nan)
        self.last_h = np.ones(n)
        self.last_y = np.zeros(n)
        self.last_q = np.zeros((3, n))
        self.h_old = np.full(n, np.nan)  # NaN: None
        self.err_old = np.full(n, np.nan)
        self.refine = np.ones(n, bool)
        self.j0_t = np.full(n, np.nan)
        self.j0_y = np.full(n, np.nan)
        self.j0 = np.zeros(n)
        # the step last tried: (h, y, q) per lane
        self.try_h = np.ones(n)
        self.try_y = np.zeros(n)
        self.try_q = np.zeros((3, n))

    def step(self, m, idx, t, y, h, f0):
        """Radau IIA steps of lanes ``idx`` (model ``m`` of those lanes): status
        (:data:`OK`, :data:`NO_CONVERGENCE`, :data:`OUT`), new state, scaled error, dense
        coefficients, ``h |df/dy|``, ``f(t + h, y_new)`` and evaluations per lane."""
        (a11, a12, a13), (a21, a22, a23), (a31, a32, a33) = RADAU_A
        c1, c2, _ = RADAU_C
        n = len(idx)
        t1, t2, t3 = t + c1 * h, t + c2 * h, t + h
        fresh = ~self.has_last[idx] | (self.last_t[idx] != t)
        if fresh.any():
            fi = idx[fresh]
            self.h_old[fi] = np.nan
            self.err_old[fi] = np.nan
            self.refine[fi] = True
        # the iterations' start: the last step's polynomial extrapolated, or Euler's
        h0, y0 = self.last_h[idx], self.last_y[idx]
        q0, q1, q2 = self.last_q[0, idx], self.last_q[1, idx], self.last_q[2, idx]
        starts = []
        for c in (c1, c2, 1.0):
            x = 1.0 + c * h / h0
            starts.append(np.where(fresh, c * h * f0, y0 + h0 * x * (q0 + x * (q1 + x * q2)) - y))
        z1, z2, z3 = starts
        scale = self.atol + self.rtol * np.abs(y)
        tol = self.newton_tol
        eta = np.maximum(self.eta[idx], _EPS) ** 0.8
        old = np.full(n, np.nan)
        calls = np.zeros(n, dtype=np.int64)
        converged = np.zeros(n, bool)
        running = np.ones(n, bool)
        iterations = np.zeros(n, dtype=np.int64)
        for _ in range(MAX_ITERATIONS):
            r = np.flatnonzero(running)
            if r.size == 0:
                break
            iterations[r] += 1
            mr = m.take(r) if r.size < n else m
            yr, hr = y[r], h[r]
            z1r, z2r, z3r = z1[r], z2[r], z3[r]
            F1, J1, bad1 = mr.rhs_and_slope(t1[r], yr + z1r)
            F2, J2, bad2 = mr.rhs_and_slope(t2[r], yr + z2r)
            F3, J3, bad3 = mr.rhs_and_slope(t3[r], yr + z3r)
            bad = bad1 | bad2 | bad3
            calls[r] += np.where(bad, 0, 3)
            hJ1, hJ2, hJ3 = hr * J1, hr * J2, hr * J3
            r1 = hr * (a11 * F1 + a12 * F2 + a13 * F3) - z1r
            r2 = hr * (a21 * F1 + a22 * F2 + a23 * F3) - z2r
            r3 = hr * (a31 * F1 + a32 * F2 + a33 * F3) - z3r
            m11, m12, m13 = 1.0 - a11 * hJ1, -a12 * hJ2, -a13 * hJ3
            m21, m22, m23 = -a21 * hJ1, 1.0 - a22 * hJ2, -a23 * hJ3
            m31, m32, m33 = -a31 * hJ1, -a32 * hJ2, 1.0 - a33 * hJ3
            d11, d12, d13 = m22 * m33 - m23 * m32, m23 * m31 - m21 * m33, m21 * m32 - m22 * m31
            det = m11 * d11 + m12 * d12 + m13 * d13
            bad |= det == 0.0
            inv = 1.0 / np.where(det == 0.0, 1.0, det)
            d1 = (d11 * r1 + (m13 * m32 - m12 * m33) * r2 + (m12 * m23 - m13 * m22) * r3) * inv
            d2 = (d12 * r1 + (m11 * m33 - m13 * m31) * r2 + (m13 * m21 - m11 * m23) * r3) * inv
            d3 = (d13 * r1 + (m12 * m31 - m11 * m32) * r2 + (m11 * m22 - m12 * m21) * r3) * inv
            size = np.sqrt((d1 * d1 + d2 * d2 + d3 * d3) / 3.0) / scale[r]
            old_r = old[r]
            has_old = ~np.isnan(old_r)
            theta = size / np.where(has_old, old_r, 1.0)
            diverging = has_old & ~(theta < 0.99)
            eta_r = np.where(has_old & ~diverging, theta / (1.0 - theta), eta[r])
            stop_bad = bad | diverging  # the iterations failed: break, not converged
            go = ~stop_bad
            eta[r] = np.where(bad, eta[r], eta_r)
            z1[r] = np.where(go, z1r + d1, z1r)
            z2[r] = np.where(go, z2r + d2, z2r)
            z3[r] = np.where(go, z3r + d3, z3r)
            done = go & ((eta_r * size <= tol) | (size == 0.0))
            converged[r] = done
            old[r] = np.maximum(size, _EPS)
            running[r] = go & ~done
        self.iterations[idx] = iterations
        self.eta[idx] = eta
        status = np.where(converged, OK, NO_CONVERGENCE)
        y_new = y + z3
        # the derivative at the step's start, cached per lane
        cached = (self.j0_t[idx] == t) & (self.j0_y[idx] == y)
        J0 = self.j0[idx].copy()
        need = converged & ~cached
        if need.any():
            w = np.flatnonzero(need)
            _, J, bad = m.take(w).rhs_and_slope(t[w], y[w])
            J0[w] = J
            status[w[bad]] = OUT
            good = w[~bad]
            self.j0_t[idx[good]], self.j0_y[idx[good]], self.j0[idx[good]] = \
                t[good], y[good], J[~bad]
        e1, e2, e3 = RADAU_E
        ze = (e1 * z1 + e2 * z2 + e3 * z3) / h
        pivot = 1.0 / (RADAU_GAMMA / h - J0)
        err_abs = (f0 + ze) * pivot
        scale = self.atol + self.rtol * np.maximum(np.abs(y), np.abs(y_new))
        err = np.abs(err_abs) / scale
        refine = (status == OK) & (err > 1.0) & self.refine[idx]
        if refine.any():
            w = np.flatnonzero(refine)
            fr, bad = m.take(w).rhs(t[w], y[w] + err_abs[w])
            err[w] = np.where(bad, err[w], np.abs((fr + ze[w]) * pivot[w]) / scale[w])
            calls[w] += 1
        (p11, p12, p13), (p21, p22, p23), (p31, p32, p33) = RADAU_P
        inv_h = 1.0 / h
        q = ((z1 * p11 + z2 * p21 + z3 * p31) * inv_h, (z1 * p12 + z2 * p22 + z3 * p32) * inv_h,
             (z1 * p13 + z2 * p23 + z3 * p33) * inv_h)
        f1 = np.zeros(n)
        ok = status == OK
        if ok.any():
            w = np.flatnonzero(ok)
            fw, bad = m.take(w).rhs(t3[w], y_new[w])
            f1[w] = fw
            status[w[bad]] = OUT
            calls[w] += 1
        gap = 0.5 * h * (q[0] + 0.5 * (q[1] + 0.5 * q[2])) - 0.5 * z3 - 0.125 * h * (f0 - f1)
        err = np.maximum(err, np.abs(gap) / scale)
        tried = idx[status == OK]
        sel = status == OK
        self.try_h[tried], self.try_y[tried] = h[sel], y[sel]
        for j in range(3):
            self.try_q[j, tried] = q[j][sel]
        return status, y_new, err, (*q, np.zeros(n)), h * np.abs(J0), f1, calls

    def accepted(self, idx, t_end, err):
        """Lanes ``idx`` accepted their last tried step, ending at ``t_end``: the next
        step's length over its own (:meth:`~musclelab.integrator.radau.Radau.accepted`)."""
        h, y = self.try_h[idx], self.try_y[idx]
        quot = self._quotient(idx, err)
        h_old, err_old = self.h_old[idx], self.err_old[idx]
        has = ~np.isnan(h_old)
        predicted = (np.where(has, h_old, 1.0) / h) * \
            (err * err / np.where(has, err_old, 1.0)) ** 0.25 / R_SAFETY
        quot = np.where(has, np.maximum(quot, np.maximum(1.0 / R_MAX_FACTOR,
                                                         np.minimum(1.0 / R_MIN_FACTOR,
                                                                    predicted))), quot)
        self.has_last[idx] = True
        self.last_t[idx], self.last_h[idx], self.last_y[idx] = t_end, h, y
        self.last_q[:, idx] = self.try_q[:, idx]
        self.h_old[idx], self.err_old[idx] = h, np.maximum(1e-2, err)
        self.refine[idx] = False
        return 1.0 / quot

    def rejected(self, idx, err):
        """Lanes ``idx`` retry their step with the scaled error ``err`` (NaN: Newton
        failed): the retried step's length over its own."""
        self.refine[idx] = True
        return np.where(np.isnan(err), 0.5, 1.0 / self._quotient(idx, np.nan_to_num(err)))

    def _quotient(self, idx, err):
        it = self.iterations[idx]
        safety = np.minimum(R_SAFETY, R_SAFETY * (1 + 2 * MAX_ITERATIONS)
                            / (it + 2 * MAX_ITERATIONS))
        return np.maximum(1.0 / R_MAX_FACTOR, np.minimum(1.0 / R_MIN_FACTOR,
                                                         err**0.25 / safety))

    def restart(self, idx):
        self.eta[idx] = 1.0
        self.has_last[idx] = False
        self.h_old[idx] = np.nan
        self.err_old[idx] = np.nan
        self.refine[idx] = True


def _initial_step(m, t, y, f0, span, rtol, atol):
    """:func:`~musclelab.integrator.steps.initial_step` on every lane."""
    scale = atol + rtol * np.abs(y)
    d0, d1 = np.abs(y) / scale, np.abs(f0) / scale
    h0 = np.where((d0 < 1e-5) | (d1 < 1e-5), 1e-6, 0.01 * d0 / np.where(d1 > 0, d1, 1.0))
    h0 = np.minimum(h0, span)
    f1, bad = m.rhs(t + h0, y + h0 * f0)
    d2 = np.abs(f1 - f0) / scale / h0
    flat = (d1 <= 1e-15) & (d2 <= 1e-15)
    h1 = np.where(flat, np.maximum(1e-6, h0 * 1e-3),
                  (0.01 / np.where(flat, 1.0, np.maximum(d1, d2))) ** 0.2)
    return np.where(bad, h0 * 0.01, np.minimum(START_FRACTION * np.minimum(100 * h0, h1), span))


def integrate_lanes(model, t_start, y_start, t_stop, *, breaks=None, switch=None,
                    switched=None, rtol=1e-7, atol=1e-10, keep_log=False, near_speed=0.02,
                    tail=None) -> LaneEnd:
    """Integrate ``dLM/dt = f`` of every lane of ``model`` from ``t_start`` to ``t_stop``
    (arrays), as :func:`musclelab.integrator.integrate` integrates each (the kinks and stops
    of the model; ``breaks``, shape ``(n, k)``, the times inside the run where a lane's
    activation may jump, inf for none: its segments end there and start afresh). Once
    ``tail`` lanes or fewer are left, they end with the
    reason :data:`TAIL` (their runs are left to the scalar integrator; default
    :data:`TAIL_LANES`).

    A lane with a ``switch`` time (inf: none) before its ``t_stop`` changes its loading
    there: from then on it is its lane of the model ``switched`` (its constants, kinks and
    stops), integrated as a new run from where the first left it (the phases of
    :func:`musclelab.simulate`, each its own call of the scalar integrator). Where the
    right-hand side of ``switched`` is not defined there, the lane ends with the reason
    :data:`REFUSED`. ``model`` is changed in place, lane by lane, at the switches."""
    tail = TAIL_LANES if tail is None else tail
    with np.errstate(all="ignore"):
        t_stop = np.asarray(t_stop, float)
        if breaks is None:
            breaks = np.full((t_stop.size, 0), np.inf)
        switch = np.full(t_stop.size, np.inf) if switch is None else \
            np.asarray(switch, float)
        return _integrate(model, np.asarray(t_start, float).copy(),
                          np.asarray(y_start, float).copy(), t_stop, np.asarray(breaks, float),
                          switch, switched, rtol, atol, keep_log, near_speed, tail)


def _phase_end(seg_end, switch, t_stop):
    """The end of the phase (before or after its switch) of a lane's segment ending at
    ``seg_end``."""
    return np.where(seg_end <= switch, np.minimum(switch, t_stop), t_stop)


def _left(seg_end, final):
    """Where a segment ending at ``seg_end`` evaluates its inputs at the latest
    (:func:`musclelab.integrator.driver._left_of`): just left of a breakpoint, anywhere
    (inf) in the last segment."""
    return np.where(seg_end < final, seg_end - 1e-12 * np.maximum(1.0, np.abs(seg_end)),
                    np.inf)


class _State:
    """Every lane's integrator state (arrays of length n): time, state, last stage, step,
    the stiffness switch, the kinks' signs, a redo in progress, how it ended."""

    def __init__(self, model, t, y, t_stop, breaks, switch, switched, rtol, atol, keep_log,
                 near_speed):
        n = len(model)
        self.model, self.t, self.y, self.t_stop = model, t, y, t_stop
        # the ends of each lane's segments: its breakpoints inside the run and its switch
        # (a breakpoint at the switch is the switch: the run after it starts afresh), then
        # its end
        switch = np.where((switch > t) & (switch < t_stop), switch, np.inf)
        self.switch, self.switched = switch, switched
        inside = (breaks > t[:, None]) & (breaks < t_stop[:, None]) & (breaks != switch[:, None])
        self.ends = np.sort(np.concatenate([np.where(inside, breaks, t_stop[:, None]),
                                            np.minimum(switch, t_stop)[:, None],
                                            t_stop[:, None]], axis=1), axis=1)
        self.segment = np.zeros(n, dtype=np.int64)
        self.seg_end = self.ends[:, 0].copy()
        self.clamp = _left(self.seg_end, _phase_end(self.seg_end, switch, t_stop))
        model.clamp = self.clamp.copy()
        self.rtol, self.atol, self.near_speed = rtol, atol, near_speed
        self.kc0, self.kc1 = model.kinks
        self.sc0, self.sc1, self.smargin = model.stops
        self.reason = np.full(n, COMPLETED, dtype=np.int8)
        self.stop_of = np.full(n, -1, dtype=np.int64)
        self.steps = np.zeros(n, dtype=np.int64)
        self.n_rhs = np.zeros(n, dtype=np.int64)
        self.k1, self.h = np.zeros(n), np.zeros(n)
        self.near = np.zeros(n, bool)
        self.signs = np.zeros(self.kc0.shape, dtype=np.int8)
        self.radau = _Radau(n, rtol, atol)
        self.stiff = np.zeros(n, bool)
        self.count = np.zeros(n, dtype=np.int64)
        self.calm = np.zeros(n, dtype=np.int64)
        self.active = t < t_stop
        # a step being redone onto a kink or a stop (driver._redo_short, one pass a redo):
        # the kink (NO_REDO: none; -1: a stop, ``redo_stop``), the passes so far, and the
        # fraction and length of the step that crossed it
        self.redo_kink = np.full(n, NO_REDO, dtype=np.int64)
        self.redo_stop = np.full(n, -1, dtype=np.int64)
        self.redo_pass = np.zeros(n, dtype=np.int64)
        self.redo_x = np.zeros(n)
        self.redo_h = np.zeros(n)
        self.log = [] if keep_log else None
        # the end of the run before the switch, of the lanes that reached it
        self.is_switched = np.zeros(n, bool)
        self.first = None
        self.retake = False  # the passes' model is stale: a lane has switched
        _start(self, np.arange(n), model, DOMAIN, np.minimum(switch, t_stop) - t)


def _start(z, lanes, m, refused, span):
    """A run of ``lanes`` (their model ``m``) started from their state: the right-hand side
    there (where it is not defined, the lane ends with the reason ``refused``), whether it
    is near -vmax, the kinks' signs (0: unknown until a step leaves zero), Radau IIA and the
    stiffness switch afresh, the first step over ``span`` and the counts of a new run."""
    t, y = z.t[lanes], z.y[lanes]
    f, bad = m.rhs(t, y)
    z.k1[lanes] = f
    z.steps[lanes] = 0
    z.n_rhs[lanes] = 2  # here and the first step's estimate
    z.near[lanes] = ~bad & (f + m.vmax < z.near_speed * m.vmax)
    z.reason[lanes[bad]] = refused
    z.active[lanes[bad]] = False
    _set_rows(z.signs, lanes, np.sign(_rows(z.kc0, lanes) + _rows(z.kc1, lanes)
                                      * y[:, None]).astype(np.int8))
    z.radau.restart(lanes)
    z.radau.j0_t[lanes] = np.nan
    z.stiff[lanes] = False
    z.count[lanes] = 0
    z.calm[lanes] = 0
    z.h[lanes] = _initial_step(m, t, y, f, span, z.rtol, z.atol)


#: ``redo_kink`` of a lane not redoing a step.
NO_REDO = -2


def _integrate(model, t, y, t_stop, breaks, switch, switched, rtol, atol, keep_log,
               near_speed, tail):
    n = len(model)
    z = _State(model, t, y, t_stop, breaks, switch, switched, rtol, atol, keep_log,
               near_speed)
    segmented = breaks.shape[1] > 0 and bool(np.isfinite(breaks).any())
    active, reason, steps, h, radau = z.active, z.reason, z.steps, z.h, z.radau
    # the passes run on the lanes of ``cur`` (the active ones and a few that have ended since
    # it was taken: their attempts are computed and ignored), taken afresh only when fewer
    # than COMPACT of them are active: a gather of every constant costs more than a pass
    # over some ended lanes
    cur, m = np.arange(n), model
    while True:
        live = active[cur]
        count_live = int(np.count_nonzero(live))
        if count_live == 0:
            break
        if count_live <= tail:
            ending = cur[live]
            reason[ending] = TAIL
            active[ending] = False
            break
        over = live & (steps[cur] >= MAX_STEPS) & (z.redo_kink[cur] == NO_REDO)
        if over.any():
            reason[cur[over]] = MAX
            active[cur[over]] = False
            live &= ~over
            count_live = int(np.count_nonzero(live))
            if count_live == 0:
                break
        if count_live < COMPACT * cur.size or z.retake:
            cur = cur[live]
            m = model.take(cur)
            live = np.ones(cur.size, bool)
            z.retake = False
        idx = cur
        if segmented:
            m.clamp = z.clamp[idx]
        ti, yi, k1i, seg_end = t[idx], y[idx], z.k1[idx], z.seg_end[idx]
        rd = live & (z.redo_kink[idx] != NO_REDO)
        hi = np.minimum(h[idx], seg_end - ti)
        hi = np.where(seg_end - (ti + hi) < 1e-12 * np.maximum(1.0, np.abs(seg_end)),
                      seg_end - ti, hi)
        hi = np.where(rd, h[idx], hi)  # a redo's length, as it was cut
        st = z.stiff[idx] & live
        a = _attempt(m, radau, idx, st, ti, yi, hi, k1i, rtol, atol)
        status = np.where(live, a[0], SKIP)
        y_new, err, q, k, hj, hl, f1, calls = a[1:]
        # the state's change in a step read as an error, as integrate(max_change=...) does
        sigma = 1.0 / np.sqrt(2.0 * m.inv_two_var)  # m: the lanes of idx
        cap, half = MAX_CHANGE_SIGMAS * sigma, CHANGE_WINDOW_SIGMAS * sigma
        with np.errstate(invalid="ignore"):
            change = np.abs(y_new - yi)
            near = (np.minimum(yi, y_new) <= m.mu + half) & (np.maximum(yi, y_new) >= m.mu - half)
            over = live & (status == OK) & (change > cap) & near
        if over.any():
            err = np.where(over, np.maximum(err, change / cap), err)
        z.n_rhs[idx] += np.where(live, calls, 0)
        normal = live & ~rd
        _failed_or_rejected(z, idx, normal, status, err, hi, hl, ti, st)
        # a redo whose step fails: the crossing step is retried at half the fraction
        rfail = np.flatnonzero(rd & (status != OK))
        if rfail.size:
            lf = idx[rfail]
            h[lf] = 0.5 * z.redo_x[lf] * z.redo_h[lf]
            z.redo_kink[lf] = NO_REDO
        fine = (status == OK) & live
        if fine.any():  # the lanes whose speed came near -vmax in a stage of a step
            w = np.flatnonzero(fine)
            lo = np.minimum(k1i[w], f1[w])
            if k is not None:
                for kj in k[1:6]:
                    lo = np.minimum(lo, kj[w])
            vm = m.vmax[w]
            z.near[idx[w]] |= lo + vm < near_speed * vm
        good = np.flatnonzero(fine & ~rd & (err <= 1.0))
        redone = np.flatnonzero(fine & rd)
        attempt = (ti, yi, hi, seg_end, y_new, err, q, k, hj, hl, f1, st)
        if good.size:
            _after(z, m, idx, good, attempt)
        if redone.size:
            _redone(z, idx, redone, attempt)
    log = z.log
    if keep_log and log:
        log = tuple(np.concatenate(part) for part in zip(*log))
    return LaneEnd(t, y, z.k1, reason, z.stop_of, steps, z.n_rhs, z.near, log,
                   z.is_switched, z.first)


def _failed_or_rejected(z, idx, normal, status, err, hi, hl, ti, st):
    """Attempts of ``normal`` lanes (not redoing a step) that failed (shorter: Newton did not
    converge, or the state left the domain) or were rejected on their error; a step below
    1e-12 s ends the lane at the domain's edge."""
    radau, h = z.radau, z.h
    new_h = hi.copy()
    failed_nc = normal & (status == NO_CONVERGENCE)
    failed_out = normal & (status == OUT)
    if failed_nc.any():
        w = np.flatnonzero(failed_nc)
        new_h[w] = hi[w] * radau.rejected(idx[w], np.full(w.size, np.nan))
    new_h[failed_out] = hi[failed_out] * 0.25
    fails = failed_nc | failed_out
    tiny = fails & (new_h < 1e-12)
    rejected = normal & (status == OK) & ~(err <= 1.0)
    if rejected.any():
        w = np.flatnonzero(rejected & st)
        if w.size:
            e = err[w]
            known = e == e
            new_h[w[~known]] = hi[w[~known]] * MIN_FACTOR
            wk = w[known]
            if wk.size:
                new_h[wk] = hi[wk] * radau.rejected(idx[wk], err[wk])
        w = np.flatnonzero(rejected & ~st)
        if w.size:
            _switch_rejected(z.stiff, z.count, z.calm, idx[w], hl[w])
            e = err[w]
            new_h[w] = hi[w] * np.where(e == e, np.maximum(MIN_FACTOR, SAFETY * e**-0.2),
                                        MIN_FACTOR)
    tiny |= rejected & (new_h < 1e-14 * np.maximum(1.0, np.abs(ti)))
    h[idx[fails | rejected]] = new_h[fails | rejected]
    if tiny.any():
        z.reason[idx[tiny]] = DOMAIN
        z.active[idx[tiny]] = False


def _rows(a, lanes):
    """``a[lanes]`` of an ``(n, k)`` array (np.take: numpy's fancy indexing of rows this
    short costs about ten times more)."""
    return np.take(a, lanes, axis=0)


def _set_rows(a, lanes, values) -> None:
    """``a[lanes] = values`` of an ``(n, k)`` array, a column at a time (for the same
    reason)."""
    for j in range(a.shape[1]):
        a[lanes, j] = values[:, j]


def _after(z, m, idx, good, attempt):
    """The accepted attempts ``good`` (positions in ``idx``): the kinks they crossed and the
    stops they reached (:meth:`~musclelab.integrator.crossings.Watch.after`); a step that
    crosses one starts its redo onto the first (committed once redone), the others are
    committed."""
    ti, yi, hi, seg_end, y_new, err, q, k, hj, hl, f1, st = attempt
    lanes = idx[good]
    tg, yg, hg, yn = ti[good], yi[good], hi[good], y_new[good]
    gk = _rows(z.kc0, lanes) + _rows(z.kc1, lanes) * yn[:, None]
    s_new = np.sign(gk).astype(np.int8)
    s_old = _rows(z.signs, lanes)
    unknown = (s_old == 0) & (s_new != 0)
    if unknown.any():  # a kink's sign taken once a step leaves it (rare: a start on one)
        s_old = np.where(unknown, s_new, s_old)
        _set_rows(z.signs, lanes, s_old)
    changed = (s_new != 0) & (s_new != s_old)
    sc0, sc1 = _rows(z.sc0, lanes), _rows(z.sc1, lanes)
    g_new = sc0 + sc1 * yn[:, None]
    reached = g_new >= 0.0
    # a stop with a margin, within it of zero at either end: searched inside the step
    # (Watch.after, Watch.peak); NaN margins compare False
    margin = _rows(z.smargin, lanes)
    near = ~reached & ((g_new > -margin) | (sc0 + sc1 * yg[:, None] > -margin))
    x_hi = np.ones(reached.shape)
    if near.any():
        rn, jn = np.nonzero(near)
        qn = _coefficients(st, q, k, good[rn])
        x_peak = _peak(sc0[rn, jn], sc1[rn, jn], yg[rn], hg[rn], qn)
        found = ~np.isnan(x_peak)
        reached[rn[found], jn[found]] = True
        x_hi[rn[found], jn[found]] = x_peak[found]
    crossing = changed.any(axis=1) | reached.any(axis=1)
    kink_of = np.full(good.size, -1)
    stop_at = np.full(good.size, -1)
    commit = np.ones(good.size, bool)
    if crossing.any():
        c = np.flatnonzero(crossing)
        lc = lanes[c]
        qc = _coefficients(st, q, k, good[c])
        tc, yc, hc = tg[c], yg[c], hg[c]
        # every kink crossed and stop reached, located together
        rk, jk = np.nonzero(changed[c])
        rs, js = np.nonzero(reached[c])
        w = np.concatenate([rk, rs])
        x_all = _locate(np.concatenate([z.kc0[lc[rk], jk], z.sc0[lc[rs], js]]),
                        np.concatenate([z.kc1[lc[rk], jk], z.sc1[lc[rs], js]]),
                        tc[w], yc[w], hc[w], tuple(part[w] for part in qc),
                        np.concatenate([s_old[c][rk, jk], -np.ones(rs.size)]),
                        np.concatenate([np.ones(rk.size), x_hi[c][rs, js]]),
                        np.arange(w.size) >= rk.size)
        best_k, x_k = _first(rk, jk, x_all[:rk.size], c.size)
        best_s, x_s = _first(rs, js, x_all[rk.size:], c.size)
        both = (best_k >= 0) & (best_s >= 0)
        stop_first = both & (x_s <= x_k)
        best_k = np.where(stop_first, -1, best_k)
        best_s = np.where(both & ~stop_first, -1, best_s)
        x = np.where(best_k >= 0, x_k, x_s)
        kink_of[c], stop_at[c] = best_k, best_s
        redo = (x * hc > 1e-12 * np.maximum(1.0, np.abs(tc))) & (x < 1.0)
        if redo.any():  # the step is redone with x h, in the next pass
            r = np.flatnonzero(redo)
            lr = lc[r]
            z.redo_kink[lr] = np.where(best_k[r] >= 0, best_k[r], -1)
            z.redo_stop[lr] = best_s[r]
            z.redo_pass[lr] = 0
            z.redo_x[lr], z.redo_h[lr] = x[r], hc[r]
            z.h[lr] = x[r] * hc[r]
            commit[c[r]] = False
    w = np.flatnonzero(commit)
    if w.size:
        _commit(z, idx, good[w], attempt, hg[w], kink_of[w], stop_at[w], hg[w])


def _redone(z, idx, redone, attempt):
    """The redo attempts ``redone`` that succeeded (their error is not tested, as in
    driver._redo_short): redone again onto the kink while they still end past it (up to
    KINK_PASSES in all), else committed, the kink crossed."""
    ti, yi, hi, seg_end, y_new, err, q, k, hj, hl, f1, st = attempt
    lanes = idx[redone]
    kink = z.redo_kink[lanes]
    again = np.zeros(redone.size, bool)
    more = (kink >= 0) & (z.redo_pass[lanes] + 1 < KINK_PASSES)
    if more.any():
        w = np.flatnonzero(more)
        lw, jj = lanes[w], kink[w]
        s_old = z.signs[lw, jj]
        gk = z.kc0[lw, jj] + z.kc1[lw, jj] * y_new[redone[w]]
        past = np.sign(gk) == -s_old
        if past.any():
            p = w[past]
            lp = lanes[p]
            qp = _coefficients(st, q, k, redone[p])
            h_cur = hi[redone[p]]
            x_k = _locate(z.kc0[lp, kink[p]], z.kc1[lp, kink[p]], ti[redone[p]],
                          yi[redone[p]], h_cur, qp, z.signs[lp, kink[p]], 1.0, False)
            hk = x_k * h_cur
            inside = (1e-12 * np.maximum(1.0, np.abs(ti[redone[p]])) < hk) & (hk < h_cur)
            go = p[inside]
            z.h[lanes[go]] = hk[inside]
            z.redo_pass[lanes[go]] += 1
            again[go] = True
    done = np.flatnonzero(~again)
    if done.size:
        ld = lanes[done]
        kinks = np.where(kink[done] >= 0, kink[done], -1)
        stops = np.where(kink[done] >= 0, -1, z.redo_stop[ld])
        h_orig = z.redo_h[ld]
        z.redo_kink[ld] = NO_REDO
        _commit(z, idx, redone[done], attempt, hi[redone[done]], kinks, stops, h_orig)


def _commit(z, idx, sel, attempt, h_used, kink_of, stop_at, h_tried):
    """Accept the attempts ``sel`` (positions in ``idx``), of length ``h_used``, crossing the
    kinks ``kink_of`` and reaching the stops ``stop_at`` (-1: none): the step logged, the
    state moved on, the step controllers and the stiffness switch told; the next step's
    length from the step tried (``h_tried``: a step that crossed a kink keeps it)."""
    ti, yi, hi, seg_end, y_new, err, q, k, hj, hl, f1, st = attempt
    ld = idx[sel]
    if z.log is not None:
        qd = _coefficients(st, q, k, sel)
        z.log.append((ld, ti[sel], h_used, yi[sel], *qd))
    crossed = kink_of >= 0
    if crossed.any():
        lc, kk = ld[crossed], kink_of[crossed]
        z.signs[lc, kk] = -z.signs[lc, kk]
    z.steps[ld] += 1
    t_next = ti[sel] + h_used
    end = seg_end[sel]
    z.t[ld] = np.where(end - t_next > 0, t_next, end)
    z.y[ld] = y_new[sel]
    z.k1[ld] = f1[sel]
    stopped = stop_at >= 0
    if stopped.any():
        ls = ld[stopped]
        z.reason[ls] = STOPPED
        z.stop_of[ls] = stop_at[stopped]
        z.active[ls] = False
    go = ~stopped
    sd = st[sel]
    e = err[sel]
    factor = np.empty(sel.size)
    imp = go & sd
    if imp.any():
        w = np.flatnonzero(imp)
        factor[w] = z.radau.accepted(ld[w], z.t[ld[w]], e[w])
        _switch_accepted_implicit(z.stiff, z.count, ld[w], hj[sel][w] * factor[w])
    exp_ = go & ~sd
    if exp_.any():
        w = np.flatnonzero(exp_)
        ew = e[w]
        factor[w] = np.where(ew == 0.0, MAX_FACTOR,
                             np.minimum(MAX_FACTOR, SAFETY * np.where(ew == 0.0, 1.0, ew)
                                        ** -0.2))
        _switch_accepted_explicit(z.stiff, z.count, z.calm, ld[w], hl[sel][w])
    plain = np.flatnonzero(go & ~crossed)
    z.h[ld[plain]] = hi[sel][plain] * np.maximum(factor[plain], MIN_FACTOR)
    kinked = np.flatnonzero(go & crossed)  # the step length tried, kept
    z.h[ld[kinked]] = h_tried[kinked]
    finished = go & (z.t[ld] >= end)
    if finished.any():
        lf = ld[finished]
        later = z.seg_end[lf] < z.t_stop[lf]
        z.active[lf[~later]] = False
        if later.any():
            _next_segment(z, lf[later])


def _next_segment(z, lanes):
    """Lanes at the end of a segment, at a breakpoint of their activation: the next
    segment, started afresh (driver.integrate: the right-hand side there, the kinks' unknown
    signs taken, Radau IIA restarted, the step no longer than a new estimate); at their
    switch, :func:`_switch`."""
    at_switch = z.seg_end[lanes] == z.switch[lanes]
    z.segment[lanes] += 1
    z.seg_end[lanes] = z.ends[lanes, z.segment[lanes]]
    z.clamp[lanes] = _left(z.seg_end[lanes], _phase_end(z.seg_end[lanes], z.switch[lanes],
                                                          z.t_stop[lanes]))
    if at_switch.any():
        _switch(z, lanes[at_switch])
        lanes = lanes[~at_switch]
        if lanes.size == 0:
            return
    m = z.model.take(lanes)
    m.clamp = z.clamp[lanes]
    t, y = z.t[lanes], z.y[lanes]
    f, bad = m.rhs(t, y)
    z.n_rhs[lanes] += 2
    z.k1[lanes] = f
    z.reason[lanes[bad]] = DOMAIN
    z.active[lanes[bad]] = False
    signs = _rows(z.signs, lanes)
    unknown = signs == 0
    if unknown.any():
        g = np.sign(_rows(z.kc0, lanes) + _rows(z.kc1, lanes) * y[:, None]).astype(np.int8)
        _set_rows(z.signs, lanes, np.where(unknown, g, signs))
    z.radau.restart(lanes)
    h_start = _initial_step(m, t, y, f, z.seg_end[lanes] - t, z.rtol, z.atol)
    z.h[lanes] = np.minimum(z.h[lanes], h_start)


def _switch(z, lanes):
    """Lanes at their switch: the end of the run so far kept (``z.first``), their loading
    after it taken from ``z.switched``, and a new run started there (:func:`_start`, as
    :class:`_State` starts one)."""
    if z.first is None:
        n = len(z.t)
        z.first = LaneEnd(np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan),
                          np.full(n, COMPLETED, dtype=np.int8), np.full(n, -1),
                          np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64),
                          np.zeros(n, bool), None)
    first = z.first
    first.t[lanes], first.y[lanes], first.f[lanes] = z.t[lanes], z.y[lanes], z.k1[lanes]
    first.steps[lanes], first.n_rhs[lanes] = z.steps[lanes], z.n_rhs[lanes]
    first.near[lanes] = z.near[lanes]
    z.is_switched[lanes] = True
    model, after = z.model, z.switched
    model.held[lanes], model.scaled[lanes] = after.held[lanes], after.scaled[lanes]
    model._table[:, lanes] = after._table[:, lanes]
    model._kinds(None)
    for mine, theirs in zip((z.kc0, z.kc1, z.sc0, z.sc1, z.smargin),
                            (*after.kinks, *after.stops)):
        mine[lanes] = theirs[lanes]
    z.retake = True
    m = model.take(lanes)
    m.clamp = z.clamp[lanes]
    _start(z, lanes, m, REFUSED, z.t_stop[lanes] - z.t[lanes])


def _attempt(m, radau, idx, st, t, y, h, k1, rtol, atol):
    """One step attempt per lane: Radau IIA where ``st``, Dormand–Prince elsewhere."""
    n = len(idx)
    status = np.zeros(n, dtype=np.int8)
    y_new = np.zeros(n)
    err = np.zeros(n)
    q = [np.zeros(n) for _ in range(4)]
    k = None
    hj = np.zeros(n)
    hl = np.zeros(n)
    f1 = np.zeros(n)
    calls = np.zeros(n, dtype=np.int64)
    explicit = ~st
    if explicit.all():
        k, y_new, err, hl, bad = _dopri(m, t, y, h, k1, rtol, atol)
        status[bad] = OUT
        calls += 6
        f1 = k[6]
        return status, y_new, err, None, k, hj, hl, f1, calls
    if explicit.any():
        w = np.flatnonzero(explicit)
        kw, yw, ew, hlw, bad = _dopri(m.take(w), t[w], y[w], h[w], k1[w], rtol, atol)
        k = [np.zeros(n) for _ in range(7)]
        for j in range(7):
            k[j][w] = kw[j]
        y_new[w], err[w], hl[w] = yw, ew, hlw
        status[w[bad]] = OUT
        calls[w] += 6
        f1[w] = kw[6]
    w = np.flatnonzero(st)
    sw, yw, ew, qw, hjw, f1w, cw = radau.step(m.take(w) if w.size < n else m, idx[w], t[w],
                                              y[w], h[w], k1[w])
    status[w], y_new[w], err[w], hj[w], f1[w] = sw, yw, ew, hjw, f1w
    for j in range(4):
        q[j][w] = qw[j]
    calls[w] += cw
    return status, y_new, err, q, k, hj, hl, f1, calls


def _switch_rejected(stiff, count, calm, lanes, h_lambda):
    """:meth:`~musclelab.integrator.stiffness.StiffnessSwitch.rejected` on ``lanes``."""
    ev = ~stiff[lanes] & (h_lambda > STIFF_BOUND)
    w = lanes[ev]
    count[w] += 1
    calm[w] = 0
    switch = w[count[w] >= STIFF_STEPS]
    stiff[switch] = True
    count[switch] = 0


def _coefficients(st, q, k, sel):
    """The dense coefficients of the lanes ``sel`` of an attempt."""
    if k is None:
        return tuple(c[sel] for c in q)
    dq = _dense(tuple(kj[sel] for kj in k))
    if q is None:
        return dq
    s = st[sel]
    return tuple(np.where(s, q[j][sel], dq[j]) for j in range(4))


def _peak(c0, c1, y0, h, q):
    """:func:`~musclelab.integrator.crossings.peak_fraction` of ``g = c0 + c1 y`` along each
    lane's dense output: a fraction where ``g >= 0`` (at a probe or at its largest in the
    step), NaN where it stays below zero: the same probes and golden-section steps
    (:func:`~musclelab.roots.golden_minimum` of ``-g``), lane by lane."""
    def fun(x):  # -g, the function golden_minimum minimises
        return -(c0 + c1 * _dense_value(y0, h, q, x))

    values = np.array([-fun(x) for x in PROBES])
    best_i = np.argmax(values, axis=0)  # the first largest, as max() takes it
    best_x, best = np.array(PROBES)[best_i], values[best_i, np.arange(c0.size)]
    a, b = best_x - PROBE_SPACING, best_x + PROBE_SPACING
    c, d = b - GOLDEN * (b - a), a + GOLDEN * (b - a)
    fc, fd = fun(c), fun(d)
    searched = ~(best >= 0.0)
    active = searched & (b - a > PEAK_XTOL)
    while active.any():
        left, right = active & (fc < fd), active & ~(fc < fd)
        b, d, fd = np.where(left, d, b), np.where(left, c, d), np.where(left, fc, fd)
        a, c, fc = np.where(right, c, a), np.where(right, d, c), np.where(right, fd, fc)
        c = np.where(left, b - GOLDEN * (b - a), c)
        d = np.where(right, a + GOLDEN * (b - a), d)
        fc = np.where(left, fun(c), fc)
        fd = np.where(right, fun(d), fd)
        active = searched & (b - a > PEAK_XTOL)
    x = 0.5 * (a + b)
    found = np.where(searched, fun(x) <= 0.0, True)
    return np.where(found, np.where(searched, x, best_x), np.nan)


def _first(rows, cols, x, n):
    """For each of ``n`` rows, the column with the smallest located fraction among its
    flagged ``(rows, cols)`` (the first such column on a tie), and that fraction (-1 and 2
    where none is flagged)."""
    best = np.full(n, -1)
    best_x = np.full(n, 2.0)
    if rows.size:
        order = np.lexsort((cols, x, rows))
        sorted_rows = rows[order]
        first = order[np.concatenate([[True], sorted_rows[1:] != sorted_rows[:-1]])]
        best[rows[first]] = cols[first]
        best_x[rows[first]] = x[first]
    return best, best_x


def _switch_accepted_explicit(stiff, count, calm, lanes, h_lambda):
    """:meth:`~musclelab.integrator.stiffness.StiffnessSwitch.accepted_explicit`."""
    ev = h_lambda > STIFF_BOUND
    count[lanes[ev]] += 1
    calm[lanes[ev]] = 0
    quiet = lanes[~ev]
    calm[quiet] += 1
    count[quiet[calm[quiet] >= NONSTIFF_RESET]] = 0
    switch = lanes[count[lanes] >= STIFF_STEPS]
    stiff[switch] = True
    count[switch] = 0
    calm[switch] = 0


def _switch_accepted_implicit(stiff, count, lanes, next_h_lambda):
    """:meth:`~musclelab.integrator.stiffness.StiffnessSwitch.accepted_implicit`."""
    count[lanes] = np.where(next_h_lambda < NONSTIFF_BOUND, count[lanes] + 1, 0)
    back = lanes[count[lanes] >= NONSTIFF_STEPS]
    stiff[back] = False
    count[back] = 0
