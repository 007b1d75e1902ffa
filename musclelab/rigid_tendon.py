"""The thesis's comparison with a rigid-tendon Hill model, recreated without AnyBody (model.md §9).

The thesis fed the evolution law's total-length and tendon-force histories to AnyBody's
3-element muscle, which assumes the tendon rigid in speed (``dLT/dt = 0``), read back the
activation that model needs, and re-ran the evolution law with it. :func:`rigid_tendon_analysis`
does the same with open code and the same curves:

* the **required activation** of the rigid-tendon model,
  ``phi3E = (FT - FPE(LM)) / (F0M fL(LM) fV(v))`` with ``LM = L - LT(FT)`` (the tendon's
  inverse) and ``v = dL/dt``;
* the **virtual activation** ``FT / FM`` of the run (force needed over force available);
* the evolution law **re-run** with ``phi3E`` as its input, and the **lag** of its tendon force
  behind the original one (the delay at half response, :func:`musclelab.response.lag`);
* the **work figures** (J) and force–time integrals (N·s), each with its meaning.

Where ``phi3E`` leaves [0, 1] the rigid model cannot follow the run; the spans are reported
(``outside``, ``message``), never clipped silently. The re-run takes ``phi3E`` clipped to
[0, 1] there and says so. It starts where the run started (a classic model's run may start
elsewhere than its experiment asked); where the evolution law cannot start there, the analysis
says why and has no re-run.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from .comparison import external_work
from .curves import curves_for
from .domain import ModelDomainError
from .profiles import SampledProfile
from .response import integral, lag, spans
from .result import Measure, Result, run_parameters
from .simulation import simulate

#: phi3E this close outside [0, 1] counts as inside: at full activation the rigid model's steady
#: state needs phi3E = 1 exactly, computed through the tendon's inverse and the curves.
ACTIVATION_ROUNDING = 1e-6


#: A figure with its unit and what it means (the name these figures had first).
LabelledValue = Measure


@dataclass(frozen=True)
class RigidTendonAnalysis:
    """What a rigid-tendon (3-element) Hill model needs to follow a run (model.md §9).

    Arrays on the run's samples ``t`` [s]: ``activation`` (the run's input phi),
    ``virtual_activation`` (FT/FM, inf where FM = 0 < FT), ``required_activation`` (phi3E:
    ``+inf``/``-inf`` where the rigid model has no force at that speed, ``nan`` where it
    needs none and has none), ``muscle_length`` [m] and ``contraction_speed`` [m/s] of the
    rigid model (``L - LT(FT)`` and ``dL/dt``). ``outside``: the time spans ``(start, end)``
    [s] where phi3E is not in [0, 1]; ``message`` says so in words. ``rerun``: the evolution
    law with phi3E (clipped to [0, 1]) as input, from the run's first state (None where the
    law cannot start there; ``message`` says why); ``lag`` [s]: the delay of its response
    (what the experiment leaves free, its description's ``response``) behind the run's at
    half response (None if it does not change or there is no re-run). ``figures``:
    :class:`~musclelab.result.Measure` by name.

    Parameters
    ----------
    t, activation, virtual_activation, required_activation, muscle_length, \
contraction_speed : numpy.ndarray
        As above, on the run's samples.
    outside : tuple
        ``(start, end)`` spans [s] where phi3E leaves [0, 1].
    message : str
        The comparison in words.
    rerun : Result or None
        The evolution law with phi3E as input.
    lag : float or None
        The re-run's delay at half response [s].
    figures : mapping
        Name -> Measure.
    """

    t: np.ndarray
    activation: np.ndarray
    virtual_activation: np.ndarray
    required_activation: np.ndarray
    muscle_length: np.ndarray
    contraction_speed: np.ndarray
    outside: tuple
    message: str
    rerun: Result | None = field(repr=False)
    lag: float | None
    figures: MappingProxyType


def required_activation(result: Result, parameters=None):
    """``(phi3E, LM, v)`` of the rigid-tendon model for the histories of ``result``.

    Parameters
    ----------
    result : Result
        A run.
    parameters : MuscleParameters, optional
        The run's parameter set (default: ``result.parameters``).

    Returns
    -------
    tuple of numpy.ndarray
        phi3E [1], the rigid model's muscle length ``L - LT(FT)`` [m] and its speed ``dL/dt``
        [m/s] on the run's samples.
    """
    p = run_parameters(result, parameters, what="the rigid-tendon analysis")
    c = curves_for(p)
    FT = result.tendon_force
    LM = result.total_length - c.tendon.length(FT)
    v = result.contraction_speed + result.tendon_speed  # dL/dt
    with np.errstate(divide="ignore", invalid="ignore"):
        phi = (FT - c.parallel(LM)) / (p.max_isometric_force * c.force_length(LM)
                                       * c.force_velocity(v))
    return phi, LM, v


def _words(t, phi, outside) -> str:
    if not outside:
        return ("The rigid-tendon model follows the whole run with an activation between 0 "
                "and 1.")
    parts = []
    for start, end in outside:
        inside = (t >= start) & (t <= end)
        values = phi[inside]
        finite = values[np.isfinite(values)]
        if np.any(np.isposinf(values)) or (finite.size and finite.max() > 1.0):
            need = ("more than full activation" + (f" (up to {finite.max():.3g})"
                                                    if finite.size and finite.max() > 1
                                                    and not np.any(np.isposinf(values))
                                                    else ", or no finite one"))
        elif np.any(np.isneginf(values)) or (finite.size and finite.min() < 0.0):
            need = "a negative activation (the muscle would have to push)"
        else:
            need = "an activation it cannot define (no force at that length and speed)"
        parts.append(f"from {start:.3f} to {end:.3f} s it would need {need}")
    return ("The rigid-tendon model cannot follow this run: " + "; ".join(parts) + ". The "
            "re-run of the evolution law takes the activation clipped to [0, 1] there.")


def rigid_tendon_analysis(result: Result, parameters=None) -> RigidTendonAnalysis:
    """Recreate the thesis's comparison for ``result`` (model.md §9).

    Parameters
    ----------
    result : Result
        A run with at least 2 samples, usually of the evolution law (any formulation's works:
        phi3E is what a rigid-tendon model needs to reproduce its histories).
    parameters : MuscleParameters, optional
        The run's parameter set (default: ``result.parameters``; another set is refused).

    Returns
    -------
    RigidTendonAnalysis
        phi3E, the virtual activation, the re-run and its lag, and the work figures.

    Examples
    --------
    >>> import musclelab as ml
    >>> res = ml.simulate(ml.Isometric(0.423, 0.048, 1.0), ml.soleus())
    >>> a = ml.rigid_tendon_analysis(res)
    >>> a.lag > 0, a.outside == ()
    (True, True)
    """
    p = run_parameters(result, parameters, what="the rigid-tendon analysis")
    if result.t.size < 2:
        raise ValueError("the run has fewer than 2 samples: nothing to compare")
    t = result.t
    phi3, LM, v = required_activation(result, p)
    outside = spans(t, ~((phi3 >= -ACTIVATION_ROUNDING) & (phi3 <= 1.0 + ACTIVATION_ROUNDING)))
    rerun_input = np.clip(np.nan_to_num(phi3, nan=0.0, posinf=1.0, neginf=0.0), 0.0, 1.0)
    # phi3E at every sample of a run of a smooth model: its knots are no corners (a step
    # onto each, one per sample, made the re-run 10-15 times slower for 1e-9 m)
    activation = SampledProfile(t, rerun_input, name_t="the run's times",
                                name_y="phi3E, clipped to [0, 1]", quantity="activation",
                                knots_are_corners=False)
    experiment = dataclasses.replace(result.experiment, activation=activation,
                                     initial_muscle_length=float(result.muscle_length[0]))
    message = _words(t, phi3, outside)
    try:
        rerun = simulate(experiment, p, duration=float(t[-1]), samples=int(t.size))
    except ModelDomainError as err:
        rerun, delay = None, None
        message += f" The evolution law cannot be re-run from this run's start: {err}"
    else:
        n = min(rerun.t.size, t.size)
        free = result.experiment.description.response  # what the experiment leaves free
        y, y_rerun = getattr(result, free), getattr(rerun, free)
        delay = lag(t[:n], y_rerun[:n], y[:n], float(y[0])) if n > 1 else None
    FT, speed = result.tendon_force, result.contraction_speed
    figures = {
        "work_on_unit": LabelledValue(
            external_work(result), "J", "work done on the muscle-tendon unit by the "
            "change of its total length, ∫ FT dL"),
        "muscle_work": LabelledValue(
            -integral(FT * speed, t), "J", "mechanical work of the muscle, -∫ FT v dt "
            "(positive while it shortens under load)"),
        "impulse": LabelledValue(
            integral(FT, t), "N·s", "force-time integral of the tendon force, ∫ FT dt"),
    }
    if rerun is not None:
        figures["rerun_impulse"] = LabelledValue(
            integral(rerun.tendon_force, rerun.t), "N·s", "the same for the evolution law "
            "re-run with the rigid model's activation")
        figures["rerun_muscle_work"] = LabelledValue(
            -integral(rerun.tendon_force * rerun.contraction_speed, rerun.t), "J",
            "mechanical work of the muscle in the re-run")
    figures["required_activation_integral"] = LabelledValue(
        integral(rerun_input, t), "s", "∫ phi3E dt (clipped to [0, 1]) against "
        f"∫ phi dt = {integral(result.activation, t):.4g} s of the run")
    return RigidTendonAnalysis(
        t=t, activation=result.activation, virtual_activation=result.virtual_activation,
        required_activation=phi3, muscle_length=LM, contraction_speed=v, outside=outside,
        message=message, rerun=rerun, lag=delay, figures=MappingProxyType(figures))
