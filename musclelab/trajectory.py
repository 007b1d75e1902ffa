"""The solve contract: what every formulation's solver returns (a muscle length over time).

A solver, the integrator of an ODE formulation or the root following of the rigid-tendon
model, returns a :class:`Trajectory`: the muscle length ``LM(t)`` [m] on ``[t_start, t_end]``
(``trajectory(t)`` vectorised, ``trajectory.scalar(t)`` for one time), how it ended
(``reason``, a :class:`StopReason`; ``status`` and ``message`` in the manner of
:func:`scipy.integrate.solve_ivp`), the kinks it crossed (:class:`Crossing`) and what it cost.
Solvers are given their kinks and stop conditions as :class:`Kink` and :class:`Stop` (a
function ``g(t, LM)`` whose zero is the kink, or ends the run, with its name or reason), so a
stop is never a bare index. :class:`PiecewiseTrajectory` joins the trajectories of an
experiment's phases (a quick release: held, then released).
"""

from __future__ import annotations

import bisect
import enum
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Crossing", "DenseTrajectory", "Kink", "PiecewiseTrajectory", "SampledTrajectory",
           "Stop", "StopReason", "Trajectory"]


class StopReason(enum.Enum):
    """How a solve ended. ``status`` follows :func:`scipy.integrate.solve_ivp`: 0 the end was
    reached, 1 a stop condition ended it (the run left what the model computes), -1 the
    solver gave up."""

    COMPLETED = "the end of the run was reached"
    DOMAIN = "no step stays inside the formulation's domain"
    FORCE_LIMIT = "the tendon force reached the force limit"
    ZERO_MUSCLE_LENGTH = "the muscle length reached zero"
    ZERO_TENDON_LENGTH = "the tendon length reached zero"
    NO_BALANCE = "no muscle length balances muscle and tendon"
    ECCENTRIC_LIMIT = "the total length grows at Hill's speed constant b or faster"
    MAX_STEPS = "the solver needed too many steps"

    @property
    def status(self) -> int:
        """0 completed, 1 stopped by a condition of the model, -1 the solver gave up."""
        if self is StopReason.COMPLETED:
            return 0
        return -1 if self is StopReason.MAX_STEPS else 1


@dataclass(frozen=True)
class Kink:
    """A kink of the right-hand side at the zero of ``function(t, LM)``, called ``name``."""

    name: str
    function: Callable[[float, float], float]


@dataclass(frozen=True)
class Stop:
    """A stop condition: ``function(t, LM)`` is negative inside; its zero ends the solve with
    ``reason``. Where the function comes within ``margin`` of zero at an end of a step, the
    step's inside is searched too (a zero reached and left within one step; None: the ends
    only)."""

    reason: StopReason
    function: Callable[[float, float], float]
    margin: float | None = None


@dataclass(frozen=True)
class Crossing:
    """The kink ``name`` was crossed at ``time`` [s]; ``sign`` is its function's sign after."""

    name: str
    time: float
    sign: int


class Trajectory:
    """Base of the solvers' results: ``t_start``, ``t_end``, ``y_end`` (LM at ``t_end``),
    ``reason``, ``crossings``, ``n_rhs`` (right-hand-side evaluations), ``steps`` and
    ``stiff_steps``; subclasses give ``__call__`` and ``scalar``."""

    t_start: float
    t_end: float
    y_end: float
    reason: StopReason
    crossings: list
    n_rhs: int
    stiff_steps: int

    @property
    def ok(self) -> bool:
        """True if the solve reached its end."""
        return self.reason is StopReason.COMPLETED

    @property
    def status(self) -> int:
        """:attr:`StopReason.status` of ``reason``."""
        return self.reason.status

    @property
    def message(self) -> str:
        """How the solve ended, in the solver's words (a formulation says it for a student)."""
        if self.ok:
            return f"The solve reached t = {self.t_end:.6g} s."
        return f"Stopped at t = {self.t_end:.6g} s: {self.reason.value}."

    @property
    def steps(self) -> int:
        raise NotImplementedError

    def __call__(self, t) -> np.ndarray:
        raise NotImplementedError

    def scalar(self, t: float) -> float:
        raise NotImplementedError


def dense_samples(t0, h, y0, q, t):
    """``y`` at the times ``t`` from accepted steps in time order: from ``t0[i]``, of length
    ``h[i]``, ``y = y0[i] + h x (q0 + x (q1 + x (q2 + x q3)))`` at fraction ``x`` of the step
    holding each time (``q``: the four coefficients, an array each)."""
    # the step holding each time (searchsorted's index is at most t0.size: no upper clip)
    i = np.maximum(np.searchsorted(t0, t, side="right") - 1, 0)
    hi = h.take(i)
    x = (t - t0.take(i)) / hi
    q0, q1, q2, q3 = (row.take(i) for row in q)
    return y0.take(i) + hi * x * (q0 + x * (q1 + x * (q2 + x * q3)))


def steps_reaching(t0, q, t, bound) -> np.ndarray:
    """Which of the times ``t`` lie in a step (from ``t0[i]``, its coefficients ``q``, an
    array each) whose dense output's slope ``dy/dt = q0 + x (2 q1 + x (3 q2 + 4 x q3))`` may
    come below ``bound`` in it: ``q0 - 2 |q1| - 3 |q2| - 4 |q3| < bound``, its least value
    over ``0 <= x <= 1`` or less."""
    q0, q1, q2, q3 = q
    close = q0 - 2.0 * np.abs(q1) - 3.0 * np.abs(q2) - 4.0 * np.abs(q3) < bound
    if close.all():
        return np.ones(np.shape(t), bool)
    if not close.any():
        return np.zeros(np.shape(t), bool)
    return close[np.maximum(np.searchsorted(t0, t, side="right") - 1, 0)]


@dataclass
class DenseTrajectory(Trajectory):
    """Accepted steps of an integrator with their dense output: from ``t0[i]``, of length
    ``h[i]``, ``LM = y0[i] + h x (q0 + x (q1 + x (q2 + x q3)))`` at fraction ``x`` of the step
    (``q``: one row of four coefficients per step)."""

    t0: np.ndarray
    h: np.ndarray
    y0: np.ndarray
    q: np.ndarray
    t_end: float
    y_end: float
    reason: StopReason
    crossings: list
    n_rhs: int
    stiff_steps: int = 0

    def __post_init__(self):
        self.t_start = float(self.t0[0])
        self._t0_list = self.t0.tolist()
        self._y0_list = self.y0.tolist()
        self._q_list = self.q.tolist()
        self._q_columns = np.ascontiguousarray(self.q.T)  # each coefficient's own row

    @property
    def steps(self) -> int:
        return int(self.t0.size)

    def __call__(self, t) -> np.ndarray:
        """LM at the times ``t`` (inside ``[t_start, t_end]``), from the dense output."""
        return dense_samples(self.t0, self.h, self.y0, self._q_columns,
                             np.asarray(t, dtype=float))

    def steps_reaching(self, t, bound) -> np.ndarray:
        """Which of the times ``t`` lie in a step whose dense output's slope may come below
        ``bound`` (:func:`steps_reaching`)."""
        return steps_reaching(self.t0, self._q_columns, t, bound)

    def scalar(self, t: float) -> float:
        """LM at one time, in pure Python (root finding on the dense output)."""
        i = min(max(bisect.bisect_right(self._t0_list, t) - 1, 0), len(self._t0_list) - 1)
        h = float(self.h[i])
        x = (t - self._t0_list[i]) / h
        q0, q1, q2, q3 = self._q_list[i]
        return self._y0_list[i] + h * x * (q0 + x * (q1 + x * (q2 + x * q3)))


@dataclass
class SampledTrajectory(Trajectory):
    """LM solved at the times ``t`` (``y``), linear in between: the rigid-tendon model, which
    has no ODE (its callers ask for the solved times)."""

    t: np.ndarray
    y: np.ndarray
    t_end: float
    y_end: float
    reason: StopReason
    crossings: list = field(default_factory=list)
    n_rhs: int = 0
    stiff_steps: int = 0

    def __post_init__(self):
        self.t_start = float(self.t[0])

    @property
    def steps(self) -> int:
        return int(self.t.size)

    def __call__(self, t) -> np.ndarray:
        return np.interp(np.asarray(t, dtype=float), self.t, self.y)

    def scalar(self, t: float) -> float:
        return float(np.interp(t, self.t, self.y))


class PiecewiseTrajectory(Trajectory):
    """The trajectories of consecutive phases, each from its start time on (a phase's start
    belongs to it): one trajectory over all of them, ending as the last one did."""

    def __init__(self, parts: Sequence[Trajectory]):
        if not parts:
            raise ValueError("a piecewise trajectory needs at least one part")
        self.parts = tuple(parts)
        self._starts = [part.t_start for part in self.parts]
        last = self.parts[-1]
        self.t_start = self.parts[0].t_start
        self.t_end, self.y_end, self.reason = last.t_end, last.y_end, last.reason
        self.crossings = [c for part in self.parts for c in part.crossings]
        self.n_rhs = sum(part.n_rhs for part in self.parts)
        self.stiff_steps = sum(part.stiff_steps for part in self.parts)

    @property
    def steps(self) -> int:
        return sum(part.steps for part in self.parts)

    def part_at(self, t: float) -> Trajectory:
        """The part whose phase holds time ``t``."""
        return self.parts[max(bisect.bisect_right(self._starts, t) - 1, 0)]

    def __call__(self, t) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        if len(self.parts) == 1:
            return self.parts[0](t)
        index = np.clip(np.searchsorted(self._starts, t, side="right") - 1, 0,
                        len(self.parts) - 1)
        out = np.empty(t.shape)
        for k, part in enumerate(self.parts):
            mask = index == k
            if mask.any():
                out[mask] = part(t[mask])
        return out

    def scalar(self, t: float) -> float:
        return self.part_at(t).scalar(t)
