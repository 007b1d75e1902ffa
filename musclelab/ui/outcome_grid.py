"""Outcome maps, without widgets: the grid of a lab's settings over two of its inputs, and when
it is computed.

A map varies two settings of a lab (:class:`Axis`: an experiment's input, or the activation
level) over their slider ranges, every other setting as the lab has it (:class:`MapRequest`,
captured from the lab on the event loop's thread), and runs the grid's lanes through
:func:`musclelab.sweep` (:func:`compute`, in chunks between which it can be cancelled). Per
cell it keeps the steady tendon force, the time at which −vmax is first reached (NaN: never)
and the outcome (:data:`CATEGORIES`: settles at A, B, C or another equilibrium, still moving,
stopped early, refused).

:class:`MapJobs` runs the computation off the event loop: a coarse grid at once, the fine one
once the settings have rested for :data:`REST_S`; a newer request supersedes every older one
(a job not started is dropped, a running one stops at its next chunk, a result that is no
longer the newest is never delivered). The grid's sizes come from the panel's constructor; the
app reads them from the environment variable :data:`CELLS_ENV` (:func:`cells_from_env`).
"""

from __future__ import annotations

import asyncio
import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

import musclelab as ml
from musclelab.sweeps import concatenate

from .defaults import ACTIVATION_RANGE, display_unit

#: The axis that is the activation level (the lab's ``activation`` slider).
ACTIVATION = "activation"
#: Cells per side of the coarse map (drawn at once) and the fine one (once the sliders rest).
COARSE_CELLS, FINE_CELLS = 50, 100
#: The environment variable with the map's cells per side: "N" (coarse N, fine 2N) or
#: "N,M" (coarse N, fine M); read by :func:`cells_from_env` (the app's panels).
CELLS_ENV = "MUSCLELAB_MAP_CELLS"
#: Seconds without a change before the fine map is computed.
REST_S = 0.4
#: Lanes per call of ``ml.sweep``: a newer request stops a running map between two chunks.
#: A pass of the sweep's kernel has a fixed cost: a coarse 50 x 50 map in one chunk takes
#: less than half the time of five chunks of 500 (benchmarks/bench_map.py).
CHUNK_LANES = 2500
#: What a map's colour shows: (key, words for the selector).
QUANTITIES = (("outcome", "outcome"), ("force", "steady tendon force"),
              ("vmax_time", "time at which −vmax is first reached"))
#: The outcome categories, in the colour scale's order: (key, words).
CATEGORIES = (("A", "settles at A"), ("B", "settles at B"), ("C", "settles at C"),
              ("other", "settles at another equilibrium"),
              ("moving", "still moving at the end"),
              ("stopped", "stops early (leaves the model's domain: the singular region, ...)"),
              ("refused", "refused (the setting is outside the model)"))
CATEGORY_INDEX = {key: i for i, (key, _) in enumerate(CATEGORIES)}


def cells_from_env(environ=None) -> tuple[int, int]:
    """(coarse, fine) cells per side: :data:`CELLS_ENV` if set and valid ("N" or "N,M",
    each 2 to 400), else (:data:`COARSE_CELLS`, :data:`FINE_CELLS`)."""
    text = (os.environ if environ is None else environ).get(CELLS_ENV, "").strip()
    try:
        parts = [int(p) for p in text.split(",")] if text else []
    except ValueError:
        parts = []
    if len(parts) == 1:
        parts.append(2 * parts[0])
    if len(parts) != 2 or not all(2 <= p <= 400 for p in parts):
        return COARSE_CELLS, FINE_CELLS
    return parts[0], parts[1]


# --- axes ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Axis:
    """One setting a map varies: ``name`` (an input's, or :data:`ACTIVATION`), its words with
    unit (``words``: "total length L [mm]"), its symbol, its range ``low``..``high`` (SI),
    ``factor`` (SI to the slider's unit) and ``control`` (the lab's attribute)."""

    name: str
    words: str
    symbol: str
    unit: str
    low: float
    high: float
    factor: float
    control: str

    def values(self, cells: int) -> np.ndarray:
        """The cells' centres (SI), ``cells`` of them from ``low`` to ``high``."""
        return np.linspace(self.low, self.high, int(cells))

    def edges(self, cells: int) -> np.ndarray:
        """The cells' boundaries in the slider's unit (``cells + 1`` of them)."""
        centres = self.values(cells) * self.factor
        half = (centres[1] - centres[0]) / 2 if cells > 1 else 0.5
        return np.concatenate([centres - half, centres[-1:] + half])


def axis_names(description) -> tuple[str, ...]:
    """The settings a map of ``description`` can vary: its required inputs, and the
    activation."""
    return (*(item.name for item in description.inputs if not item.optional), ACTIVATION)


def default_pair(description) -> tuple[str, str]:
    """The (x, y) a lab's map starts with, read off the description (no experiment is named
    here): among the required inputs that are not the start state, the first and the last
    when there are three or more (quick release: L × F; generic: L0 × C), else the first and
    the activation (isometric: L × φ; isotonic: F × φ)."""
    prescribed = [item.name for item in description.inputs
                  if not item.optional and not item.start]
    if not prescribed:
        return axis_names(description)[0], ACTIVATION
    if len(prescribed) >= 3:
        return prescribed[0], prescribed[-1]
    return prescribed[0], ACTIVATION


def make_axis(description, name: str, parameters) -> Axis:
    """The :class:`Axis` ``name`` of ``description`` for ``parameters``."""
    if name == ACTIVATION:
        return Axis(ACTIVATION, "activation φ", "φ", "", ACTIVATION_RANGE.min,
                    ACTIVATION_RANGE.max, 1.0, "activation")
    item = description.input(name)
    unit, factor = display_unit(item.unit)
    low, high = item.range(parameters)
    words = f"{item.label} {item.symbol}" + (f" [{unit}]" if unit else "")
    return Axis(name, words, item.symbol, unit, float(low), float(high), factor, item.control)


# --- what a map is computed from ------------------------------------------------------------


@dataclass(frozen=True)
class ActivationSetting:
    """The lab's activation panel: ``mode`` ("constant", "step", "ramp"), the ``level``, the
    step's time and the ramp's (start, end) [s]."""

    mode: str = "constant"
    level: float = 1.0
    step_time: float = 0.1
    ramp: tuple = (0.1, 0.3)

    def profile(self, level: float | None = None):
        """The activation of an experiment, at ``level`` (None: this setting's)."""
        level = self.level if level is None else float(level)
        if self.mode == "step":
            return ml.step_activation(float(self.step_time), level)
        if self.mode == "ramp":
            return ml.ramp_activation(float(self.ramp[0]), float(self.ramp[1]), level)
        return level


@dataclass(frozen=True)
class MapRequest:
    """Everything a map depends on (SI units), taken from a lab on the event loop's thread.

    ``values`` are the experiment's inputs as ``(name, value)`` pairs (None: an optional
    input left to its default); ``x``, ``y`` the names of the settings varied; ``cells`` per
    side; ``quantity`` what the colour shows (:data:`QUANTITIES`).
    """

    description: object = field(compare=False, hash=False)
    kind: str
    values: tuple
    activation: ActivationSetting
    parameters: object
    duration: float
    samples: int
    x: str
    y: str
    cells: int
    quantity: str = "outcome"

    @property
    def x_axis(self) -> Axis:
        return make_axis(self.description, self.x, self.parameters)

    @property
    def y_axis(self) -> Axis:
        return make_axis(self.description, self.y, self.parameters)

    def grid_key(self) -> tuple:
        """What the grid's numbers depend on: everything but the values of the two settings
        varied and the quantity shown."""
        varied = {self.x, self.y}
        values = tuple((k, v) for k, v in self.values if k not in varied)
        activation = (self.activation if ACTIVATION not in varied
                      else ActivationSetting(self.activation.mode, 0.0,
                                             self.activation.step_time, self.activation.ramp))
        return (self.kind, values, activation, self.parameters, self.duration, self.samples,
                self.x, self.y, self.cells)

    def with_cells(self, cells: int) -> MapRequest:
        from dataclasses import replace

        return replace(self, cells=int(cells))

    def point(self, x_value: float, y_value: float):
        """The experiment of the cell at ``x_value``, ``y_value`` (SI)."""
        values = dict(self.values)
        level = None
        for name, value in ((self.x, x_value), (self.y, y_value)):
            if name == ACTIVATION:
                level = value
            else:
                values[name] = float(value)
        return self.description.build(values, self.activation.profile(level))

    def experiments(self) -> list:
        """The grid's experiments, row by row (y) and column by column (x) within a row."""
        xs, ys = self.x_axis.values(self.cells), self.y_axis.values(self.cells)
        return [self.point(x, y) for y in ys for x in xs]


# --- the computation ------------------------------------------------------------------------


@dataclass(eq=False)
class OutcomeGrid:
    """A computed map: ``x``, ``y`` the cells' centres (SI), and per cell (``[row, column]``,
    rows along y) ``force`` [N] (steady tendon force; NaN where the run did not settle),
    ``vmax_time`` [s] (NaN: never), ``outcome`` (the sweep's word per lane) and ``code`` (its
    index in :data:`CATEGORIES`; None until the outcome is asked for)."""

    request: MapRequest
    x: np.ndarray
    y: np.ndarray
    final_force: np.ndarray
    steady: np.ndarray
    refused: np.ndarray
    vmax_time: np.ndarray
    message: np.ndarray
    outcome: np.ndarray | None = None

    @property
    def shape(self) -> tuple[int, int]:
        return (len(self.y), len(self.x))

    @property
    def force(self) -> np.ndarray:
        """The steady tendon force [N]; NaN where the run did not settle."""
        return np.where(self.steady, self.final_force, np.nan)

    @property
    def code(self) -> np.ndarray | None:
        if self.outcome is None:
            return None
        return np.vectorize(category, otypes=[int])(self.outcome)

    def colour(self, quantity: str) -> np.ndarray:
        """The numbers the colour shows: ``force`` [N], ``vmax_time`` [s] or the outcome's
        code."""
        if quantity == "outcome":
            return self.code.astype(float)
        return self.force if quantity == "force" else self.vmax_time

    def reusable_for(self, request: MapRequest) -> bool:
        """True if this grid's numbers are those of ``request`` (its quantity aside)."""
        return self.request.grid_key() == request.grid_key()


def category(outcome: str) -> int:
    """The index in :data:`CATEGORIES` of a sweep's outcome word ("A", "moving", ...)."""
    if outcome in CATEGORY_INDEX:
        return CATEGORY_INDEX[outcome]
    return CATEGORY_INDEX["other"]


def outcome_words(outcome: str) -> str:
    """A sweep's outcome word in the legend's words ("settles at A")."""
    if outcome in CATEGORY_INDEX and outcome != "other":
        return dict(CATEGORIES)[outcome]
    return f"settles at {outcome}"


def compute(request: MapRequest, cancelled=None, previous: OutcomeGrid | None = None,
            chunk: int = CHUNK_LANES) -> OutcomeGrid | None:
    """The :class:`OutcomeGrid` of ``request`` (its outcomes only if its quantity is the
    outcome); None if ``cancelled()`` turned True between two chunks. A ``previous`` grid of
    the same numbers is reused (only what it lacks is computed)."""
    cancelled = cancelled or (lambda: False)
    need_outcome = request.quantity == "outcome"
    if previous is not None and previous.reusable_for(request):
        if previous.outcome is not None or not need_outcome:
            previous.request = request
            return previous
        grid = previous
        parts = None
    else:
        xs, ys = request.x_axis.values(request.cells), request.y_axis.values(request.cells)
        experiments = request.experiments()
        parts = []
        for start in range(0, len(experiments), max(int(chunk), 1)):
            if cancelled():
                return None
            parts.append(ml.sweep(experiments[start:start + chunk], request.parameters,
                                  request.duration, request.samples))
        run = concatenate(parts)
        shape = (len(ys), len(xs))
        grid = OutcomeGrid(request, xs, ys,
                           run.final_tendon_force.reshape(shape),
                           run.steady.reshape(shape), run.refused.reshape(shape),
                           run.time_at_vmax.reshape(shape), run.message.reshape(shape))
        grid._parts = parts
    if need_outcome:
        parts = parts if parts is not None else getattr(grid, "_parts", None)
        outcomes = []
        for part in parts:
            if cancelled():
                return None
            outcomes.append(part.outcome)
        grid.outcome = np.concatenate(outcomes).reshape(grid.shape)
    grid.request = request
    return grid


# --- when it is computed --------------------------------------------------------------------


class _Inline:
    """An executor that runs each job at once (outside a running event loop)."""

    def submit(self, fn, *args):
        fn(*args)


class _Handle:
    def cancel(self) -> None:
        pass


def _running_loop():
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


class MapJobs:
    """Runs maps off the event loop; the newest request wins (see the module docstring).

    ``compute(request, cancelled)`` returns a grid or None (cancelled); it runs in
    ``executor`` (default: a thread of its own inside a running event loop, else at once).
    ``deliver(grid)`` and ``on_error(exc)`` run where ``post(fn)`` runs ``fn`` (default: the
    event loop's thread, or at once). ``later(seconds, fn)`` (default: the event loop's
    ``call_later``, or at once) starts the fine map once the settings rest.
    """

    def __init__(self, compute_fn, deliver, on_error, *, executor=None, post=None,
                 later=None, rest_s: float = REST_S):
        self.compute = compute_fn
        self.deliver = deliver
        self.on_error = on_error
        self.rest_s = float(rest_s)
        self._executor, self._post, self._later = executor, post, later
        #: the number of the newest request: a job of an older one is dropped
        self.generation = 0
        self._rest = None
        #: jobs submitted and not finished
        self.running = 0

    def _tools(self):
        loop = _running_loop()
        executor = self._executor
        if executor is None:
            if loop is None:
                executor = _Inline()
            else:
                executor = self._executor = ThreadPoolExecutor(
                    max_workers=1, thread_name_prefix="musclelab-map")
        post = self._post
        if post is None:
            post = loop.call_soon_threadsafe if loop is not None else (lambda fn: fn())
        later = self._later
        if later is None:
            if loop is not None:
                later = loop.call_later
            else:
                def later(delay, fn):
                    fn()
                    return _Handle()
        return executor, post, later

    def request(self, coarse, fine=None) -> int:
        """Compute ``coarse`` now and ``fine`` (None: none) once nothing newer came for
        ``rest_s``; supersedes every older request. Returns the request's number."""
        self.cancel_rest()
        self.generation += 1
        generation = self.generation
        executor, post, later = self._tools()
        self._submit(executor, post, generation, coarse)
        if fine is not None and generation == self.generation:
            self._rest = later(self.rest_s,
                               lambda: self._submit(executor, post, generation, fine))
        return generation

    def cancel_rest(self) -> None:
        if self._rest is not None:
            self._rest.cancel()
            self._rest = None

    def cancel(self) -> None:
        """Drop every job waiting or running (nothing more is delivered)."""
        self.cancel_rest()
        self.generation += 1

    @property
    def busy(self) -> bool:
        """True while a job waits or runs."""
        return self.running > 0

    def current(self, generation: int) -> bool:
        return generation == self.generation

    def _submit(self, executor, post, generation: int, request) -> None:
        if generation != self.generation:
            return
        self.running += 1
        executor.submit(self._run, post, generation, request)

    def _run(self, post, generation: int, request) -> None:
        """In the worker: compute, then hand the grid to the event loop's thread."""
        try:
            if generation != self.generation:
                return
            try:
                grid = self.compute(request, lambda: generation != self.generation)
            except Exception as exc:  # noqa: BLE001 - said in words on the event loop
                error = exc
                post(lambda: self._fail(generation, error))
                return
            if grid is not None and generation == self.generation:
                post(lambda: self._deliver(generation, grid))
        finally:
            self.running -= 1

    def _deliver(self, generation: int, grid) -> None:
        if generation != self.generation:  # superseded meanwhile: never shown
            return
        try:
            self.deliver(grid)
        except Exception as exc:  # noqa: BLE001 - a callback of the event loop
            self.on_error(exc)

    def _fail(self, generation: int, exc) -> None:
        if generation == self.generation:
            self.on_error(exc)


def finite_range(values: np.ndarray) -> tuple[float, float] | None:
    """(min, max) of the finite ``values``; None if there is none."""
    finite = np.asarray(values, float)
    finite = finite[np.isfinite(finite)]
    if finite.size == 0:
        return None
    low, high = float(finite.min()), float(finite.max())
    if math.isclose(low, high, rel_tol=1e-9, abs_tol=1e-12):
        pad = max(abs(low) * 0.05, 1e-3)
        low, high = low - pad, high + pad
    return low, high
