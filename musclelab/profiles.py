"""Time profiles: activation ``phi(t)`` and prescribed total length ``L(t)`` (model.md §6).

A profile is a small object with ``profile(t)`` vectorised over numpy arrays, ``profile.scalar(t)``
for one float (what the integrator calls), ``breakpoints`` (times where it is not smooth, which
the integrator steps onto) and ``final`` (its long-run value, used for equilibria). Length
profiles also give their time derivative, needed for the tendon speed ``vT = dL/dt - v``.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from .validation import check_positive, check_range, check_real, check_samples


class Profile:
    """Base class: a function of time with a scalar fast path and its breakpoints.

    A profile defined by a few numbers (constant, step, ramp, exponential) is a value: two
    with the same numbers are equal and hash alike, so that a run can be looked up by its
    inputs (``musclelab.ui.cache``). Sampled and callable profiles compare by identity.
    """

    breakpoints: tuple[float, ...] = ()
    final: float | None = None

    def _key(self) -> tuple | None:
        """The numbers that define the profile, or None (compared by identity)."""
        return None

    def __eq__(self, other):
        if type(other) is not type(self):
            return NotImplemented
        key = self._key()
        return self is other if key is None else key == other._key()

    def __hash__(self):
        key = self._key()
        return object.__hash__(self) if key is None else hash((type(self).__name__, key))

    def __call__(self, t):
        raise NotImplementedError

    def scalar(self, t: float) -> float:
        return float(self(np.asarray([t]))[0])

    def derivative(self, t):
        """Time derivative; central difference unless a subclass knows better."""
        t = np.asarray(t, dtype=float)
        h = 1e-6
        return (self(t + h) - self(t - h)) / (2.0 * h)


# --- activation ---------------------------------------------------------------------------


class ConstantActivation(Profile):
    """``phi(t) = level``, ``level`` in [0, 1]."""

    def __init__(self, level: float):
        self.level = check_range("activation", level, 0.0, 1.0)
        self.final = self.level

    def __call__(self, t):
        return np.full(np.shape(t), self.level)

    def scalar(self, t: float) -> float:
        return self.level

    def _key(self):
        return (self.level,)

    def __repr__(self):
        return f"ConstantActivation({self.level:g})"


class RampActivation(Profile):
    """``initial`` until ``start``, linear to ``level`` at ``end``, then ``level`` (all in [0, 1]).

    ``start == end`` gives a step at ``start``.
    """

    def __init__(self, start: float, end: float, level: float, initial: float = 0.0):
        self.start = check_range("activation start time", start, 0.0, None, unit="s")
        self.end = check_range("activation end time", end, self.start, None, unit="s")
        self.level = check_range("activation level", level, 0.0, 1.0)
        self.initial = check_range("initial activation", initial, 0.0, 1.0)
        self.final = self.level
        self.breakpoints = tuple(sorted({self.start, self.end}))

    def __call__(self, t):
        t = np.asarray(t, dtype=float)
        if self.end == self.start:
            return np.where(t < self.start, self.initial, self.level)
        frac = np.clip((t - self.start) / (self.end - self.start), 0.0, 1.0)
        return self.initial + (self.level - self.initial) * frac

    def scalar(self, t: float) -> float:
        if t < self.start:
            return self.initial
        if t >= self.end:
            return self.level
        return self.initial + (self.level - self.initial) * (t - self.start) / (
            self.end - self.start
        )

    def _key(self):
        return (self.start, self.end, self.level, self.initial)

    def __repr__(self):
        return (f"RampActivation(start={self.start:g}, end={self.end:g}, level={self.level:g}, "
                f"initial={self.initial:g})")


class SampledProfile(Profile):
    """PCHIP through samples ``(t, y)``: no overshoot; constant beyond the first and last sample."""

    def __init__(self, t, y, *, name_t="time samples", name_y="values", clip=None):
        from scipy.interpolate import PchipInterpolator

        self.t, self.y = check_samples(name_t, t, name_y, y)
        self._clip = clip
        self._pchip = PchipInterpolator(self.t, self.y, extrapolate=False)
        self._dpchip = self._pchip.derivative()
        self.breakpoints = tuple(float(x) for x in self.t)
        self.final = float(self.y[-1]) if clip is None else float(np.clip(self.y[-1], *clip))

    def __call__(self, t):
        t = np.clip(np.asarray(t, dtype=float), self.t[0], self.t[-1])
        y = self._pchip(t)
        return y if self._clip is None else np.clip(y, *self._clip)

    def scalar(self, t: float) -> float:
        t = min(max(t, self.t[0]), self.t[-1])
        y = float(self._pchip(t))
        if self._clip is not None:
            y = min(max(y, self._clip[0]), self._clip[1])
        return y

    def derivative(self, t):
        t = np.asarray(t, dtype=float)
        inside = (t >= self.t[0]) & (t <= self.t[-1])
        d = np.where(inside, self._dpchip(np.clip(t, self.t[0], self.t[-1])), 0.0)
        if self._clip is not None:
            y = self._pchip(np.clip(t, self.t[0], self.t[-1]))
            d = np.where((y < self._clip[0]) | (y > self._clip[1]), 0.0, d)
        return d


class FunctionActivation(Profile):
    """Any callable ``t -> phi``; values are clipped to [0, 1] like every activation profile."""

    def __init__(self, func: Callable[[float], float]):
        if not callable(func):
            raise ValueError(f"activation must be a number in [0, 1] or callable, got {func!r}")
        self.func = func
        self.final = None

    def scalar(self, t: float) -> float:
        value = float(self.func(t))
        if not math.isfinite(value):
            raise ValueError(f"activation profile returned {value} at t = {t:g} s; must be finite")
        return min(max(value, 0.0), 1.0)

    def __call__(self, t):
        return np.array([self.scalar(float(x)) for x in np.ravel(t)]).reshape(np.shape(t))


def constant_activation(level: float) -> ConstantActivation:
    """Activation held at ``level`` (in [0, 1])."""
    return ConstantActivation(level)


def step_activation(time: float, level: float = 1.0, initial: float = 0.0) -> RampActivation:
    """Activation ``initial`` before ``time`` [s] and ``level`` from then on."""
    return RampActivation(time, time, level, initial)


def ramp_activation(start: float, end: float, level: float = 1.0,
                    initial: float = 0.0) -> RampActivation:
    """Activation rising linearly from ``initial`` at ``start`` to ``level`` at ``end`` [s]."""
    return RampActivation(start, end, level, initial)


def sampled_activation(t, phi) -> SampledProfile:
    """Activation through samples ``(t [s], phi)``: PCHIP (no overshoot), clipped to [0, 1]."""
    return SampledProfile(t, phi, name_t="activation times", name_y="activation values",
                          clip=(0.0, 1.0))


def as_activation(activation) -> Profile:
    """Turn a float in [0, 1], a :class:`Profile` or a callable into an activation profile."""
    if isinstance(activation, Profile):
        return activation
    if isinstance(activation, (int, float, np.floating, np.integer)) and not isinstance(
        activation, bool
    ):
        return ConstantActivation(activation)
    if callable(activation):
        return FunctionActivation(activation)
    raise ValueError(
        f"activation must be a number in [0, 1] or a time profile, got {activation!r}"
    )


# --- total length -------------------------------------------------------------------------


class ExponentialLength(Profile):
    """``L(t) = (L0 - Linf) exp(-C t) + Linf`` in m (model.md §6; the thesis uses C = 8 1/s)."""

    def __init__(self, initial: float, final: float, rate: float = 8.0):
        self.initial = check_positive("initial total length L0", initial, "m")
        self.final = check_positive("final total length Linf", final, "m")
        self.rate = check_positive("rate C", rate, "1/s")

    def __call__(self, t):
        return (self.initial - self.final) * np.exp(-self.rate * np.asarray(t, dtype=float)) + (
            self.final
        )

    def scalar(self, t: float) -> float:
        return (self.initial - self.final) * math.exp(-self.rate * t) + self.final

    def derivative(self, t):
        return -self.rate * (self.initial - self.final) * np.exp(
            -self.rate * np.asarray(t, dtype=float)
        )

    def _key(self):
        return (self.initial, self.final, self.rate)

    def __repr__(self):
        return f"exponential_length({self.initial:g}, {self.final:g}, rate={self.rate:g})"


class FunctionLength(Profile):
    """Any callable ``t -> L`` [m]; its derivative is a central difference."""

    def __init__(self, func):
        self.func = func
        self.final = None

    def scalar(self, t: float) -> float:
        value = self.func(t)
        value = check_real("total length L(t)", value, "m")
        if value <= 0.0:
            raise ValueError(f"total length L(t) = {value:.6g} m at t = {t:g} s; must be > 0")
        return value

    def __call__(self, t):
        return np.array([self.scalar(float(x)) for x in np.ravel(t)]).reshape(np.shape(t))


def exponential_length(initial: float, final: float, rate: float = 8.0) -> ExponentialLength:
    """Total length relaxing from ``initial`` to ``final`` [m] at ``rate`` C [1/s]."""
    return ExponentialLength(initial, final, rate)


def sampled_length(t, length) -> SampledProfile:
    """Total length through samples ``(t [s], L [m])``, PCHIP-interpolated (no overshoot)."""
    prof = SampledProfile(t, length, name_t="length times", name_y="total lengths")
    if np.any(prof.y <= 0.0):
        i = int(np.argmax(prof.y <= 0.0))
        raise ValueError(f"total lengths must be > 0 m; sample {i} is {prof.y[i]:.6g} m")
    return prof


def as_length(total_length) -> Profile:
    """Turn a :class:`Profile` or a callable ``t -> L`` into a length profile."""
    if isinstance(total_length, Profile):
        return total_length
    if callable(total_length):
        return FunctionLength(total_length)
    raise ValueError(
        "total_length of a Generic experiment must be a length profile "
        "(exponential_length, sampled_length) or a callable t -> L in m, "
        f"got {total_length!r}"
    )
