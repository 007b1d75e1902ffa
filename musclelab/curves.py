"""Characteristic curves of the muscle–tendon unit (model.md §4).

Each curve is a small object built once per parameter set. ``curve(x)`` is vectorised over
numpy arrays; ``curve.scalar(x)`` is the same formula on one float with :mod:`math` (what the
integrator's right-hand side calls, where numpy's per-call overhead would dominate). Where a
curve has a kink (slack tendon, slack parallel element) it says so in ``kink``: the solver
steps onto it instead of across it.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .parameters import MuscleParameters

#: Value of the force-length curve at LM_min and LM_max that the Gaussian is fitted to.
FL_EDGE_VALUE = 0.01
#: Exponents are capped here so that a force never overflows to inf (e^700 ~ 1e304: any force
#: this large is already far outside every input limit; it only keeps root finders finite).
MAX_EXPONENT = 700.0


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


def _fit_gaussian(points):
    """Least-squares (mu, sigma) of a unit-height Gaussian through the three fit points."""
    from scipy.optimize import least_squares

    lmin, lopt, lmax = points
    x = np.array(points)
    y = np.array([FL_EDGE_VALUE, 1.0, FL_EDGE_VALUE])
    sigma0 = 0.5 * (lmax - lmin) / math.sqrt(-2.0 * math.log(FL_EDGE_VALUE))

    def residual(theta):
        mu, sigma = theta
        return np.exp(-((x - mu) ** 2) / (2.0 * sigma**2)) - y

    sol = least_squares(
        residual, [lopt, sigma0], bounds=([lmin, 1e-9], [lmax, np.inf]), xtol=1e-15, ftol=1e-15
    )
    return float(sol.x[0]), float(sol.x[1])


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
        s = np.maximum(lam * lam - 1.0, 0.0)
        return self._k * lam * s * np.exp(np.minimum(self.c2 * s * s, MAX_EXPONENT))

    def scalar(self, length: float) -> float:
        if length <= self.resting_length:
            return 0.0
        lam = length / self.resting_length
        s = lam * lam - 1.0
        return self._k * lam * s * math.exp(min(self.c2 * s * s, MAX_EXPONENT))

    def energy(self, length):
        """Strain energy ``PsiPE`` in J (zero below L0M)."""
        lam = np.asarray(length, dtype=float) / self.resting_length
        s = np.maximum(lam * lam - 1.0, 0.0)
        return self.c1 / (2.0 * self.c2) * np.expm1(np.minimum(self.c2 * s * s, MAX_EXPONENT))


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

    def __call__(self, length):
        stretch = np.maximum(np.asarray(length, dtype=float) - self.slack_length, 0.0)
        return self._scale * np.expm1(np.minimum(self._rate * stretch, MAX_EXPONENT))

    def scalar(self, length: float) -> float:
        stretch = length - self.slack_length
        if stretch <= 0.0:
            return 0.0
        return self._scale * math.expm1(min(self._rate * stretch, MAX_EXPONENT))

    def length(self, force):
        """Inverse for ``F >= 0``: ``LT = LsT + (L0T - LsT)/J ln(F (e^J - 1)/F0M + 1)``."""
        f = np.asarray(force, dtype=float)
        return self.slack_length + np.log1p(np.maximum(f, 0.0) / self._scale) / self._rate

    def energy(self, length):
        """Strain energy ``PsiT = integral of FT from LsT`` in J."""
        stretch = np.maximum(np.asarray(length, dtype=float) - self.slack_length, 0.0)
        x = np.minimum(self._rate * stretch, MAX_EXPONENT)
        return self._scale * (np.expm1(x) / self._rate - stretch)


class Curves:
    """The three curves of one parameter set, built once (see :func:`curves_for`)."""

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


@functools.lru_cache(maxsize=64)
def curves_for(p: MuscleParameters) -> Curves:
    """The curves of ``p``, fitted once per parameter set and cached."""
    return Curves(p)
