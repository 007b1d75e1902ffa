"""Statics: where a load line meets the muscle's force at zero speed (model.md §6, §7).

An equilibrium is a zero of ``g(LM) = load(LM) - FPE(LM) - c fL(LM)``, the load line (the
tendon curve ``FT(L - LM)`` or a constant load, :class:`~musclelab.loading.LoadLine`) minus the
muscle line at the active level ``c`` (``phi F0M`` for the equilibria A, B, C; the rigid-tendon
model's balance scales it by ``fV``). It is stable where ``g`` decreases through zero.
:func:`intersections` scans ``g`` on a grid and refines each sign change with the same
function; :func:`passive_equilibrium` is the start of the generic experiment.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .curves import curves_for
from .domain import input_limits
from .loading import LoadLine
from .parameters import check_parameters
from .roots import brentq
from .validation import check_range

#: Muscle lengths scanned for zeros of g, as multiples of LM_max (beyond ~1.6 LM_max the
#: parallel element of every preset exceeds any load by orders of magnitude).
SCAN_RANGE = (0.02, 2.0)
SCAN_POINTS = 1200
LABELS = "ABCDEFGHIJ"
#: |g| below this fraction of F0M counts as zero (a rest interval, a zero on a grid point).
ZERO_FORCE = 1e-9


@dataclass(frozen=True)
class Equilibrium:
    """One steady state (SI units).

    Parameters
    ----------
    muscle_length : float
        LM [m]; the lower end of ``interval`` for an interval of rest.
    force : float
        The tendon force there [N].
    stable : bool
        True where ``g`` falls through zero (and for an interval of rest: neutral).
    physical : bool
        False outside ``[LM_min, LM_max]``.
    label : str
        "A", "B", "C", ... in order of muscle length.
    interval : tuple of float or None
        ``(low, high)`` [m] when the equilibrium is a whole interval of zero-force states (a
        passive, slack system).
    """

    muscle_length: float
    force: float
    stable: bool
    physical: bool
    label: str
    interval: tuple[float, float] | None = None

    @property
    def kind(self) -> str:
        """"stable", "unstable" or "neutral" (an interval of rest)."""
        if self.interval is not None:
            return "neutral"
        return "stable" if self.stable else "unstable"


def muscle_line(curves, level: float) -> LoadLine:
    """The muscle's force at zero speed, ``FPE(LM) + level F0M fL(LM)`` (model.md §7), as a
    line of the force–length plane (``level``: the activation, or phi fV for the rigid
    model)."""
    pe, fl = curves.parallel, curves.force_length
    pe_scalar, fl_scalar = pe.scalar, fl.scalar
    c = level * curves.parameters.max_isometric_force
    return LoadLine(force=lambda LM: pe(LM) + c * fl(LM),
                    scalar=lambda LM: pe_scalar(LM) + c * fl_scalar(LM),
                    total_length=None, upper=np.inf, kinks=(pe.kink,))


def intersections(load: LoadLine, muscle: LoadLine, parameters) -> list[Equilibrium]:
    """The zeros of ``g(LM) = load(LM) - muscle(LM)``, sorted by muscle length and labelled.

    Parameters
    ----------
    load, muscle : LoadLine
        The load line and the muscle line (:func:`muscle_line`).
    parameters : MuscleParameters
        The scan range (multiples of LM_max) and the physical range come from it.

    Returns
    -------
    list of Equilibrium
        Sign changes of ``g`` on the grid refined by Brent's method on the same ``g``, and
        runs of grid zeros (a zero on a kink, or an interval of rest).
    """
    p = parameters
    F0M = p.max_isometric_force

    def g(LM):
        return load.force(LM) - muscle.force(LM)

    def g_scalar(LM):
        return load.scalar(LM) - muscle.scalar(LM)

    lo = SCAN_RANGE[0] * p.max_muscle_length
    hi = min(SCAN_RANGE[1] * p.max_muscle_length, load.upper * (1 - 1e-9))
    x = np.linspace(lo, hi, SCAN_POINTS)
    # the kinks of g are grid points, so a zero exactly at a kink is found as a grid zero
    x = np.unique(np.concatenate([x, muscle.kinks, load.kinks]))
    x = x[(x >= lo) & (x <= hi)]
    with np.errstate(over="ignore", invalid="ignore"):
        gx = g(x)
    zero = np.abs(gx) <= ZERO_FORCE * F0M
    positive, negative = (gx > 0) & ~zero, (gx < 0) & ~zero  # NaN: neither
    found = []
    for i in np.flatnonzero((positive[:-1] & negative[1:]) | (negative[:-1] & positive[1:])):
        r = brentq(g_scalar, x[i], x[i + 1], xtol=1e-13)
        found.append((r, bool(positive[i]), None))
    # runs of grid zeros: a single zero (on a kink or a grid point) or a whole interval
    edges = np.diff(np.concatenate([[0], zero.astype(np.int8), [0]]))
    for i, j in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1):
        left = gx[i - 1] if i > 0 else 0.0
        right = gx[j + 1] if j + 1 < x.size else 0.0
        if j > i and x[j] - x[i] > 1e-6:
            found.append((x[i], True, (float(x[i]), float(x[j]))))
        else:
            found.append((x[i], bool(left >= 0 >= right), None))
    found.sort(key=lambda item: item[0])
    result = []
    for k, (LM, stable, interval) in enumerate(found):
        LM = float(LM)
        physical = p.min_muscle_length <= LM <= p.max_muscle_length
        result.append(Equilibrium(LM, float(load.scalar(LM)), bool(stable), bool(physical),
                                  LABELS[k] if k < len(LABELS) else f"E{k + 1}", interval))
    return result


def passive_equilibrium(total_length: float, parameters) -> float:
    """The muscle length where ``FT(L - LM) = FPE(LM)`` (model.md §6).

    Parameters
    ----------
    total_length : float
        L [m], longer than the tendon's slack length and at most the input limit of
        ``parameters`` (:func:`musclelab.domain.input_limits`).
    parameters : MuscleParameters
        The muscle–tendon unit.

    Returns
    -------
    float
        LM [m]. Where both forces are zero on an interval (``L < L0M + LsT``), the lower end of
        that interval, ``LM = L - LsT`` (the tendon just taut), as the thesis does.

    Examples
    --------
    >>> import musclelab as ml
    >>> round(ml.passive_equilibrium(0.415, ml.soleus()), 4)
    0.04
    """
    p = check_parameters(parameters)
    L = check_range("total_length", total_length, 0.0, input_limits(p)["total_length"],
                    unit="m", low_inclusive=False)
    LsT, L0M = p.tendon_slack_length, p.resting_muscle_length
    if L <= LsT:
        raise ValueError(
            f"total_length = {L:.6g} m is out of range: allowed value > {LsT:.6g} m "
            "(the tendon slack length; a shorter system has no passive equilibrium)"
        )
    if L - LsT <= L0M:
        return L - LsT
    c = curves_for(p)
    return brentq(lambda LM: c.tendon.scalar(L - LM) - c.parallel.scalar(LM), L0M, L - LsT,
                  xtol=1e-14)
