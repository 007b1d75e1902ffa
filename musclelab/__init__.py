"""musclelab: an evolution law for the contractile element of a Hill-type muscle, solved exactly.

See ``docs/model.md`` (the model; "model.md §N" in the code means its section N),
``docs/api.md`` (this API) and the README.

>>> import musclelab as ml
>>> res = ml.simulate(ml.Isometric(0.423, 0.048, activation=1.0), ml.soleus())
>>> round(float(res.tendon_force[-1]))
1434
"""

import importlib

from . import io
from .comparison import Comparison, ComparisonSummary, compare
from .domain import ModelDomainError
from .energy import EnergyAudit, energy_audit
from .equilibria import Equilibrium, equilibria, passive_equilibrium
from .experiments import EXPERIMENTS, Generic, Isometric, Isotonic, QuickRelease
from .force_velocity import ForceVelocity, force_velocity
from .formulations import ElasticHill, EvolutionLaw, Formulation, RigidHill
from .inverse import RequiredActivation, required_activation
from .joint import (
    Ankle,
    HoldingLine,
    JointResult,
    MovementActivation,
    Posture,
    TorqueCurves,
    holding_activations,
    movement_activation,
    simulate_joint,
    static_postures,
    torque_curves,
)
from .parameters import (
    PRESETS,
    MuscleParameters,
    gastrocnemius_medialis,
    parameter_info,
    preset,
    soleus,
    soleus_delp1990,
    tibialis_anterior,
)
from .profiles import (
    constant_activation,
    exponential_length,
    ramp_activation,
    sampled_activation,
    sampled_length,
    step_activation,
)
from .result import COLUMNS, Event, Measure, Result
from .rigid_tendon import RigidTendonAnalysis, rigid_tendon_analysis
from .simulation import simulate
from .sweeps import Sweep, sweep

__version__ = "0.1.0"


def __getattr__(name):
    # ``ml.ui`` on first use: the solver never imports the widget stack unless asked to.
    if name == "ui":
        return importlib.import_module(".ui", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

__all__ = [
    "Ankle", "COLUMNS", "Comparison", "ComparisonSummary", "EXPERIMENTS", "ElasticHill",
    "EnergyAudit", "Equilibrium", "Event", "EvolutionLaw", "ForceVelocity", "Formulation",
    "Generic", "HoldingLine", "Isometric", "Isotonic", "JointResult", "Measure",
    "ModelDomainError", "MovementActivation", "MuscleParameters", "PRESETS", "Posture",
    "QuickRelease", "RequiredActivation", "Result", "RigidHill", "RigidTendonAnalysis", "Sweep",
    "TorqueCurves",
    "compare", "constant_activation", "energy_audit", "equilibria", "exponential_length",
    "force_velocity", "gastrocnemius_medialis", "holding_activations", "io", "movement_activation",
    "parameter_info", "passive_equilibrium", "preset", "ramp_activation", "required_activation",
    "rigid_tendon_analysis", "sampled_activation", "sampled_length", "simulate", "simulate_joint",
    "soleus", "soleus_delp1990", "static_postures", "step_activation", "sweep",
    "tibialis_anterior", "torque_curves",
]
