"""Hill's force–velocity curve recreated from quick releases (model.md §6, §9).

A quick release (:class:`~musclelab.QuickRelease`) holds the active unit at its total length
until the release time ``t_r`` and then puts a constant load ``F`` on the tendon; the muscle's
speed just after the release (the measure ``"release_speed"``) is the speed the formulation
gives for that load at the state the hold left. Released to many loads from the same hold, the
speeds trace the force–velocity relation the formulation implies at that state. For the
evolution law (model.md §5), with ``LM`` the muscle length at the release,

    dLM/dt = b (F - FPE(LM) - phi F0M fL(LM)) / (F - FPE(LM) + a),

which is Hill's hyperbola ``(F + a)(v + b) = (F0M + a) b`` (``v = -dLM/dt``, the shortening
speed) where ``phi fL(LM) = 1`` and the parallel element is slack. The elastic-Hill model's
relation has ``a phi fL`` in the denominator instead of ``a`` (model.md §9): the two agree at
zero speed whatever ``phi fL``, and everywhere where ``phi fL = 1``.

:func:`force_velocity` runs the releases to every load by both formulations as one
:func:`musclelab.sweep` (:func:`_release_runs`; each lane's measure ``release_speed``) and
returns a :class:`ForceVelocity`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .curves import curves_for
from .domain import ModelDomainError
from .experiments import Isometric, QuickRelease
from .parameters import MuscleParameters, check_parameters
from .profiles import as_activation
from .simulation import MAX_DURATION, simulate
from .sweeps import sweep
from .validation import check_range

#: Loads of the default sweep.
DEFAULT_LOAD_COUNT = 50
#: The default loads run from 0 to this multiple of the isometric force at the release (a few
#: lengthening releases above it).
LOAD_SPAN = 1.25
#: Fewest and most loads one call takes.
MIN_LOADS, MAX_LOADS = 2, 1000
#: Each release is run until this long after it [s]: its speed is read at the release itself.
AFTER_RELEASE = 1e-3
#: The formulations whose releases are run: the evolution law and the elastic-Hill model.
MODELS = ("evolution", "elastic_hill")


@dataclass(frozen=True)
class ForceVelocity:
    """Quick releases to many loads from one hold: the force–velocity relation at the release.

    Speeds are ``dLM/dt`` [m/s], as everywhere in musclelab: negative while the muscle
    shortens. Hill's shortening speed is ``v = -dLM/dt`` (:attr:`shortening_speed`).

    Parameters
    ----------
    parameters : MuscleParameters
        The muscle.
    total_length, initial_muscle_length, release_time : float
        The hold: L [m], LM at t = 0 [m], t_r [s].
    load : numpy.ndarray
        The loads F [N], increasing.
    release_speed : numpy.ndarray
        The evolution law's speed dLM/dt just after each release [m/s] (the measure
        ``"release_speed"``; NaN where that release could not run, see ``refused``).
    elastic_hill_speed : numpy.ndarray
        The same releases run with ``model="elastic_hill"`` [m/s] (from that model's own
        hold).
    muscle_length_at_release : float
        LM(t_r) [m] of the evolution law, the same for every load (the hold is).
    force_before_release : float
        The tendon force FT(L - LM(t_r)) just before the release [N].
    activation_at_release : float
        phi(t_r).
    force_length_factor : float
        fL(LM(t_r)).
    passive_force : float
        FPE(LM(t_r)) [N].
    elastic_hill_muscle_length_at_release : float
        LM(t_r) [m] of the elastic-Hill model's hold (the same once the hold has settled:
        both formulations have the same steady states).
    refused : tuple of str
        Why a release could not run, one sentence each (none: every one ran).
    """

    parameters: MuscleParameters
    total_length: float
    initial_muscle_length: float
    release_time: float
    load: np.ndarray
    release_speed: np.ndarray
    elastic_hill_speed: np.ndarray
    muscle_length_at_release: float
    force_before_release: float
    activation_at_release: float
    force_length_factor: float
    passive_force: float
    elastic_hill_muscle_length_at_release: float
    refused: tuple[str, ...] = ()

    @property
    def phi_fl(self) -> float:
        """phi fL(LM) at the release: where it is 1 the law's relation is Hill's hyperbola."""
        return self.activation_at_release * self.force_length_factor

    @property
    def steady_force(self) -> float:
        """tau0 = phi F0M fL(LM) at the release [N] (model.md §5)."""
        return self.phi_fl * self.parameters.max_isometric_force

    @property
    def isometric_force(self) -> float:
        """FPE + tau0 at the release [N]: the load the muscle holds at zero speed."""
        return self.passive_force + self.steady_force

    @property
    def shortening_speed(self) -> np.ndarray:
        """Hill's shortening speed v = -dLM/dt of the evolution law's releases [m/s]."""
        return -self.release_speed

    def hill_speed(self, load=None) -> np.ndarray:
        """Hill's hyperbola ``(F + a)(v + b) = (F0M + a) b`` as ``dLM/dt = b (F - F0M) / (F + a)``
        [m/s] (model.md §9: ``f_V`` with ``phi fL = 1``, no parallel force).

        Parameters
        ----------
        load : array_like, optional
            F [N], >= 0 (default: :attr:`load`).

        Returns
        -------
        numpy.ndarray
            dLM/dt [m/s]: negative (shortening) below F0M, tending to ``b`` above it.
        """
        F = self.load if load is None else _loads(load, limit=MAX_LOADS)
        p = self.parameters
        return p.hill_b * (F - p.max_isometric_force) / (F + p.hill_a)


def force_velocity(p: MuscleParameters, total_length: float, initial_muscle_length: float,
                   release_time: float, loads=None, activation=1.0) -> ForceVelocity:
    """Quick releases from one hold to many loads: the speed just after each against its load.

    Each load ``F`` is a :class:`~musclelab.QuickRelease` of ``p`` (held at ``total_length``
    from ``initial_muscle_length`` until ``release_time``, then ``F``), run with the evolution
    law and with the elastic-Hill model; its speed is the run's measure ``"release_speed"``,
    ``dLM/dt = b (tau - tau0) / (tau + a)`` with ``tau = F - FPE(LM)`` and
    ``tau0 = phi F0M fL(LM)`` at the release (model.md §5, §6; ``a phi fL`` for ``a`` in the
    elastic-Hill model, §9).

    Parameters
    ----------
    p : MuscleParameters
        The muscle.
    total_length : float
        L [m] held until the release.
    initial_muscle_length : float
        LM at t = 0 [m], shorter than ``total_length``.
    release_time : float
        t_r [s], ``0 <= t_r <= 9999``.
    loads : array_like, optional
        The loads F [N], each ``>= 0``, 2 to 1000 of them (sorted); default 50 from 0 to 1.25
        times the isometric force ``FPE + phi F0M fL`` at the release (F0M where that is
        below 1 % of F0M).
    activation : float or Profile, optional
        phi, a level in [0, 1] or a time profile (default 1).

    Returns
    -------
    ForceVelocity
        The loads, both formulations' speeds and the state at the release.

    Raises
    ------
    ValueError
        An input out of range (the message names it, its value and the range allowed), or a
        hold that stops before the release.

    Examples
    --------
    >>> import musclelab as ml
    >>> fv = ml.force_velocity(ml.soleus(), 0.4349, 0.04, 0.3, loads=[0.0, 849.0])
    >>> [round(float(v), 3) for v in fv.release_speed]
    [-0.4, -0.127]
    """
    p = check_parameters(p)
    release_time = check_range("release_time", release_time, 0.0, MAX_DURATION - 1.0,
                               unit="s")
    # the experiment checks the lengths and the activation, naming each
    QuickRelease(total_length, initial_muscle_length, release_time, 0.0, activation)
    LM, force_before = _held_state(p, total_length, initial_muscle_length, release_time,
                                   activation)
    curves = curves_for(p)
    phi = float(as_activation(activation).scalar(release_time))
    fl = float(curves.force_length.scalar(LM))
    passive = float(curves.parallel.scalar(LM))
    if loads is None:
        isometric = passive + phi * p.max_isometric_force * fl
        top = isometric if isometric >= 0.01 * p.max_isometric_force else p.max_isometric_force
        F = np.linspace(0.0, LOAD_SPAN * top, DEFAULT_LOAD_COUNT)
    else:
        F = np.sort(_loads(loads, limit=MAX_LOADS))
        if F.size < MIN_LOADS:
            raise ValueError(f"loads has {F.size} value(s): allowed {MIN_LOADS} to "
                             f"{MAX_LOADS} loads")
    speeds, refused = _release_runs(p, total_length, initial_muscle_length, release_time, F,
                                    activation)
    LM_hill, _ = _held_state(p, total_length, initial_muscle_length, release_time, activation,
                             model="elastic_hill", must_hold=False)
    return ForceVelocity(p, float(total_length), float(initial_muscle_length),
                         float(release_time), F, speeds["evolution"], speeds["elastic_hill"],
                         float(LM), float(force_before), phi, fl, passive, float(LM_hill),
                         tuple(refused))


def _loads(loads, *, limit: int) -> np.ndarray:
    """``loads`` as a float array, each a finite number >= 0 (ValueError naming the first that
    is not), at most ``limit`` of them."""
    values = np.atleast_1d(np.asarray(loads, dtype=object)).ravel()
    if values.size > limit:
        raise ValueError(f"loads has {values.size} values: allowed {MIN_LOADS} to {limit}")
    return np.array([check_range(f"loads[{i}]", value, 0.0, None, unit="N")
                     for i, value in enumerate(values)], dtype=float)


def _held_state(p, total_length, initial_muscle_length, release_time, activation, *,
                model="evolution", must_hold=True):
    """LM and FT at the end of the hold, just before the release, with ``model``; where the
    hold stops early, a ValueError (``must_hold``) or NaN."""
    if release_time == 0.0:
        LM = float(initial_muscle_length)
        return LM, float(curves_for(p).tendon.scalar(total_length - LM))
    try:
        held = simulate(Isometric(total_length, initial_muscle_length, activation), p,
                        duration=release_time, samples=2, model=model)
        if not held.ok:
            raise ValueError(f"the hold stops before the release at release_time = "
                             f"{release_time:g} s: {held.message}")
    except (ModelDomainError, ValueError):
        if must_hold:
            raise
        return math.nan, math.nan
    return float(held.muscle_length[-1]), float(held.tendon_force[-1])


def _release_runs(p, total_length, initial_muscle_length, release_time, loads, activation):
    """The speed just after each release (measure ``"release_speed"``) per formulation of
    :data:`MODELS`, NaN where a run could not reach the release; and why, in words: the
    releases to every load by both formulations, one :func:`musclelab.sweep`."""
    experiments = [QuickRelease(total_length, initial_muscle_length, release_time, float(F),
                                activation) for F in loads]
    runs = sweep(experiments * len(MODELS), p, duration=release_time + AFTER_RELEASE,
                 samples=2, model=[model for model in MODELS for _ in loads])
    measured = runs.measures.get("release_speed", np.full(len(runs), np.nan))
    speeds, refused = {}, []
    for k, model in enumerate(MODELS):
        lanes = range(k * loads.size, (k + 1) * loads.size)
        speeds[model] = np.array([measured[i] for i in lanes], dtype=float)
        for F, i in zip(loads, lanes):
            if runs.refused[i]:
                why = runs.message[i].split(" refused: ", 1)[-1]
                refused.append(f"F = {F:.0f} N ({model}): {why}")
            elif math.isnan(measured[i]):
                refused.append(f"F = {F:.0f} N ({model}): the run stopped before the "
                               f"release: {runs.message[i]}")
    return speeds, refused
