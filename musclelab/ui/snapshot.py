"""What the figures of one lab show, computed by the core before anything is drawn.

:func:`take_snapshot` runs ``ml.simulate`` and ``ml.equilibria`` and evaluates the curves of
``musclelab.curves`` on a grid; it returns plain arrays in display units (mm, N, m/s, s), every
one finite, so that drawing cannot fail half-way and a failed setting leaves the last plot intact.
No physics is done here beyond unit conversion and choosing what to show.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

import musclelab as ml
from musclelab.formulations import get_formulation
from musclelab.statics import muscle_line

from .defaults import MM_PER_M

#: Points of the force-length curves (plus the kinks, added exactly).
CURVE_POINTS = 240
#: The force axis of the force-length plane reaches at most this multiple of F0M (a tendon
#: stretched far beyond L0T gives forces of MN that would flatten every curve).
FORCE_AXIS_CAP = 2.5
#: Beyond this the curves are cut (they leave the plot anyway; keeps every number finite).
CURVE_CLIP = 10.0
#: Events marked on the time and speed plots (their labels: musclelab.result.EVENTS).
MARKED_EVENTS = ("tendon_taut", "tendon_slack", "speed_limit_reached", "domain_reached",
                 "force_limit_reached")
#: Room right of the rightmost equilibrium on the force-length plane, as a fraction of
#: LM_max - LM_min: its label ("C 63.1 mm · stable, beyond LM_max") is written there.
LABEL_ROOM = 0.45
#: Within this fraction of vmax of -vmax the contractile force is (almost) zero: FCE is then
#: at most 2 % of its isometric value k vmax (model.md §5, eq. 2.9).
SPEED_LIMIT_BAND = 0.02


@dataclass(frozen=True)
class EquilibriumMark:
    """One point A, B, C of the force-length plane, in display units."""

    label: str
    length_mm: float
    force: float
    stable: bool
    physical: bool
    interval_mm: tuple[float, float] | None

    @property
    def text(self) -> str:
        """``"A 31.8 mm"``: letter, space, muscle length in mm with one decimal."""
        return f"{self.label} {self.length_mm:.1f} mm"

    outside: str = ""  # "" inside [LM_min, LM_max], else "beyond LM_max" / "below LM_min"

    @property
    def kind(self) -> str:
        """"stable", "unstable", "rest interval", or e.g. "stable, beyond LM_max"."""
        if self.interval_mm is not None:
            return "rest interval"
        word = "stable" if self.stable else "unstable"
        return f"{word}, {self.outside}" if self.outside else word


@dataclass
class Snapshot:
    """Everything one update draws (display units: mm, N, m/s, s)."""

    kind: str
    experiment: object
    parameters: ml.MuscleParameters
    duration: float
    result: ml.Result
    equilibria: list
    level: float  # activation level the zero-speed curves are drawn for
    # force-length plane
    curve_x: np.ndarray
    passive: np.ndarray
    active: np.ndarray
    muscle: np.ndarray
    load_x: np.ndarray
    load_y: np.ndarray
    load_label: str
    final_load_x: np.ndarray | None
    final_load_y: np.ndarray | None
    final_load_label: str
    marks: list  # EquilibriumMark
    landmarks: dict  # name -> mm
    x_range: tuple[float, float]
    force_range: tuple[float, float]
    # time series
    t: np.ndarray
    muscle_length: np.ndarray  # mm
    tendon_stretch: np.ndarray  # LT - LsT, mm
    tendon_force: np.ndarray
    available_force: np.ndarray
    contraction_speed: np.ndarray  # m/s
    tendon_speed: np.ndarray
    speed_limit: float  # vmax, m/s
    at_speed_limit: np.ndarray  # bool per sample: FCE ~ 0 because v ~ -vmax
    events: list  # (name, time, label, description)
    loading: object = None  # the experiment's loading (its load line at the state's time)
    #: what the figures derive from the run, computed once (see ForceLengthFigure.payload)
    prepared: dict = field(default_factory=dict, repr=False, compare=False)

    def load_line_at(self, index: int):
        """Load line at sample ``index`` (a prescribed L(t) moves it); x, y."""
        if self.final_load_x is None:
            return self.load_x, self.load_y
        line = self.loading.load_line(float(self.t[index]))
        return load_curve(line, self.x_range, self.force_range)


def _outside(e, p) -> str:
    if e.physical:
        return ""
    return "beyond LM_max" if e.muscle_length > p.max_muscle_length else "below LM_min"


def finite(values, low: float = -1e12, high: float = 1e12) -> np.ndarray:
    """Float copy with NaN dropped to ``low`` and infinities clipped into ``[low, high]``."""
    a = np.asarray(values, dtype=float)
    return np.clip(np.nan_to_num(a, nan=low, posinf=high, neginf=low), low, high)


def load_curve(line, x_range, force_range):
    """A load line (:class:`musclelab.loading.LoadLine`) over the plotted muscle lengths [mm],
    with its kinks (the tendon just slack) as exact grid points and no points inside its flat
    stretches."""
    top = CURVE_CLIP * max(force_range[1], 1.0)
    x = _grid(*x_range, *(k * MM_PER_M for k in line.kinks))
    with np.errstate(all="ignore"):
        y = line.force(x / MM_PER_M)
    return without_flat_interiors(x, finite(y, 0.0, top))


def without_flat_interiors(x, y):
    """The polyline ``(x, y)`` without the inner points of its runs of equal ``y`` (a slack
    tendon's zero, the clip at the top): the same line, drawn from fewer points."""
    if y.size < 3:
        return x, y
    inner = (y[1:-1] == y[:-2]) & (y[1:-1] == y[2:])
    keep = np.concatenate([[True], ~inner, [True]])
    return x[keep], y[keep]


def _grid(lo: float, hi: float, *kinks: float) -> np.ndarray:
    """Muscle lengths [mm] for the curves, with their kinks as exact grid points."""
    x = np.linspace(lo, hi, CURVE_POINTS)
    return np.unique(np.concatenate([x, [k for k in kinks if lo < k < hi]]))


def take_snapshot(kind: str, experiment, p: ml.MuscleParameters, duration: float,
                  samples: int, level: float, model: str = "evolution") -> Snapshot:
    """Run the core for one setting (formulation ``model``) and collect what the figures show.

    Raises what the core raises (ValueError, ml.ModelDomainError) for a setting outside the
    model; nothing is drawn then.
    """
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        res = ml.simulate(experiment, p, duration=duration, samples=samples, model=model)
        return snapshot_of(kind, res, duration, level, model)


def snapshot_of(kind: str, result: ml.Result, duration: float, level: float,
                model: str = "evolution") -> Snapshot:
    """The snapshot of a run computed already (``result``, of formulation ``model``): its
    equilibria and curves added, as :func:`take_snapshot` does after its run."""
    experiment, p = result.experiment, result.parameters
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        law = get_formulation(model, p)
        eqs = ml.equilibria(experiment, p, model=model if law.has_equilibria else "evolution")
        return _collect(kind, experiment, p, duration, result, eqs, level, law)


def _collect(kind, experiment, p, duration, res, eqs, level, law) -> Snapshot:
    c = law.curves
    F0M = p.max_isometric_force
    LM = res.muscle_length * MM_PER_M
    FT = res.tendon_force
    # --- ranges ---
    lmin, lmax = p.min_muscle_length * MM_PER_M, p.max_muscle_length * MM_PER_M
    span = lmax - lmin
    lo, hi = 0.75 * lmin, lmax + 0.25 * span
    # the plane shows the working range, widened to the run and the equilibria (within reason)
    seen = np.concatenate([LM, [e.muscle_length * MM_PER_M for e in eqs]])
    seen = seen[np.isfinite(seen)]
    if seen.size:
        lo = max(min(lo, float(seen.min()) - 0.03 * span), 0.25 * lmin)
        hi = min(max(hi, float(seen.max()) + 0.03 * span), 2.0 * lmax)
    # an equilibrium's label is written to the right of its point: room for it
    right = [e.muscle_length * MM_PER_M for e in eqs if np.isfinite(e.muscle_length)]
    if right:
        hi = min(max(hi, max(right) + LABEL_ROOM * span), 2.0 * lmax)
    loading = experiment.loading(p)
    load = loading.load or 0.0
    top = max(F0M, load, *(e.force for e in eqs if np.isfinite(e.force)), 1.0)
    forces = FT[np.isfinite(FT)]
    ft_max = float(forces.max()) if forces.size else 0.0
    top = 1.25 * max(top, min(ft_max, FORCE_AXIS_CAP * F0M))
    force_range = (0.0, float(top))
    # --- curves ---
    x = _grid(lo, hi, p.resting_muscle_length * MM_PER_M)
    xs = x / MM_PER_M
    clip = CURVE_CLIP * top
    passive = finite(c.parallel(xs), 0.0, clip)
    active = finite(level * F0M * c.force_length(xs), 0.0, clip)
    muscle = finite(muscle_line(c, level).force(xs), 0.0, clip)
    load_x, load_y = load_curve(loading.load_line(0.0), (lo, hi), force_range)
    load_label = experiment.description.load_label.format(load=load)
    final_x = final_y = None
    final_label = ""
    if loading.time_dependent:  # the load line moves in time: its long-run place too
        final = loading.load_line(None)
        final_x, final_y = load_curve(final, (lo, hi), force_range)
        final_label = (f"tendon at L = {final.total_length * MM_PER_M:.1f} mm (long run)"
                       if final.total_length is not None
                       else f"load F = {final.scalar(0.0):.0f} N (long run)")
    marks = [
        EquilibriumMark(
            e.label, e.muscle_length * MM_PER_M, float(e.force), bool(e.stable),
            bool(e.physical),
            None if e.interval is None else (e.interval[0] * MM_PER_M, e.interval[1] * MM_PER_M),
            _outside(e, p),
        )
        for e in eqs
        if np.isfinite(e.muscle_length) and np.isfinite(e.force)
    ]
    landmarks = {
        "LM_min": lmin,
        "LM_opt": p.optimal_muscle_length * MM_PER_M,
        "L0M": p.resting_muscle_length * MM_PER_M,
        "LM_max": lmax,
    }
    vmax = p.max_contraction_speed
    v = finite(res.contraction_speed)
    events = [(e.name, float(e.time), e.label, e.description)
              for e in res.events if e.name in MARKED_EVENTS and 0.0 < e.time < np.inf]
    return Snapshot(
        kind=kind, experiment=experiment, parameters=p, duration=duration, result=res,
        equilibria=eqs, level=level, curve_x=x, passive=passive, active=active, muscle=muscle,
        load_x=load_x, load_y=load_y, load_label=load_label, final_load_x=final_x,
        final_load_y=final_y, final_load_label=final_label, marks=marks, landmarks=landmarks,
        x_range=(float(lo), float(hi)), force_range=force_range,
        t=finite(res.t), muscle_length=finite(LM),
        tendon_stretch=finite((res.tendon_length - p.tendon_slack_length) * MM_PER_M),
        tendon_force=finite(FT), available_force=finite(res.available_force),
        contraction_speed=v, tendon_speed=finite(res.tendon_speed), speed_limit=vmax,
        at_speed_limit=(v + vmax <= SPEED_LIMIT_BAND * vmax) & (finite(res.activation) > 0),
        events=events, loading=loading,
    )
