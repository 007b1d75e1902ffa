"""Characteristic curves of the muscle–tendon unit (model.md §4).

Each curve is a small object built once per parameter set. ``curve(x)`` is vectorised over
numpy arrays; ``curve.scalar(x)`` is the same formula on one float with :mod:`math` (what the
integrator's right-hand side calls, where numpy's per-call overhead would dominate);
``curve.slope_scalar(x)`` is its derivative (the stiff integrator's Jacobian). Where a curve has a
kink (slack tendon, slack parallel element) it says so in ``kink``: the solver steps onto it
instead of across it. :class:`ForceVelocity` is Hill's relation of the classic models
(model.md §9), on the same constants as the evolution law.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .parameters import MuscleParameters

#: Value of the force-length curve at LM_min and LM_max that the Gaussian is fitted to.
FL_EDGE_VALUE = 0.01
#: Exponents are capped here so that a force never overflows to inf: e^600 ~ 4e260 leaves room
#: for the prefactors of every allowed parameter set (up to ~1e20 N); any force this large is
#: already far outside every input limit, the cap only keeps root finders and plots finite.
MAX_EXPONENT = 600.0


class ForceLength:
    """Active force–length curve ``fL(LM) = exp(-(LM - mu)^2 / (2 sigma^2))`` in [0, 1].

    Fitted by least squares to ``(LM_min, 0.01), (LM_opt, 1), (LM_max, 0.01)`` (model.md §4,
    as in the thesis); for symmetric points the fit is exact and done in closed form:
    ``mu = LM_opt``, ``sigma = (LM_max - LM_opt) / sqrt(2 ln 100)``.
    """

    def __init__(self, min_length: float, optimal_length: float, max_length: float):
        self.points = (min_length, optimal_length, max_length)
        left, right = optimal_length - min_length, max_length - optimal_length
        if math.isclose(left, right, rel_tol=1e-12):
            self.mu = optimal_length
            self.sigma = right / math.sqrt(-2.0 * math.log(FL_EDGE_VALUE))
        else:
            self.mu, self.sigma = _fit_gaussian(self.points)
        self._inv_two_var = 1.0 / (2.0 * self.sigma**2)

    def __call__(self, length):
        x = np.asarray(length, dtype=float)
        return np.exp(-((x - self.mu) ** 2) * self._inv_two_var)

    def scalar(self, length: float) -> float:
        d = length - self.mu
        return math.exp(-d * d * self._inv_two_var)

    def value_and_slope(self, length):
        """``(fL, dfL/dLM)`` (vectorised), one exponential for both."""
        d = np.asarray(length, dtype=float) - self.mu
        value = np.exp(-d * d * self._inv_two_var)
        return value, -2.0 * self._inv_two_var * d * value

    def slope(self, length):
        """``dfL/dLM`` (vectorised) in 1/m."""
        return self.value_and_slope(length)[1]

    def slope_scalar(self, length: float) -> float:
        """``dfL/dLM = -(LM - mu) / sigma^2 fL(LM)`` in 1/m."""
        d = length - self.mu
        return -2.0 * d * self._inv_two_var * math.exp(-d * d * self._inv_two_var)


def _fit_gaussian(points):
    """Least-squares ``(mu, sigma)`` of a unit-height Gaussian through the three fit points.

    Levenberg–Marquardt on the two unknowns in pure Python, with the analytic Jacobian: the
    same minimum as ``scipy.optimize.least_squares`` (tests/test_curves.py compares them) at a
    hundredth of its cost, which matters because every new parameter set (a parameter slider
    moved) is fitted once. ``mu`` stays in ``[LM_min, LM_max]`` and ``sigma`` positive.
    """
    lmin, lopt, lmax = points
    ys = (FL_EDGE_VALUE, 1.0, FL_EDGE_VALUE)
    mu, sigma = lopt, 0.5 * (lmax - lmin) / math.sqrt(-2.0 * math.log(FL_EDGE_VALUE))

    def residuals(mu, sigma):
        out = []
        for x, y in zip(points, ys):
            d = x - mu
            g = math.exp(-d * d / (2.0 * sigma * sigma))
            # r, dr/dmu, dr/dsigma
            out.append((g - y, g * d / (sigma * sigma), g * d * d / (sigma * sigma * sigma)))
        return out

    rows = residuals(mu, sigma)
    cost = sum(r * r for r, _, _ in rows)
    damping = 1e-3
    for _ in range(200):
        a11 = sum(j1 * j1 for _, j1, _ in rows)
        a12 = sum(j1 * j2 for _, j1, j2 in rows)
        a22 = sum(j2 * j2 for _, _, j2 in rows)
        g1 = sum(r * j1 for r, j1, _ in rows)
        g2 = sum(r * j2 for r, _, j2 in rows)
        while True:
            d11, d22 = a11 * (1.0 + damping), a22 * (1.0 + damping)
            det = d11 * d22 - a12 * a12
            if det <= 0.0:
                damping *= 10.0
                continue
            step_mu = -(d22 * g1 - a12 * g2) / det
            step_sigma = -(d11 * g2 - a12 * g1) / det
            new_mu = min(max(mu + step_mu, lmin), lmax)
            new_sigma = max(sigma + step_sigma, 0.5 * sigma)
            new_rows = residuals(new_mu, new_sigma)
            new_cost = sum(r * r for r, _, _ in new_rows)
            if new_cost <= cost or damping > 1e12:
                break
            damping *= 10.0
        converged = (abs(new_mu - mu) <= 1e-15 * abs(mu)
                     and abs(new_sigma - sigma) <= 1e-15 * sigma)
        mu, sigma, rows, cost = new_mu, new_sigma, new_rows, new_cost
        damping = max(damping * 0.1, 1e-15)
        if converged:
            break
    return mu, sigma


class ParallelElement:
    """Parallel elastic element (thesis eq. 3.4, corrected as in model.md §4).

    ``FPE(LM) = 2 c1 lam / L0M (lam^2 - 1) exp(c2 (lam^2 - 1)^2)`` for ``LM > L0M``, else 0,
    with ``lam = LM / L0M``; the derivative of the strain energy
    ``PsiPE = c1 / (2 c2) (exp(c2 (lam^2 - 1)^2) - 1)``. Kink at ``LM = L0M``.
    """

    def __init__(self, resting_length: float, c1: float, c2: float):
        self.resting_length = resting_length
        self.kink = resting_length
        self.c1, self.c2 = c1, c2
        self._k = 2.0 * c1 / resting_length

    def __call__(self, length):
        lam = np.asarray(length, dtype=float) / self.resting_length
        if lam.size and lam.max() <= 1.0:  # all at or below the resting length: no force
            return np.zeros_like(lam)
        s = np.maximum(lam * lam - 1.0, 0.0)
        return self._k * lam * s * np.exp(np.minimum(self.c2 * s * s, MAX_EXPONENT))

    def scalar(self, length: float) -> float:
        if length <= self.resting_length:
            return 0.0
        lam = length / self.resting_length
        s = lam * lam - 1.0
        return self._k * lam * s * math.exp(min(self.c2 * s * s, MAX_EXPONENT))

    def value_and_slope(self, length):
        """``(FPE, dFPE/dLM)`` (vectorised), one exponential for both."""
        lam = np.asarray(length, dtype=float) / self.resting_length
        s = lam * lam - 1.0
        taut = s > 0.0
        if not taut.any():  # all below the resting length (the common case): no force
            return np.zeros_like(lam), np.zeros_like(lam)
        e = np.where(taut, np.exp(np.minimum(self.c2 * s * s, MAX_EXPONENT)), 0.0)
        bracket = s + 2.0 * lam * lam * (1.0 + 2.0 * self.c2 * s * s)
        return self._k * lam * s * e, self._k / self.resting_length * bracket * e

    def slope(self, length):
        """``dFPE/dLM`` (vectorised) in N/m."""
        return self.value_and_slope(length)[1]

    def slope_scalar(self, length: float) -> float:
        """``dFPE/dLM = 2 c1 / L0M^2 (s + 2 lam^2 + 4 c2 lam^2 s^2) exp(c2 s^2)``,
        ``s = lam^2 - 1``, in N/m (0 below L0M)."""
        if length <= self.resting_length:
            return 0.0
        lam = length / self.resting_length
        s = lam * lam - 1.0
        bracket = s + 2.0 * lam * lam * (1.0 + 2.0 * self.c2 * s * s)
        return self._k / self.resting_length * bracket * math.exp(min(self.c2 * s * s,
                                                                      MAX_EXPONENT))

    def energy(self, length):
        """Strain energy ``PsiPE`` in J (zero below L0M)."""
        lam = np.asarray(length, dtype=float) / self.resting_length
        s = np.maximum(lam * lam - 1.0, 0.0)
        return self.c1 / (2.0 * self.c2) * np.expm1(np.minimum(self.c2 * s * s, MAX_EXPONENT))


#: A force-limit stop is searched inside a step once the tendon carries this fraction of the
#: limit at either end of it (:meth:`Tendon.search_margin`): a force can rise past the limit
#: and fall back between two step ends.
LIMIT_SEARCH_FRACTION = 0.5


class Tendon:
    """Tendon force–length curve (Christensen et al. 2002; thesis eq. 3.5; model.md §4).

    ``FT(LT) = F0M / (e^J - 1) (exp(J (LT - LsT) / (L0T - LsT)) - 1)`` for ``LT > LsT``,
    else 0, so ``FT(L0T) = F0M``. Kink at ``LT = LsT``.
    """

    def __init__(self, max_force: float, slack_length: float, length_at_max_force: float,
                 shape: float):
        self.max_force = max_force
        self.slack_length = slack_length
        self.kink = slack_length
        self.length_at_max_force = length_at_max_force
        self.shape = shape
        self._scale = max_force / math.expm1(shape)
        self._rate = shape / (length_at_max_force - slack_length)
        self._limit_lengths: dict[float, tuple[float, float]] = {}

    def __call__(self, length):
        stretch = np.maximum(np.asarray(length, dtype=float) - self.slack_length, 0.0)
        return self._scale * np.expm1(np.minimum(self._rate * stretch, MAX_EXPONENT))

    def scalar(self, length: float) -> float:
        stretch = length - self.slack_length
        if stretch <= 0.0:
            return 0.0
        return self._scale * math.expm1(min(self._rate * stretch, MAX_EXPONENT))

    def value_and_slope(self, length):
        """``(FT, dFT/dLT)`` (vectorised), one exponential for both (0, 0 when slack)."""
        stretch = np.asarray(length, dtype=float) - self.slack_length
        grown = np.expm1(np.minimum(self._rate * np.maximum(stretch, 0.0), MAX_EXPONENT))
        taut = stretch > 0.0
        return (self._scale * grown,
                np.where(taut, self._scale * self._rate * (grown + 1.0), 0.0))

    def slope(self, length):
        """Stiffness ``dFT/dLT`` (vectorised) in N/m (0 when slack)."""
        return self.value_and_slope(length)[1]

    def slope_scalar(self, length: float) -> float:
        """Stiffness ``dFT/dLT = J / (L0T - LsT) (FT + F0M / (e^J - 1))`` in N/m (0 when slack)."""
        stretch = length - self.slack_length
        if stretch <= 0.0:
            return 0.0
        return self._scale * self._rate * math.exp(min(self._rate * stretch, MAX_EXPONENT))

    def length(self, force):
        """Inverse for ``F >= 0``: ``LT = LsT + (L0T - LsT)/J ln(F (e^J - 1)/F0M + 1)``."""
        f = np.asarray(force, dtype=float)
        return self.slack_length + np.log1p(np.maximum(f, 0.0) / self._scale) / self._rate

    def search_margin(self, force_limit: float) -> float:
        """How far [m] below its length at ``force_limit`` the tendon is at LIMIT_SEARCH_FRACTION
        of that force: a force-limit stop's margin (:class:`~musclelab.trajectory.Stop`, the
        step searched inside once the tendon is past it)."""
        return float(self.length(force_limit)) - float(self.length(LIMIT_SEARCH_FRACTION
                                                                   * force_limit))

    def limit_lengths(self, force_limit: float) -> tuple[float, float]:
        """``(length at force_limit, search_margin(force_limit))`` in m, computed once per
        limit: a force-limit stop's zero and margin, which every run of a prescribed length
        builds."""
        known = self._limit_lengths.get(force_limit)
        if known is None:
            known = (float(self.length(force_limit)), self.search_margin(force_limit))
            self._limit_lengths[force_limit] = known
        return known

    def length_and_compliance(self, force):
        """``(LT(F), dLT/dF)`` for ``F >= 0`` (vectorised): the inverse and its slope
        ``1 / (J / (L0T - LsT) (F + F0M / (e^J - 1)))``, in m and m/N."""
        f = np.maximum(np.asarray(force, dtype=float), 0.0)
        return (self.slack_length + np.log1p(f / self._scale) / self._rate,
                1.0 / (self._rate * (f + self._scale)))

    def energy(self, length):
        """Strain energy ``PsiT = integral of FT from LsT`` in J."""
        stretch = np.maximum(np.asarray(length, dtype=float) - self.slack_length, 0.0)
        x = np.minimum(self._rate * stretch, MAX_EXPONENT)
        return self._scale * (np.expm1(x) / self._rate - stretch)


class ForceVelocity:
    """Hill's force–velocity relation of the classic models (model.md §9), ``fV(v)`` in [0, ∞).

    ``fV(v) = A (vmax + v) / (A vmax - v)`` with ``A = a / F0M`` (0.25): 1 at ``v = 0`` and 0
    at ``v = -vmax``. Below ``-vmax`` it is 0 (the muscle cannot shorten faster; the same clamp
    as the contractile force of eq. 2.9). The eccentric branch (``v > 0``, lengthening) is the
    same hyperbola continued: it grows without bound as ``v`` approaches ``b = A vmax``, Hill's
    speed constant, beyond which no finite force exists. This is the relation the evolution
    law itself implies at full activation and optimal length, so the formulations differ only in
    how they use it, not in the curve (``v = b (tau - tau0) / (tau + a)`` inverted).
    """

    def __init__(self, max_speed: float, shape: float):
        self.vmax = max_speed
        self.A = shape
        self.pole = shape * max_speed  # = b

    def __call__(self, speed):
        v = np.asarray(speed, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            value = self.A * (self.vmax + v) / (self.pole - v)
        return np.where(v < -self.vmax, 0.0, np.where(v < self.pole, value, np.inf))

    def scalar(self, speed: float) -> float:
        if speed < -self.vmax:
            return 0.0
        if not speed < self.pole:
            return math.inf
        return self.A * (self.vmax + speed) / (self.pole - speed)


class Curves:
    """The curves of one parameter set, built once (see :func:`curves_for`)."""

    def __init__(self, p: MuscleParameters):
        self.parameters = p
        self.force_length = ForceLength(
            p.min_muscle_length, p.optimal_muscle_length, p.max_muscle_length
        )
        self.parallel = ParallelElement(p.resting_muscle_length, p.pe_c1, p.pe_c2)
        self.tendon = Tendon(
            p.max_isometric_force, p.tendon_slack_length, p.tendon_length_at_max_force,
            p.tendon_shape,
        )
        self.force_velocity = ForceVelocity(p.max_contraction_speed,
                                            p.hill_a / p.max_isometric_force)


@functools.lru_cache(maxsize=64)
def curves_for(p: MuscleParameters) -> Curves:
    """The curves of ``p``, fitted once per parameter set and cached."""
    return Curves(p)
