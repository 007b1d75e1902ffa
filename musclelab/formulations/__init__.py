"""The muscle formulations musclelab has (model.md §5, §9), and their registry.

========================  ===========================================================
``"evolution"``           the evolution law (model.md §5), the default everywhere
``"elastic_hill"``        classic Hill with an elastic tendon (OpenSim's equilibrium muscle)
``"rigid_hill"``          classic Hill with a tendon rigid in speed (AnyBody's 3-element muscle)
========================  ===========================================================

All of them share the parameter set's curves (:func:`~musclelab.curves.curves_for`), so the
only difference between them is the formulation itself. :mod:`.base` declares what a
formulation provides (:class:`~.base.Formulation`, :class:`~.base.Solver`); a class that has it
works everywhere the evolution law does (``ml.simulate(..., model=TheClass)``).
"""

from __future__ import annotations

from .base import FORMULATION_MEMBERS, Formulation, OdeFormulation, Solver
from .elastic_hill import ElasticHill
from .evolution import EvolutionLaw
from .rigid_hill import RigidHill

#: Name -> formulation class, in the order comparisons show them.
REGISTRY = {cls.name: cls for cls in (EvolutionLaw, ElasticHill, RigidHill)}
NAMES = tuple(REGISTRY)


def _choices() -> str:
    return f"one of {', '.join(repr(n) for n in NAMES)} or a formulation class"


def formulation_class(model):
    """The class of ``model``: one of :data:`NAMES`, or a formulation class itself.

    Parameters
    ----------
    model : str or type
        A registered name or a class.

    Returns
    -------
    type
    """
    if isinstance(model, str):
        try:
            return REGISTRY[model]
        except KeyError:
            raise ValueError(f"model must be {_choices()}; got {model!r}") from None
    if isinstance(model, type):
        return model
    raise ValueError(f"model must be {_choices()}; got {model!r}")


def get_formulation(model, parameters):
    """``model`` (a name or a class) built for ``parameters``.

    Parameters
    ----------
    model : str or type
        A registered name or a formulation class.
    parameters : MuscleParameters
        The parameter set.

    Returns
    -------
    Formulation
        A class of the user's own is checked for every member a formulation needs.
    """
    cls = formulation_class(model)
    law = cls(parameters)
    if cls not in REGISTRY.values():
        missing = [m for m in FORMULATION_MEMBERS if not hasattr(law, m)]
        if missing:
            raise ValueError(f"{cls.__name__} is not a formulation: it lacks "
                             f"{', '.join(missing)} (see musclelab.formulations.base."
                             "Formulation)")
    return law


__all__ = ["NAMES", "REGISTRY", "ElasticHill", "EvolutionLaw", "Formulation",
           "OdeFormulation", "RigidHill", "Solver", "formulation_class", "get_formulation"]
