"""Time profiles: activation ``phi(t)`` and prescribed total length ``L(t)`` (model.md §6).

A profile is a small object with ``profile(t)`` vectorised over numpy arrays, ``profile.scalar(t)``
for one float (what the integrator calls), ``breakpoints`` (times where it may jump or turn a
corner, where the integrator ends a segment and starts afresh), ``corners`` (times where it is
continuous but a derivative jumps: a sampled profile's knots, where its interpolant is clipped;
the integrator ends a segment there too, so that no step straddles one) and ``final`` (its
long-run value, used for equilibria). Length profiles also give their time derivative, needed
for the tendon speed ``vT = dL/dt - v``.

**Activations lie in [0, 1].** One rule for every kind: a constant, a step, a ramp, samples or a
function of time whose value leaves [0, 1] is refused in words (a ``ValueError``, a
:class:`ProfileError` for a function, at the time it is evaluated). Samples (and files) may ask
to be clipped instead (``clip=True``: AnyBody's muscle activity exceeds 1 where the muscle is too
weak for the motion); a run's message then says how many samples were clipped.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable

import numpy as np

from .roots import brentq
from .validation import check_positive, check_range, check_samples, format_value

#: Most samples a sampled profile takes (a 1 kHz recording of 100 s); each is kept in memory
#: and the integrator follows the profile's wiggles, so more would only slow every run down.
MAX_KNOTS = 100_000


class ProfileError(ValueError):
    """A user's function of time (activation or total length) failed or returned a bad value."""


class Profile:
    """Base class: a function of time with a scalar fast path and its breakpoints.

    A profile defined by a few numbers (constant, step, ramp, exponential) is a value: two
    with the same numbers are equal and hash alike, so that a run can be looked up by its
    inputs (``musclelab.ui.cache``). Sampled and callable profiles compare by identity.
    """

    breakpoints: tuple[float, ...] = ()
    corners: tuple[float, ...] = ()
    final: float | None = None
    #: "activation", "length", or None for a profile that can be either (sampled, callable)
    quantity: str | None = None
    #: samples outside the clip range (a sampled profile asked to clip)
    clipped_samples: int = 0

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

    def derivative_scalar(self, t: float) -> float:
        """Time derivative at one time."""
        return float(self.derivative(np.asarray([t]))[0])

    def value_range(self) -> tuple[float, float] | None:
        """Smallest and largest value over ``t >= 0``, where the profile knows them."""
        return None


# --- activation ---------------------------------------------------------------------------


class ConstantActivation(Profile):
    """``phi(t) = level``, ``level`` in [0, 1]."""

    quantity = "activation"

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

    quantity = "activation"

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


def pchip_slopes(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Derivatives at the samples of the PCHIP interpolant (Fritsch & Carlson 1980; the
    weighted harmonic mean of Fritsch & Butland 1984 inside, Moler's shape-preserving
    three-point formula at the ends, as ``scipy.interpolate.PchipInterpolator``)."""
    h = np.diff(t)
    m = np.diff(y) / h
    if t.size == 2:
        return np.array([m[0], m[0]])
    d = np.zeros_like(y)
    w1, w2 = 2.0 * h[1:] + h[:-1], h[1:] + 2.0 * h[:-1]
    flat = (np.sign(m[1:]) != np.sign(m[:-1])) | (m[1:] == 0.0) | (m[:-1] == 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        mean = (w1 / m[:-1] + w2 / m[1:]) / (w1 + w2)
    d[1:-1] = np.where(flat, 0.0, 1.0 / np.where(flat, 1.0, mean))

    def edge(h0, h1, m0, m1):
        e = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
        if np.sign(e) != np.sign(m0):
            return 0.0
        if np.sign(m0) != np.sign(m1) and abs(e) > 3.0 * abs(m0):
            return 3.0 * m0
        return e

    d[0] = edge(h[0], h[1], m[0], m[1])
    d[-1] = edge(h[-1], h[-2], m[-1], m[-2])
    return d


class SampledProfile(Profile):
    """PCHIP through samples ``(t, y)``: no overshoot; constant beyond the first and last sample.

    At most :data:`MAX_KNOTS` samples. PCHIP is continuously differentiable but its second
    derivative jumps at every knot: the knots are ``corners`` (an integrator step across one
    loses its order there), as are the times where a clipped interpolant meets a bound.
    ``scalar`` evaluates the cubic of one interval in pure Python (the integrator calls it at
    every stage); each interval's cubic lies between its two samples and is monotone.
    ``knots_are_corners=False`` leaves the knots out of ``corners``, for samples of a smooth
    history taken as densely as the integrator steps (the rigid-tendon analysis's phi3E).
    """

    def __init__(self, t, y, *, name_t="time samples", name_y="values", clip=None,
                 quantity=None, knots_are_corners=True):
        self.t, self.y = check_samples(name_t, t, name_y, y)
        if self.t.size > MAX_KNOTS:
            raise ValueError(f"{name_t} has {self.t.size} samples; at most {MAX_KNOTS} are "
                             "allowed (resample the data more coarsely)")
        self.quantity = quantity
        self._clip = clip
        slopes = pchip_slopes(self.t, self.y)
        h = np.diff(self.t)
        secant = np.diff(self.y) / h
        c2 = (slopes[:-1] + slopes[1:] - 2.0 * secant) / h
        # per interval: y = ((c0 dx + c1) dx + c2) dx + c3, dx = t - t_k
        self._c = np.column_stack([c2 / h, (secant - slopes[:-1]) / h - c2, slopes[:-1],
                                   self.y[:-1]])
        # each interval's cubic lies between its two samples; rounding can leave it a few ulps
        # outside (at the interval's far end, say): its values are held to those bounds
        self._low = np.minimum(self.y[:-1], self.y[1:])
        self._high = np.maximum(self.y[:-1], self.y[1:])
        self._knots = self.t.tolist()
        self._coefficients = self._c.tolist()
        self._bounds = list(zip(self._low.tolist(), self._high.tolist()))
        self._last = 0  # the interval of the last scalar call
        self.breakpoints = (float(self.t[0]), float(self.t[-1]))
        # knots_are_corners=False: samples of a smooth history at every step the integrator
        # would take anyway (the rigid-tendon analysis's phi3E), where stopping at each knot
        # costs a step per sample and gains nothing
        knots = tuple(self._knots[1:-1]) if knots_are_corners else ()
        self.corners = knots + self._clip_crossings()
        self.final = float(self.y[-1]) if clip is None else float(np.clip(self.y[-1], *clip))
        self.clipped_samples = 0 if clip is None else int(np.count_nonzero(
            (self.y < clip[0]) | (self.y > clip[1])))

    def __repr__(self):
        def numbers(a):  # every sample in full up to 40 (the repr rebuilds the profile)
            if a.size <= 40:
                return "[" + ", ".join(repr(float(v)) for v in a) + "]"
            return (f"[{float(a[0])!r}, {float(a[1])!r}, ..., {float(a[-1])!r}] "
                    f"({a.size} samples)")

        clip = "" if self._clip is None else f", clip={tuple(map(float, self._clip))!r}"
        return f"SampledProfile({numbers(self.t)}, {numbers(self.y)}{clip})"

    def _clip_crossings(self) -> tuple[float, ...]:
        """Times where the interpolant crosses a clip bound (one per interval at most: each
        interval's cubic is monotone between its samples)."""
        if self._clip is None:
            return ()
        out = []
        for bound in self._clip:
            side = self.y - bound
            for i in np.flatnonzero(side[:-1] * side[1:] < 0.0):
                def cubic(x, c=self._coefficients[i], bound=bound):
                    return ((c[0] * x + c[1]) * x + c[2]) * x + c[3] - bound

                h = self._knots[i + 1] - self._knots[i]
                if cubic(0.0) * cubic(h) < 0.0:  # else it meets the bound at a knot (rounding)
                    out.append(self._knots[i] + brentq(cubic, 0.0, h, xtol=1e-15))
        return tuple(sorted(out))

    def value_range(self) -> tuple[float, float]:
        """Smallest and largest value (PCHIP does not overshoot its samples)."""
        lo, hi = float(self.y.min()), float(self.y.max())
        return (lo, hi) if self._clip is None else tuple(np.clip([lo, hi], *self._clip))

    def _locate(self, t):
        """Interval index and offset of each time, clipped into the sampled range."""
        t = np.clip(np.asarray(t, dtype=float), self.t[0], self.t[-1])
        i = np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, self.t.size - 2)
        return i, t - self.t[i]

    def _raw(self, t):
        i, dx = self._locate(t)
        c = self._c[i]
        y = ((c[..., 0] * dx + c[..., 1]) * dx + c[..., 2]) * dx + c[..., 3]
        return np.clip(y, self._low[i], self._high[i])

    def __call__(self, t):
        y = self._raw(t)
        return y if self._clip is None else np.clip(y, *self._clip)

    def _interval(self, t: float) -> tuple[int, float]:
        knots = self._knots
        i = min(max(bisect.bisect_right(knots, t) - 1, 0), len(knots) - 2)
        return i, min(max(t, knots[0]), knots[-1]) - knots[i]

    def scalar(self, t: float) -> float:
        # the integrator asks for times close to the last one: try its interval first
        i = self._last
        knots = self._knots
        if knots[i] <= t < knots[i + 1]:
            dx = t - knots[i]
        else:
            i, dx = self._interval(t)
            self._last = i
        c0, c1, c2, c3 = self._coefficients[i]
        low, high = self._bounds[i]
        y = min(max(((c0 * dx + c1) * dx + c2) * dx + c3, low), high)
        if self._clip is not None:
            y = min(max(y, self._clip[0]), self._clip[1])
        return y

    def derivative(self, t):
        t = np.asarray(t, dtype=float)
        i, dx = self._locate(t)
        c = self._c[i]
        d = (3.0 * c[..., 0] * dx + 2.0 * c[..., 1]) * dx + c[..., 2]
        d = np.where((t >= self.t[0]) & (t <= self.t[-1]), d, 0.0)
        if self._clip is not None:
            y = self._raw(t)
            d = np.where((y < self._clip[0]) | (y > self._clip[1]), 0.0, d)
        return d

    def derivative_scalar(self, t: float) -> float:
        if not self._knots[0] <= t <= self._knots[-1]:
            return 0.0
        i, dx = self._interval(t)
        c0, c1, c2, c3 = self._coefficients[i]
        if self._clip is not None:
            y = ((c0 * dx + c1) * dx + c2) * dx + c3
            if not self._clip[0] <= y <= self._clip[1]:
                return 0.0
        return (3.0 * c0 * dx + 2.0 * c1) * dx + c2


def _function_name(func) -> str:
    return getattr(func, "__name__", None) or type(func).__name__


def _call(func, t: float, what: str, unit: str) -> float:
    """``func(t)`` as a finite float, or a :class:`ProfileError` naming the function and time."""
    name = _function_name(func)
    try:
        value = func(t)
    except Exception as exc:  # noqa: BLE001 - the user's code: report it in words
        raise ProfileError(f"the {what} function {name} raised {type(exc).__name__} at t = "
                           f"{t:.6g} s: {exc}") from exc
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ProfileError(f"the {what} function {name} returned {value!r} at t = {t:.6g} s; "
                           f"it must return a number{unit}")
    value = float(value)
    if not math.isfinite(value):
        raise ProfileError(f"the {what} function {name} returned {value} at t = {t:.6g} s; it "
                           f"must return a finite number{unit}")
    return value


class FunctionActivation(Profile):
    """Any callable ``t -> phi`` with values in [0, 1].

    Each value is checked as it is evaluated: a function that raises, or returns something other
    than a finite number in [0, 1], stops the run with a :class:`ProfileError` (a ValueError)
    that names the function, the time and the value.
    """

    quantity = "activation"

    def __init__(self, func: Callable[[float], float]):
        if not callable(func):
            raise ValueError(f"activation must be a number in [0, 1] or callable, got {func!r}")
        self.func = func
        self.final = None

    def scalar(self, t: float) -> float:
        value = _call(self.func, t, "activation", " (0 to 1)")
        if not 0.0 <= value <= 1.0:
            raise ProfileError(
                f"the activation function {_function_name(self.func)} returned "
                f"{format_value(value, 0.0, 1.0)} at t = {t:.6g} s; an activation must lie in "
                "[0, 1] (0 relaxed, 1 fully active)")
        return value

    def __call__(self, t):
        return np.array([self.scalar(float(x)) for x in np.ravel(t)]).reshape(np.shape(t))


def constant_activation(level: float) -> ConstantActivation:
    """Activation held at one level.

    Parameters
    ----------
    level : float
        phi, in [0, 1].

    Returns
    -------
    ConstantActivation
        The profile (a float in an experiment means the same).
    """
    return ConstantActivation(level)


def step_activation(time: float, level: float = 1.0, initial: float = 0.0) -> RampActivation:
    """Activation that steps from one level to another.

    Parameters
    ----------
    time : float
        When it steps [s], >= 0.
    level : float, optional
        phi from ``time`` on, in [0, 1] (default 1).
    initial : float, optional
        phi before ``time``, in [0, 1] (default 0).

    Returns
    -------
    RampActivation
        A ramp of zero length (``breakpoints`` is ``(time,)``).
    """
    return RampActivation(time, time, level, initial)


def ramp_activation(start: float, end: float, level: float = 1.0,
                    initial: float = 0.0) -> RampActivation:
    """Activation rising (or falling) linearly from one level to another.

    Parameters
    ----------
    start, end : float
        The ramp's first and last time [s], ``0 <= start <= end``.
    level : float, optional
        phi from ``end`` on, in [0, 1] (default 1).
    initial : float, optional
        phi before ``start``, in [0, 1] (default 0).

    Returns
    -------
    RampActivation
        The profile; its corners ``start`` and ``end`` are breakpoints.
    """
    return RampActivation(start, end, level, initial)


def sampled_activation(t, phi, *, clip: bool = False) -> SampledProfile:
    """Activation through samples ``(t [s], phi)``, PCHIP-interpolated (no overshoot) and held
    constant beyond the first and the last sample.

    Parameters
    ----------
    t, phi : array_like
        Times (strictly increasing) and activations, at least 2 samples, numbers (not
        booleans).
    clip : bool, optional
        False (default): a sample outside [0, 1] is refused. True: the interpolant is clipped
        to [0, 1] (``clipped_samples`` counts the samples outside; AnyBody's muscle activity
        exceeds 1 where the muscle is too weak for the motion), and a run says so.

    Returns
    -------
    SampledProfile
        The interpolant; its knots (and clip crossings) are corners the integrator steps
        onto.
    """
    _no_booleans("activation values", phi)
    profile = SampledProfile(t, phi, name_t="activation times", name_y="activation values",
                             clip=(0.0, 1.0) if clip else None, quantity="activation")
    if not clip:
        outside = np.flatnonzero((profile.y < 0.0) | (profile.y > 1.0))
        if outside.size:
            i = int(outside[0])
            more = f" (and {outside.size - 1} more)" if outside.size > 1 else ""
            raise ValueError(f"activation values must lie in [0, 1]; sample {i} (t = "
                             f"{profile.t[i]:.6g} s) is {profile.y[i]:.6g}{more}. Pass "
                             "clip=True to clip them to [0, 1] instead")
        profile.clipped_samples = 0
    return profile


def _no_booleans(name: str, values) -> None:
    """Refuse booleans where numbers are meant (``[True, False]`` is not an activation)."""
    array = np.asarray(values, dtype=object) if not isinstance(values, np.ndarray) else values
    if array.dtype == bool or any(isinstance(v, (bool, np.bool_)) for v in np.ravel(array)):
        raise ValueError(f"{name} must be numbers, got booleans: {values!r}")


def as_activation(activation) -> Profile:
    """Turn a float in [0, 1], a :class:`Profile` or a callable into an activation profile."""
    if isinstance(activation, Profile):
        if activation.quantity == "length":
            raise ValueError(f"activation must be an activation profile (constant, step, ramp, "
                             f"sampled) or a callable t -> phi; got a total-length profile "
                             f"{activation!r}")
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

    quantity = "length"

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

    def derivative_scalar(self, t: float) -> float:
        return -self.rate * (self.initial - self.final) * math.exp(-self.rate * t)

    def value_range(self) -> tuple[float, float]:
        """Smallest and largest value over t >= 0 (it moves monotonically from L0 to Linf)."""
        return min(self.initial, self.final), max(self.initial, self.final)

    def _key(self):
        return (self.initial, self.final, self.rate)

    def __repr__(self):
        return f"exponential_length({self.initial:g}, {self.final:g}, rate={self.rate:g})"


class FunctionLength(Profile):
    """Any callable ``t -> L`` [m]; its derivative is a central difference.

    Each value is checked as it is evaluated (a finite number, ``0 < L <= upper``; ``upper`` is
    set for a parameter set by :meth:`bounded`): otherwise a :class:`ProfileError` naming the
    function, the time and the allowed range stops the run.
    """

    quantity = "length"

    def __init__(self, func, upper: float = math.inf, where: str = ""):
        self.func = func
        self.final = None
        self.upper = upper
        self._where = where

    def bounded(self, upper: float, where: str = "") -> FunctionLength:
        """The same function, its values checked against ``upper`` [m] (``where``: for whom)."""
        return FunctionLength(self.func, upper, where)

    def scalar(self, t: float) -> float:
        value = _call(self.func, t, "total length", " (in m)")
        if not 0.0 < value <= self.upper:
            allowed = ("value > 0" if self.upper == math.inf
                       else f"0 < value <= {format_value(self.upper, 0.0)}")
            raise ProfileError(
                f"the total length function {_function_name(self.func)} returned "
                f"{format_value(value, 0.0, self.upper)} m at t = {t:.6g} s; allowed {allowed} m"
                f"{self._where}")
        return value

    def _key(self):
        return None

    def __call__(self, t):
        return np.array([self.scalar(float(x)) for x in np.ravel(t)]).reshape(np.shape(t))


def exponential_length(initial: float, final: float, rate: float = 8.0) -> ExponentialLength:
    """Total length relaxing exponentially, ``L(t) = (L0 - Linf) exp(-C t) + Linf`` (model.md §6).

    Parameters
    ----------
    initial : float
        L0 [m], > 0.
    final : float
        Linf [m], > 0.
    rate : float, optional
        C [1/s], > 0 (default 8, as in the thesis).

    Returns
    -------
    ExponentialLength
        The profile, with its derivative in closed form.
    """
    return ExponentialLength(initial, final, rate)


def sampled_length(t, length) -> SampledProfile:
    """Total length through samples, PCHIP-interpolated (no overshoot), held beyond them.

    Parameters
    ----------
    t : array_like
        Times [s], strictly increasing, at least 2.
    length : array_like
        Total lengths L [m], all > 0.

    Returns
    -------
    SampledProfile
        The interpolant; its knots are corners the integrator steps onto.
    """
    _no_booleans("total lengths", length)
    prof = SampledProfile(t, length, name_t="length times", name_y="total lengths",
                          quantity="length")
    if np.any(prof.y <= 0.0):
        i = int(np.argmax(prof.y <= 0.0))
        raise ValueError(f"total lengths must be > 0 m; sample {i} is {prof.y[i]:.6g} m")
    return prof


def as_length(total_length) -> Profile:
    """Turn a :class:`Profile` or a callable ``t -> L`` into a length profile."""
    if isinstance(total_length, Profile):
        if total_length.quantity == "activation":
            raise ValueError("total_length of a Generic experiment must be a length profile "
                             f"(exponential_length, sampled_length) or a callable t -> L in m; "
                             f"got an activation profile {total_length!r}")
        return total_length
    if callable(total_length):
        return FunctionLength(total_length)
    raise ValueError(
        "total_length of a Generic experiment must be a length profile "
        "(exponential_length, sampled_length) or a callable t -> L in m, "
        f"got {total_length!r}"
    )
