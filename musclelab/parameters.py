"""Muscle–tendon parameter sets (model.md §3).

:class:`MuscleParameters` is a frozen dataclass in SI units whose fields carry, as metadata, the
paper's symbol, the unit, a one-line meaning, the range the model accepts and a slider range for
the dashboard. Presets are functions that return a fresh, validated set and cite their source.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from .validation import check_range


def _param(symbol, unit, meaning, allowed, slider):
    return field(
        metadata={
            "symbol": symbol,
            "unit": unit,
            "meaning": meaning,
            "allowed": allowed,  # (low, high): the model accepts low <= value <= high
            "low_inclusive": True,
            "slider": slider,  # (min, max, step) for a dashboard control, in SI units
        }
    )


@dataclass(frozen=True)
class MuscleParameters:
    """Parameters of the muscle–tendon unit, SI units, names as in model.md §3.

    Every field is checked on construction (also through :func:`dataclasses.replace`): finite,
    inside its allowed range, and ``min_muscle_length < optimal_muscle_length <
    max_muscle_length``. A bad value raises :class:`ValueError` naming the field, the value and
    the allowed range. Nothing is adjusted silently.

    Parameters
    ----------
    max_isometric_force : float
        F0M [N].
    min_muscle_length, optimal_muscle_length, max_muscle_length : float
        LM_min, LM_opt, LM_max [m]: where the force-length curve is fitted to 0.01, 1, 0.01.
    resting_muscle_length : float
        L0M [m]: the parallel element is slack below it.
    tendon_slack_length : float
        LsT [m]: the tendon is slack below it.
    tendon_strain_at_max_force : float
        eps0 [1]: the tendon's strain at FT = F0M.
    tendon_shape : float
        J [1]: the shape factor of the tendon curve.
    pe_c1 : float
        c1 [N m]: the parallel element's strain-energy factor.
    pe_c2 : float
        c2 [1]: the parallel element's strain-energy exponent.
    fibre_twitch : float
        vmax / LM_opt [1/s].
    name : str, optional
        A label of the set (not compared).

    Examples
    --------
    >>> import musclelab as ml
    >>> p = ml.soleus()
    >>> round(p.max_contraction_speed, 6), round(p.hill_a, 3), round(p.hill_b, 6)
    (0.4, 707.5, 0.1)
    """

    # Allowed ranges: what the model computes (tests/test_properties.py draws parameter sets
    # from them), wider than any muscle; a tendon strain of 0.1 %, a 1 mm tendon or a twitch
    # of 0.1 1/s are already far outside physiology. Slider ranges: what the dashboard offers.
    max_isometric_force: float = _param(
        "F0M", "N", "maximum isometric force at optimal length", (1.0, 1e5), (100.0, 6000.0, 10.0)
    )
    min_muscle_length: float = _param(
        "LM_min", "m", "below it the contractile element makes (almost) no force",
        (1e-3, 1.0), (0.005, 0.1, 0.0005),
    )
    optimal_muscle_length: float = _param(
        "LM_opt", "m", "peak of the active force-length curve", (1e-3, 1.0), (0.01, 0.15, 0.0005)
    )
    max_muscle_length: float = _param(
        "LM_max", "m", "above it the contractile element makes (almost) no force",
        (1e-3, 1.0), (0.015, 0.25, 0.0005),
    )
    resting_muscle_length: float = _param(
        "L0M", "m", "the parallel element is slack below it", (1e-3, 1.0), (0.012, 0.2, 0.0005)
    )
    tendon_slack_length: float = _param(
        "LsT", "m", "the tendon is slack below it", (1e-3, 2.0), (0.05, 0.6, 0.001)
    )
    tendon_strain_at_max_force: float = _param(
        "eps0", "1", "tendon strain at which FT = F0M", (1e-3, 1.0), (0.01, 0.15, 0.001)
    )
    tendon_shape: float = _param(
        "J", "1", "shape factor of the tendon curve", (0.01, 50.0), (0.5, 10.0, 0.1)
    )
    pe_c1: float = _param(
        "c1", "N m", "parallel-element strain-energy factor", (1e-3, 1e5), (1.0, 100.0, 0.5)
    )
    pe_c2: float = _param(
        "c2", "1", "parallel-element strain-energy exponent", (1e-3, 50.0), (0.1, 5.0, 0.1)
    )
    fibre_twitch: float = _param(
        "vmax/LM_opt", "1/s", "maximum contraction speed in optimal lengths per second",
        (0.1, 100.0), (1.0, 25.0, 0.5),
    )
    name: str = field(default="custom", compare=False, metadata={"meaning": "label of the set"})

    def __post_init__(self):
        for f in dataclasses.fields(self):
            if "allowed" not in f.metadata:
                continue
            low, high = f.metadata["allowed"]
            unit = "" if f.metadata["unit"] == "1" else f.metadata["unit"]
            value = check_range(f.name, getattr(self, f.name), low, high, unit=unit,
                                low_inclusive=f.metadata["low_inclusive"])
            object.__setattr__(self, f.name, value)
        if not isinstance(self.name, str):
            raise ValueError(f"name must be a string (a label of the set), got {self.name!r}")
        if not self.min_muscle_length < self.optimal_muscle_length < self.max_muscle_length:
            raise ValueError(
                "muscle lengths must satisfy min_muscle_length < optimal_muscle_length < "
                f"max_muscle_length; got {self.min_muscle_length:.6g} m, "
                f"{self.optimal_muscle_length:.6g} m, {self.max_muscle_length:.6g} m"
            )

    # --- derived quantities (model.md §3) -------------------------------------------------
    @property
    def max_contraction_speed(self) -> float:
        """``vmax = fibre_twitch * LM_opt`` in m/s."""
        return self.fibre_twitch * self.optimal_muscle_length

    @property
    def hill_a(self) -> float:
        """Hill's force constant ``a = 0.25 F0M`` in N."""
        return 0.25 * self.max_isometric_force

    @property
    def hill_b(self) -> float:
        """Hill's speed constant ``b = 0.25 vmax`` in m/s."""
        return 0.25 * self.max_contraction_speed

    @property
    def tendon_length_at_max_force(self) -> float:
        """``L0T = LsT (1 + eps0)`` in m: the tendon length at which FT = F0M."""
        return self.tendon_slack_length * (1.0 + self.tendon_strain_at_max_force)

    @property
    def damping_constant(self) -> float:
        """``k_hat = F0M / vmax`` in N s/m (model.md §3)."""
        return self.max_isometric_force / self.max_contraction_speed

    def describe(self) -> str:
        """A short table of the set, one field per line, with symbols and units."""
        rows = [f"{self.name}:"]
        for f in dataclasses.fields(self):
            if "symbol" in f.metadata:
                rows.append(
                    f"  {f.name:28s} {f.metadata['symbol']:12s} "
                    f"{getattr(self, f.name):10.6g} {f.metadata['unit']}"
                )
        return "\n".join(rows)


def check_parameters(parameters) -> MuscleParameters:
    """Return ``parameters`` if it is a :class:`MuscleParameters`; else raise ValueError.

    Parameters
    ----------
    parameters : object
        What a caller passed as the parameter set.

    Returns
    -------
    MuscleParameters
        The same object.
    """
    if not isinstance(parameters, MuscleParameters):
        raise ValueError(f"parameters must be a MuscleParameters (e.g. ml.soleus()), "
                         f"got {type(parameters).__name__}")
    return parameters


def parameter_info(name: str) -> dict:
    """Metadata of one field of :class:`MuscleParameters`.

    Parameters
    ----------
    name : str
        The field's name, e.g. ``"max_isometric_force"``.

    Returns
    -------
    dict
        ``symbol``, ``unit``, ``meaning``, ``allowed`` (the range the model accepts) and
        ``slider`` (the range and step the dashboard offers), SI units.
    """
    for f in dataclasses.fields(MuscleParameters):
        if f.name == name:
            return dict(f.metadata)
    raise ValueError(f"unknown muscle parameter {name!r}; known: {', '.join(PARAMETER_NAMES)}")


PARAMETER_NAMES = tuple(
    f.name for f in dataclasses.fields(MuscleParameters) if "symbol" in f.metadata
)


def soleus() -> MuscleParameters:
    """The generic soleus of the thesis (Rodríguez Roca 2019, §3.3; model.md §3).

    Returns
    -------
    MuscleParameters
        A fresh, validated set, named "soleus".
    """
    return MuscleParameters(
        max_isometric_force=2830.0,
        min_muscle_length=0.02,
        optimal_muscle_length=0.04,
        max_muscle_length=0.06,
        resting_muscle_length=0.048,
        tendon_slack_length=0.375,
        tendon_strain_at_max_force=0.053,
        tendon_shape=3.0,
        pe_c1=15.0,
        pe_c2=1.5,
        fibre_twitch=10.0,
        name="soleus",
    )


def _scaled_from_soleus(name, max_isometric_force, optimal_muscle_length, tendon_slack_length):
    """A set with published F0M, LM_opt, LsT and the shape values scaled as for the soleus.

    Shape lengths follow the soleus ratios (L0M = 1.2 LM_opt, LM_min = 0.5 LM_opt,
    LM_max = 1.5 LM_opt); ``pe_c1`` is scaled with ``F0M * L0M`` so that the parallel element
    gives the same fraction of F0M at the same stretch ``LM / L0M``; tendon strain, tendon shape,
    ``pe_c2`` and the fibre twitch are the soleus values.
    """
    ref = soleus()
    lopt = optimal_muscle_length
    resting = 1.2 * lopt
    c1 = ref.pe_c1 * (max_isometric_force * resting) / (
        ref.max_isometric_force * ref.resting_muscle_length
    )
    return dataclasses.replace(
        ref,
        max_isometric_force=max_isometric_force,
        min_muscle_length=0.5 * lopt,
        optimal_muscle_length=lopt,
        max_muscle_length=1.5 * lopt,
        resting_muscle_length=resting,
        tendon_slack_length=tendon_slack_length,
        pe_c1=c1,
        name=name,
    )


def gastrocnemius_medialis() -> MuscleParameters:
    """The medial gastrocnemius: F0M = 1113 N, LM_opt = 0.045 m, LsT = 0.408 m.

    Core values from Delp et al. (1990), "An interactive graphics-based model of the lower
    extremity to study orthopaedic surgical procedures", IEEE Trans. Biomed. Eng. 37(8), Table I;
    the other values scaled as for the soleus (see ``_scaled_from_soleus``).

    Returns
    -------
    MuscleParameters
        A fresh, validated set.
    """
    return _scaled_from_soleus("gastrocnemius medialis", 1113.0, 0.045, 0.408)


def tibialis_anterior() -> MuscleParameters:
    """The tibialis anterior: F0M = 905 N, LM_opt = 0.098 m, LsT = 0.223 m.

    Core values from Delp et al. (1990), IEEE Trans. Biomed. Eng. 37(8), Table I; the other
    values scaled as for the soleus (see ``_scaled_from_soleus``).

    Returns
    -------
    MuscleParameters
        A fresh, validated set.
    """
    return _scaled_from_soleus("tibialis anterior", 905.0, 0.098, 0.223)


def soleus_delp1990() -> MuscleParameters:
    """The soleus of Delp et al. (1990): F0M = 2830 N, LM_opt = 0.030 m, LsT = 0.268 m.

    Same source as :func:`tibialis_anterior`; the shape values scaled as for the thesis soleus.

    Returns
    -------
    MuscleParameters
        A fresh, validated set.
    """
    return _scaled_from_soleus("soleus (Delp 1990)", 2830.0, 0.030, 0.268)


#: Preset name -> function returning a fresh parameter set.
PRESETS = {
    "soleus": soleus,
    "gastrocnemius medialis": gastrocnemius_medialis,
    "tibialis anterior": tibialis_anterior,
    "soleus (Delp 1990)": soleus_delp1990,
}


def preset(name: str) -> MuscleParameters:
    """A parameter set by its preset name.

    Parameters
    ----------
    name : str
        A key of :data:`PRESETS` ("soleus", "gastrocnemius medialis", ...).

    Returns
    -------
    MuscleParameters
        A fresh, validated set.
    """
    if not isinstance(name, str) or name not in PRESETS:
        raise ValueError(f"unknown preset {name!r}; choose one of: {', '.join(PRESETS)}")
    return PRESETS[name]()

