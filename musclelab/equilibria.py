"""``equilibria``: the steady states A, B, C of an experiment (model.md §7).

The points where the muscle's force at zero speed, ``FPE(LM) + phi F0M fL(LM)``, meets the
experiment's load line (:mod:`musclelab.statics`), for the activation and the load line at a
time (by default their long-run values).
"""

from __future__ import annotations

from .experiments import check_experiment
from .formulations import get_formulation
from .parameters import check_parameters
from .statics import Equilibrium, intersections, muscle_line, passive_equilibrium
from .validation import check_range

__all__ = ["Equilibrium", "equilibria", "passive_equilibrium"]


def equilibria(experiment, parameters, *, time: float | None = None,
               model="evolution") -> list[Equilibrium]:
    """All intersections of the zero-speed muscle curve with the load line, sorted by length.

    Parameters
    ----------
    experiment : Isometric, Isotonic, Generic or another experiment of ``ml.EXPERIMENTS``
        Gives the load line (the tendon curve at its total length, or the load) and the
        activation.
    parameters : MuscleParameters
        The muscle–tendon unit.
    time : float, optional
        Time in s (>= 0) at which the activation and the load line are taken (a prescribed
        L(t) moves the line; a quick release changes it at the release); by default the
        long-run value of each (a constant activation is its own).
    model : str or class, optional
        The formulation (see :mod:`musclelab.formulations`). The evolution law and the classic
        Hill model with an elastic tendon share their steady states (zero speed means
        ``tau = tau0`` in both); the rigid-tendon model has none of its own (it follows its
        load at once) and is refused.

    Returns
    -------
    list of Equilibrium
        Sorted by muscle length and labelled A, B, C, ... in that order.

    Examples
    --------
    >>> import musclelab as ml
    >>> [(e.label, round(e.muscle_length, 4), e.kind, e.physical)
    ...  for e in ml.equilibria(ml.Isotonic(1300.0, 0.025), ml.soleus())]
    [('A', 0.0318, 'stable', True), ('B', 0.0482, 'unstable', True), ('C', 0.063, 'stable', False)]
    """
    check_experiment(experiment)
    check_parameters(parameters)
    law = get_formulation(model, parameters)
    if not law.has_equilibria:
        raise ValueError(f"the {law.title} has no equilibria of its own: its muscle follows "
                         "the load at once (model.md §9); use model='evolution' or "
                         "'elastic_hill'")
    if time is not None:
        time = check_range("time", time, 0.0, None, unit="s")
    profile = experiment.activation_profile
    phi = profile.final if time is None else profile.scalar(time)
    if phi is None:
        raise ValueError("this activation profile has no long-run value; pass time= (in s)")
    line = experiment.loading(parameters).load_line(time)
    return intersections(line, muscle_line(law.curves, phi), parameters)
