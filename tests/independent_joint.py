"""An independent statement of the two-muscle ankle (model.md §12) and a tight solve of it.

Written from model.md §4, §5, §7 and §12 alone, sharing no code with musclelab: the curves are
those of tests/independent.py (itself written from model.md), the joint's equations are
written out here, and the numbers are read from a parameter set's fields (or an ``ml.Ankle``'s
fields, as plain floats) and nothing else.

- :func:`solve_joint`: the four equations of §12, state (theta, omega, LM_sol, LM_ta), by
  scipy's Radau (the system is stiff) at rtol = 1e-11, integrated piece by piece across the
  activations' breakpoints and kink to kink (a tendon going slack or taut, a parallel element
  going taut or slack, the range-of-motion limits), stopped where a muscle's law leaves its
  domain (tau + a <= 0) or a tendon force reaches 10 F0M.
- :func:`posture_scan`: static postures by a method other than §12's: a fine scan over the
  angle; at each angle every muscle's zero-speed muscle lengths by a fine scan of
  g(LM) = FT(L(theta) - LM) - FPE(LM) - phi F0M fL(LM) (§7) and brentq; the branches of both
  muscles combined, and the sign changes of the net torque along the angle refined by brentq.
- :func:`eigenvalues`: the Jacobian of this module's own right-hand side by central
  differences, and its eigenvalues.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import independent as ind
import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

TIGHT_RTOL, TIGHT_ATOL = 1e-11, 1e-13
#: a kink function (m or rad) within this of zero is on its kink
KINK_TOLERANCE = 1e-13
#: at most this many kink-to-kink segments per piece (then the kinks are stepped over)
MAX_KINK_SEGMENTS = 200
#: the force limit of model.md §5, in F0M
FORCE_LIMIT = 10.0


@dataclass(frozen=True)
class JointNumbers:
    """The numbers of model.md §12 (SI, angles in rad); ``sol``/``ta`` are independent.Numbers."""

    sol: ind.Numbers
    ta: ind.Numbers
    r0_sol: float = 0.05
    r0_ta: float = 0.04
    r1_sol: float = 0.0
    r1_ta: float = 0.0
    L0_sol: float | None = None  # None: L0M + LsT of the set
    L0_ta: float | None = None
    mass: float = 1.015
    com: float = 0.075
    inertia: float = 1.015 * ((0.475 * 0.15) ** 2 + 0.075**2)
    gravity: float = 9.81
    damping: float = 0.1
    theta_min: float = math.radians(-20.0)
    theta_max: float = math.radians(50.0)
    kp: float = 1.0
    width: float = math.radians(5.0)

    def __post_init__(self):
        if self.L0_sol is None:
            object.__setattr__(self, "L0_sol", self.sol.L0M + self.sol.LST)
        if self.L0_ta is None:
            object.__setattr__(self, "L0_ta", self.ta.L0M + self.ta.LST)

    def with_(self, **changes):
        return replace(self, **changes)


def default_joint(**changes) -> JointNumbers:
    """model.md §12's defaults: the presets' numbers (read from their fields) and the table."""
    import musclelab as ml  # only for the presets' numbers

    return JointNumbers(ind.numbers_of(ml.soleus()), ind.numbers_of(ml.tibialis_anterior()),
                        **changes)


def numbers_of_ankle(ankle) -> JointNumbers:
    """An ``ml.Ankle``'s fields, read as plain numbers (no method of it is called)."""
    lo, hi = ankle.range_of_motion
    n_sol, n_ta = ankle.soleus_neutral_length, ankle.tibialis_neutral_length
    return JointNumbers(
        ind.numbers_of(ankle.soleus), ind.numbers_of(ankle.tibialis),
        r0_sol=float(ankle.soleus_moment_arm), r0_ta=float(ankle.tibialis_moment_arm),
        r1_sol=float(ankle.soleus_moment_arm_slope), r1_ta=float(ankle.tibialis_moment_arm_slope),
        L0_sol=None if n_sol is None else float(n_sol),
        L0_ta=None if n_ta is None else float(n_ta),
        mass=float(ankle.foot_mass), com=float(ankle.foot_com_distance),
        inertia=float(ankle.inertia), gravity=float(ankle.gravity), damping=float(ankle.damping),
        theta_min=float(lo), theta_max=float(hi), kp=float(ankle.limit_torque),
        width=float(ankle.limit_width))


# --- geometry and torques (model.md §12) ------------------------------------------------------


def moment_arm_sol(J, theta):
    return J.r0_sol + J.r1_sol * theta


def moment_arm_ta(J, theta):
    return J.r0_ta + J.r1_ta * theta


def length_sol(J, theta):
    return J.L0_sol - (J.r0_sol * theta + 0.5 * J.r1_sol * theta**2)


def length_ta(J, theta):
    return J.L0_ta + (J.r0_ta * theta + 0.5 * J.r1_ta * theta**2)


def passive_torque(J, theta):
    theta = np.asarray(theta, dtype=float)
    with np.errstate(over="ignore"):
        above = -J.kp * (np.exp((theta - J.theta_max) / J.width) - 1.0)
        below = J.kp * (np.exp((J.theta_min - theta) / J.width) - 1.0)
    return np.where(theta > J.theta_max, above, np.where(theta < J.theta_min, below, 0.0))


def gravity_torque(J, theta):
    return J.mass * J.gravity * J.com * np.cos(theta)


def _ft(lt, P):
    """The tendon curve (model.md §4) and its slope, for one float."""
    if lt <= P.LST:
        return 0.0, 0.0
    k = P.J / (P.L0T - P.LST)
    e = math.exp(k * (lt - P.LST))
    c = P.F0M / (math.exp(P.J) - 1.0)
    return c * (e - 1.0), c * k * e


def _fpe(lm, P):
    """The parallel element (model.md §4) and its slope, for one float."""
    if lm <= P.L0M:
        return 0.0, 0.0
    lam = lm / P.L0M
    s = lam * lam - 1.0
    e = math.exp(P.C2 * s * s)
    return (2.0 * P.C1 * lam / P.L0M * s * e,
            2.0 * P.C1 / P.L0M**2 * e * (3.0 * lam * lam - 1.0 + 4.0 * P.C2 * lam * lam * s * s))


def _fl(lm, P):
    """The force-length Gaussian (model.md §4) and its slope, for one float."""
    mu, sigma = P.gaussian
    f = math.exp(-((lm - mu) ** 2) / (2.0 * sigma * sigma))
    return f, -f * (lm - mu) / (sigma * sigma)


def _tau_p(J, theta):
    """The range-of-motion torque (model.md §12) and its slope."""
    if theta > J.theta_max:
        e = math.exp((theta - J.theta_max) / J.width)
        return -J.kp * (e - 1.0), -J.kp / J.width * e
    if theta < J.theta_min:
        e = math.exp((J.theta_min - theta) / J.width)
        return J.kp * (e - 1.0), -J.kp / J.width * e
    return 0.0, 0.0


def forces(J, y):
    """(FT_sol, FT_ta) of the state y = (theta, omega, LM_sol, LM_ta)."""
    theta, _, lms, lmt = y
    return (_ft(length_sol(J, theta) - lms, J.sol)[0], _ft(length_ta(J, theta) - lmt, J.ta)[0])


def _law(fT, lm, phi, P):
    """(v, dv/dtau, dv/dLM at fixed tau) of the evolution law, model.md §5."""
    fpe, _ = _fpe(lm, P)
    fl, dfl = _fl(lm, P)
    tau, tau0 = fT - fpe, phi * P.F0M * fl
    den = tau + P.A
    return P.B * (tau - tau0) / den, P.B * (P.A + tau0) / den**2, -P.B / den * phi * P.F0M * dfl


def rhs(J, y, phi_sol, phi_ta):
    """The four equations of model.md §12 at the state y and the activations."""
    theta, omega, lms, lmt = (float(x) for x in y)
    fs, _ = _ft(length_sol(J, theta) - lms, J.sol)
    fta, _ = _ft(length_ta(J, theta) - lmt, J.ta)
    torque = ((J.r0_sol + J.r1_sol * theta) * fs - (J.r0_ta + J.r1_ta * theta) * fta
              - J.damping * omega + _tau_p(J, theta)[0]
              + J.mass * J.gravity * J.com * math.cos(theta))
    return np.array([omega, torque / J.inertia, _law(fs, lms, phi_sol, J.sol)[0],
                     _law(fta, lmt, phi_ta, J.ta)[0]])


def analytic_jacobian(J, y, phi_sol, phi_ta):
    """The Jacobian of :func:`rhs` by hand (for the integrator; stability uses differences)."""
    theta, omega, lms, lmt = (float(x) for x in y)
    rs, rt = J.r0_sol + J.r1_sol * theta, J.r0_ta + J.r1_ta * theta
    fs, dfs = _ft(length_sol(J, theta) - lms, J.sol)
    fta, dfta = _ft(length_ta(J, theta) - lmt, J.ta)
    _, dtp = _tau_p(J, theta)
    _, dvs_dtau, dvs_dlm = _law(fs, lms, phi_sol, J.sol)
    _, dvt_dtau, dvt_dlm = _law(fta, lmt, phi_ta, J.ta)
    _, dpe_s = _fpe(lms, J.sol)
    _, dpe_t = _fpe(lmt, J.ta)
    jac = np.zeros((4, 4))
    jac[0, 1] = 1.0
    jac[1, 0] = (J.r1_sol * fs - rs * rs * dfs - J.r1_ta * fta - rt * rt * dfta + dtp
                 - J.mass * J.gravity * J.com * math.sin(theta)) / J.inertia
    jac[1, 1] = -J.damping / J.inertia
    jac[1, 2] = -rs * dfs / J.inertia
    jac[1, 3] = rt * dfta / J.inertia
    jac[2, 0] = dvs_dtau * dfs * (-rs)
    jac[2, 2] = dvs_dtau * (-dfs - dpe_s) + dvs_dlm
    jac[3, 0] = dvt_dtau * dfta * rt
    jac[3, 3] = dvt_dtau * (-dfta - dpe_t) + dvt_dlm
    return jac


def kinks(J):
    """(name, function of the state) of every kink of the right-hand side."""
    return [
        ("tendon_sol", lambda y: length_sol(J, y[0]) - y[2] - J.sol.LST),
        ("parallel_sol", lambda y: y[2] - J.sol.L0M),
        ("tendon_ta", lambda y: length_ta(J, y[0]) - y[3] - J.ta.LST),
        ("parallel_ta", lambda y: y[3] - J.ta.L0M),
        ("limit_max", lambda y: y[0] - J.theta_max),
        ("limit_min", lambda y: y[0] - J.theta_min),
    ]


def domain_margins(J, y):
    """(name, value) of the domain rules: tau + a > 0 and FT < 10 F0M for each muscle."""
    fs, fta = forces(J, y)
    return [
        ("domain_sol", fs - _fpe(y[2], J.sol)[0] + J.sol.A),
        ("domain_ta", fta - _fpe(y[3], J.ta)[0] + J.ta.A),
        ("force_sol", FORCE_LIMIT * J.sol.F0M - fs),
        ("force_ta", FORCE_LIMIT * J.ta.F0M - fta),
    ]


# --- the tight solve --------------------------------------------------------------------------


@dataclass
class JointSolution:
    t: np.ndarray
    y: np.ndarray  # (4, n): theta, omega, LM_sol, LM_ta at t
    status: str  # "ok", or the name of the domain rule that ended the run
    end: float  # when the run ended
    crossings: list  # (time, kink name, +1 going positive / -1 going negative)

    @property
    def angle(self):
        return self.y[0]

    def slack_times(self, muscle):
        """When the tendon of ``muscle`` ("sol" or "ta") went slack."""
        return [t for t, name, d in self.crossings if name == f"tendon_{muscle}" and d < 0]


def _activation(act):
    """(phi(t), breakpoints) of a number, a musclelab activation profile or a callable."""
    return ind._activation_of(act)


def solve_joint(J, soleus_activation_fn, tibialis_activation_fn, t_end, y0, t_eval,
                rtol=TIGHT_RTOL, atol=TIGHT_ATOL, breakpoints=(), method="LSODA"):
    """The state at ``t_eval`` (within [0, t_end]) from ``y0`` = (theta, omega, LM_sol, LM_ta).

    Each activation: a number, a callable of t, or a musclelab activation profile (read as
    numbers, see independent._activation_of; a step's or ramp's times become breakpoints).
    Inside a piece between breakpoints the activations are those of the piece (a step acts from
    its time on). Where a muscle's law leaves its domain or a tendon reaches the force limit, the
    run ends: ``status`` names the rule, ``end`` the time, and the samples after it are NaN.
    """
    phi_s, bp_s = _activation(soleus_activation_fn)
    phi_t, bp_t = _activation(tibialis_activation_fn)
    t_eval = np.asarray(t_eval, dtype=float)
    edges = [0.0, *sorted({float(b) for b in (*bp_s, *bp_t, *breakpoints) if 0.0 < b < t_end}),
             float(t_end)]
    out = np.full((4, t_eval.size), np.nan)
    y = np.asarray(y0, dtype=float)
    crossings, kink_list = [], kinks(J)
    status, end_time = "ok", float(t_end)
    scale = np.array([1.0, 1.0, 1e-2, 1e-2])  # typical size of each component, for atol

    for a, b in zip(edges[:-1], edges[1:]):
        def f(s, yy, _a=a, _b=b):
            s_in = min(max(s, _a + 1e-12 * (_b - _a)), _b - 1e-12 * (_b - _a))
            return rhs(J, yy, phi_s(s_in), phi_t(s_in))

        def jac(s, yy, _a=a, _b=b):
            s_in = min(max(s, _a + 1e-12 * (_b - _a)), _b - 1e-12 * (_b - _a))
            return analytic_jacobian(J, yy, phi_s(s_in), phi_t(s_in))

        extra = {} if method in ("RK45", "DOP853") else {"jac": jac}

        start, active, segments = a, list(kink_list), 0
        while True:
            segments += 1
            if segments > MAX_KINK_SEGMENTS:
                active = []
            h = 1e-7 * max(b - a, 1e-3)
            ydot = f(start, y)
            events = []
            for _, g in active:
                def ev(s, yy, _g=g):
                    return _g(yy)

                ev.terminal, ev.direction = True, 0.0
                if abs(g(y)) <= KINK_TOLERANCE:  # on it: only a crossing back counts
                    ev.direction = -float(np.sign(g(y + h * ydot) - g(y)))
                events.append(ev)
            domain = []
            for index in range(len(domain_margins(J, y))):
                def dv(s, yy, _i=index):
                    return domain_margins(J, yy)[_i][1]

                dv.terminal, dv.direction = True, -1.0
                domain.append(dv)
            sol = solve_ivp(f, (start, b), y, method=method, rtol=rtol, atol=atol * scale,
                            dense_output=True, events=events + domain, **extra)
            assert sol.success, sol.message
            end = float(sol.t[-1])
            hit_kinks = [i for i, te in enumerate(sol.t_events[:len(events)]) if te.size]
            hit_domain = [i for i, te in enumerate(sol.t_events[len(events):]) if te.size]
            if hit_domain:
                inside = (t_eval >= start) & (t_eval <= end)
                out[:, inside] = sol.sol(t_eval[inside])
                status = domain_margins(J, sol.y[:, -1])[hit_domain[0]][0]
                end_time = end
                return JointSolution(t_eval, out, status, end_time, crossings)
            if hit_kinks and end <= start + 1e-12 * (b - a):
                # sits on a kink it does not leave: no longer a kink to stop at
                active = [k for i, k in enumerate(active) if i not in hit_kinks]
                continue
            if hit_kinks:  # the step that found the kink straddled it: again, up to it
                name, g = active[hit_kinks[0]]
                before = g(y)
                sol = solve_ivp(f, (start, end), y, method=method, rtol=rtol, atol=atol * scale,
                                dense_output=True, **extra)
                after = g(sol.y[:, -1] + h * f(end, sol.y[:, -1]))
                crossings.append((end, name, 1 if after > before else -1))
            inside = (t_eval >= start) & (t_eval <= end)
            if inside.any():
                out[:, inside] = sol.sol(t_eval[inside])
            y = sol.y[:, -1].copy()
            if not hit_kinks or end >= b:
                break
            start = end
    return JointSolution(t_eval, out, status, end_time, crossings)


def initial_state(J, theta0=0.0, omega0=0.0, lengths=None):
    """(theta, omega, LM_sol, LM_ta) at the start; by default each muscle at its passive
    equilibrium at its total length at theta0 (model.md §6, independent.passive_equilibrium)."""
    if lengths is None:
        lengths = (ind.passive_equilibrium(length_sol(J, theta0), J.sol),
                   ind.passive_equilibrium(length_ta(J, theta0), J.ta))
    return np.array([theta0, omega0, *lengths], dtype=float)


# --- static postures by an angle scan (model.md §7 and §12, another method) -------------------


def _g(L, lm, P, phi):
    return ind.ft(L - lm, P) - ind.fpe(lm, P) - phi * P.F0M * ind.fl(lm, P)


class _Muscle:
    """One muscle's zero-speed lengths at a total length L (model.md §7): the roots of
    g(LM) = FT(L - LM) - FPE(LM) - phi F0M fL(LM), bracketed on one fixed LM grid (so that the
    interpolated roots of the scan and the exact ones come in the same number and order) and
    polished by brentq. A passive unit (phi = 0) has one rest state per L: its LM by brentq, or,
    where both forces are zero on an interval, its lower end L - LsT (force 0)."""

    def __init__(self, P, phi, L_max, n):
        self.P, self.phi = P, phi
        self.grid = np.linspace(1e-9, L_max - P.LST, n)

    def _values(self, L):
        return _g(np.asarray(L, dtype=float)[..., None], self.grid, self.P, self.phi)

    def approximate(self, L):
        """For each L of an array: the roots by linear interpolation between grid points."""
        if self.phi == 0.0:
            return [self.exact(float(x)) for x in L]
        values = self._values(L)
        out = []
        for row in values:
            idx = np.nonzero(np.sign(row[:-1]) * np.sign(row[1:]) < 0)[0]
            v0, v1 = row[idx], row[idx + 1]
            out.append(self.grid[idx] + (self.grid[idx + 1] - self.grid[idx]) * v0 / (v0 - v1))
        return out

    def exact(self, L):
        P, phi = self.P, self.phi
        if phi == 0.0:
            if L - P.LST <= P.L0M:
                return np.array([max(L - P.LST, 0.0)])
            return np.array([brentq(lambda x: float(_g(L, x, P, 0.0)), P.L0M, L - P.LST,
                                    xtol=1e-16, rtol=4 * np.finfo(float).eps)])
        row = self._values(np.array([L]))[0]
        idx = np.nonzero(np.sign(row[:-1]) * np.sign(row[1:]) < 0)[0]
        return np.array([brentq(lambda x: float(_g(L, x, P, phi)), self.grid[i],
                                self.grid[i + 1], xtol=1e-16, rtol=4 * np.finfo(float).eps)
                         for i in idx])


def zero_speed_lengths(L, P, phi, n=4000):
    """Every LM at which the muscle is at rest at the total length L (see _Muscle)."""
    return _Muscle(P, phi, L, n).exact(L)


def net_torque(J, theta, lms, lmt):
    fs = float(ind.ft(length_sol(J, theta) - lms, J.sol))
    fta = float(ind.ft(length_ta(J, theta) - lmt, J.ta))
    return (moment_arm_sol(J, theta) * fs - moment_arm_ta(J, theta) * fta
            + float(passive_torque(J, theta)) + float(gravity_torque(J, theta)))


@dataclass
class ScanPosture:
    angle: float
    soleus_muscle_length: float
    tibialis_muscle_length: float
    soleus_force: float
    tibialis_force: float
    eigenvalues: np.ndarray
    stable: bool
    #: on a kink (Jacobian undefined) or with an eigenvalue ~ 0 (a continuum of rest states):
    #: stability is not decided by the eigenvalues there
    degenerate: bool


class _BranchLost(Exception):
    pass


#: cells of the angle scan where a muscle's number of rest states changes (a fold of its rest
#: curve) are split until they are this narrow [rad]
FOLD_WIDTH = 1e-10


#: how far beyond the range of motion the posture scan looks [rad]
SCAN_MARGIN = math.radians(30.0)


def posture_scan(J, phi_sol, phi_ta, n_theta=2601, n_lm=3000, margin=SCAN_MARGIN):
    """Static postures at constant activations, by an angle scan over
    [theta_min - margin, theta_max + margin], sorted by angle. Where a muscle's number of rest
    states changes between two angles of the scan, the cell is split (into 8, again and again)
    so that a branch living on a short stretch of angles is not stepped over."""
    lo, hi = J.theta_min - margin, J.theta_max + margin
    thetas = np.linspace(lo, hi, n_theta)
    span = np.array([lo, hi])
    sol = _Muscle(J.sol, phi_sol, float(np.max(length_sol(J, span))) + 1e-3, n_lm)
    ta = _Muscle(J.ta, phi_ta, float(np.max(length_ta(J, span))) + 1e-3, n_lm)
    roots_s = sol.approximate(length_sol(J, thetas))
    roots_t = ta.approximate(length_ta(J, thetas))
    while True:
        counts = np.array([(len(a), len(b)) for a, b in zip(roots_s, roots_t)])
        change = np.nonzero(np.any(counts[:-1] != counts[1:], axis=1)
                            & (np.diff(thetas) > FOLD_WIDTH))[0]
        if not change.size:
            break
        new = np.concatenate([np.linspace(thetas[k], thetas[k + 1], 9)[1:-1] for k in change])
        new_s = sol.approximate(length_sol(J, new))
        new_t = ta.approximate(length_ta(J, new))
        order = np.argsort(np.concatenate([thetas, new]), kind="stable")
        thetas = np.concatenate([thetas, new])[order]
        roots_s = [(roots_s + new_s)[i] for i in order]
        roots_t = [(roots_t + new_t)[i] for i in order]
    n = thetas.size

    found = []
    for k in range(n - 1):
        ns, nt = len(roots_s[k]), len(roots_t[k])
        if ns != len(roots_s[k + 1]) or nt != len(roots_t[k + 1]):
            continue  # a fold inside a cell of width FOLD_WIDTH
        for i in range(ns):
            for j in range(nt):
                t0 = net_torque(J, thetas[k], roots_s[k][i], roots_t[k][j])
                t1 = net_torque(J, thetas[k + 1], roots_s[k + 1][i], roots_t[k + 1][j])
                if t0 * t1 > 0 and t0 != 0.0:
                    continue
                found.append((k, i, j, ns, nt))

    postures = []
    for k, i, j, ns, nt in found:
        def exact(theta, _i=i, _j=j, _ns=ns, _nt=nt):
            rs = sol.exact(float(length_sol(J, theta)))
            rt = ta.exact(float(length_ta(J, theta)))
            if len(rs) != _ns or len(rt) != _nt:
                raise _BranchLost
            return rs[_i], rt[_j]

        def h(theta):
            lms, lmt = exact(theta)
            return net_torque(J, theta, lms, lmt)

        # the roots of the scan are interpolated: the exact sign change may lie a cell away
        theta = None
        for c in (k, k - 1, k + 1):
            if not 0 <= c < n - 1:
                continue
            try:
                a, b = thetas[c], thetas[c + 1]
                ha, hb = h(a), h(b)
                if ha == 0.0:
                    theta = a
                elif hb == 0.0:
                    theta = b
                elif ha * hb < 0:
                    theta = brentq(h, a, b, xtol=1e-14, rtol=4 * np.finfo(float).eps)
            except _BranchLost:
                continue
            if theta is not None:
                break
        if theta is None:
            continue  # a touch, not a crossing
        lms, lmt = exact(theta)
        if any(abs(p.angle - theta) < 1e-9 and abs(p.soleus_muscle_length - lms) < 1e-9
               and abs(p.tibialis_muscle_length - lmt) < 1e-9 for p in postures):
            continue
        y = np.array([theta, 0.0, lms, lmt])
        ev, degenerate = eigenvalues(J, y, phi_sol, phi_ta)
        fs, fta = forces(J, y)
        postures.append(ScanPosture(theta, lms, lmt, fs, fta, ev,
                                    bool(np.all(ev.real < 0)) and not degenerate, degenerate))
    return sorted(postures, key=lambda p: p.angle)


# --- stability ---------------------------------------------------------------------------------


def jacobian(J, y, phi_sol, phi_ta, steps=(1e-7, 1e-6, 1e-9, 1e-9)):
    y = np.asarray(y, dtype=float)
    jac = np.empty((4, 4))
    for k, h in enumerate(steps):
        e = np.zeros(4)
        e[k] = h
        jac[:, k] = (rhs(J, y + e, phi_sol, phi_ta) - rhs(J, y - e, phi_sol, phi_ta)) / (2 * h)
    return jac


def eigenvalues(J, y, phi_sol, phi_ta):
    """(eigenvalues of the finite-difference Jacobian, degenerate): degenerate where the state
    is within 1e-7 (m or rad) of a kink or an eigenvalue is ~ 0 against the largest."""
    ev = np.linalg.eigvals(jacobian(J, y, phi_sol, phi_ta))
    near_kink = any(abs(g(y)) < 1e-7 for _, g in kinks(J))
    tiny = np.min(np.abs(ev)) < 1e-9 * np.max(np.abs(ev))
    return ev, bool(near_kink or tiny)


# --- the activations that hold a posture (model.md §12), for comparisons -------------------------


def holding_line(J, theta, n=4001):
    """(phi_sol, phi_ta) pairs in [0, 1]^2 that hold the angle theta at rest, parametrised by
    the soleus's tendon force (another parameter than §12's muscle length)."""
    Ls, Lt = float(length_sol(J, theta)), float(length_ta(J, theta))
    rest = float(passive_torque(J, theta)) + float(gravity_torque(J, theta))
    fs = np.linspace(0.0, J.sol.F0M * 2.0, n)
    lms = Ls - ind.lt_of_force(fs, J.sol)
    phis = (fs - ind.fpe(lms, J.sol)) / (J.sol.F0M * ind.fl(lms, J.sol))
    fta = (moment_arm_sol(J, theta) * fs + rest) / moment_arm_ta(J, theta)
    ok = fta >= 0
    lmt = Lt - ind.lt_of_force(np.where(ok, fta, 0.0), J.ta)
    phit = (fta - ind.fpe(lmt, J.ta)) / (J.ta.F0M * ind.fl(lmt, J.ta))
    keep = ok & (phis >= 0) & (phis <= 1) & (phit >= 0) & (phit <= 1) & (lms > 0) & (lmt > 0)
    return phis[keep], phit[keep], fs[keep]
