"""Controls of a lab: unit sliders, the activation profile, the muscle parameters, the scrubber.

Every slider shows display units (mm, N, s; :data:`~.defaults.DISPLAY_UNITS`) and says so in
its description; an experiment's own controls are built from its description (:mod:`.form`).
"""

from __future__ import annotations

import dataclasses
import math

import ipywidgets as widgets

import musclelab as ml
from musclelab.parameters import PARAMETER_NAMES

from .defaults import ACTIVATION_RANGE, ACTIVATION_TIME_RANGE, Range, display_unit

DESCRIPTION_WIDTH = "210px"
PARAMETER_DESCRIPTION_WIDTH = "120px"
SLIDER_WIDTH = "100%"


def slider(description: str, value: float, rng: Range, *, css: str | None = None,
           fmt: str = ".1f", tooltip: str = "") -> widgets.FloatSlider:
    """A live (``continuous_update``) FloatSlider with units in its description."""
    s = widgets.FloatSlider(
        value=value, min=rng.min, max=rng.max, step=rng.step, description=description,
        continuous_update=True, readout_format=fmt, tooltip=tooltip or description,
        style={"description_width": DESCRIPTION_WIDTH},
        layout=widgets.Layout(width=SLIDER_WIDTH),
    )
    if css:
        s.add_class(css)
    return s


def set_range(s, rng: Range) -> None:
    """Move a slider's range (any order of old and new bounds); the value is clamped into it."""
    value = min(max(s.value, rng.min), rng.max)
    with s.hold_trait_notifications():
        if rng.min > s.max:
            s.max = rng.max
            s.min = rng.min
        else:
            s.min = rng.min
            s.max = rng.max
        s.step = rng.step
        s.value = value


# --- activation ---------------------------------------------------------------------------


class ActivationControls:
    """Activation φ(t): constant, a step or a ramp (start, end, level).

    ``level`` is the slider with CSS class ``ml-activation``: the constant value, or the level
    the step/ramp reaches (it starts from 0).
    """

    MODES = ("constant", "step", "ramp")

    def __init__(self, level: float = 1.0):
        self.mode = widgets.ToggleButtons(
            options=[("constant", "constant"), ("step", "step"), ("ramp", "ramp")],
            value="constant", description="activation",
            tooltips=["φ constant in time", "φ = 0, then the level from the step time on",
                      "φ rising linearly from 0 to the level between the two times"],
            style={"description_width": "initial", "button_width": "86px"},
        )
        self.mode.add_class("ml-activation-mode")
        self.level = slider("activation φ (0 to 1)", level, ACTIVATION_RANGE,
                            css="ml-activation", fmt=".2f",
                            tooltip="activation φ: 0 = relaxed, 1 = fully active")
        self.step_time = slider("step at t [s]", 0.1, ACTIVATION_TIME_RANGE,
                                css="ml-activation-start", fmt=".2f",
                                tooltip="time at which the activation jumps from 0 to the level")
        self.ramp = widgets.FloatRangeSlider(
            value=(0.1, 0.3), min=ACTIVATION_TIME_RANGE.min, max=ACTIVATION_TIME_RANGE.max,
            step=ACTIVATION_TIME_RANGE.step, description="ramp from, to t [s]",
            continuous_update=True, readout_format=".2f",
            style={"description_width": DESCRIPTION_WIDTH},
            layout=widgets.Layout(width=SLIDER_WIDTH),
            tooltip="the activation rises linearly from 0 to the level between these times",
        )
        self.ramp.add_class("ml-activation-ramp")
        self.box = widgets.VBox([self.mode, self.level, self.step_time, self.ramp])
        self.mode.observe(self._show_mode, "value")
        self._show_mode()

    @property
    def controls(self):
        return (self.mode, self.level, self.step_time, self.ramp)

    def _show_mode(self, change=None):
        self.step_time.layout.display = None if self.mode.value == "step" else "none"
        self.ramp.layout.display = None if self.mode.value == "ramp" else "none"

    def reset(self, level: float = 1.0) -> None:
        self.mode.value = "constant"
        self.level.value = level
        self.step_time.value = 0.1
        self.ramp.value = (0.1, 0.3)

    def profile(self):
        """The activation for an experiment: a float or an ml profile."""
        level = float(self.level.value)
        if self.mode.value == "step":
            return ml.step_activation(float(self.step_time.value), level)
        if self.mode.value == "ramp":
            start, end = (float(x) for x in self.ramp.value)
            return ml.ramp_activation(start, end, level)
        return level

    def describe(self) -> str:
        """Short words for titles, e.g. ``φ = 1.00`` or ``φ: step to 1.00 at 0.10 s``."""
        level = self.level.value
        if self.mode.value == "step":
            return f"φ: step to {level:.2f} at {self.step_time.value:.2f} s"
        if self.mode.value == "ramp":
            a, b = self.ramp.value
            return f"φ: ramp to {level:.2f}, {a:.2f} to {b:.2f} s"
        return f"φ = {level:.2f}"


# --- muscle parameters --------------------------------------------------------------------

SYMBOLS = {"eps0": "ε0", "vmax/LM_opt": "vmax/LM_opt"}


def readout_format(step: float, extra: int = 0) -> str:
    """Readout format with as many decimals as ``step`` has (plus ``extra``)."""
    text = f"{step:.6g}"
    decimals = len(text.split(".")[1]) if "." in text else 0
    return f".{decimals + extra}f"


def parameter_slider(name: str) -> tuple[widgets.FloatSlider, float]:
    """A slider for one field of :class:`ml.MuscleParameters`, built from its metadata.

    Returns the slider (display units) and the factor from SI to display units.
    """
    info = ml.parameter_info(name)
    unit, factor = display_unit(info["unit"])
    lo, hi, step = info["slider"]
    symbol = SYMBOLS.get(info["symbol"], info["symbol"])
    description = f"{symbol} [{unit}]" if unit else symbol
    fmt = readout_format(step * factor, 1 if unit == "N·m" else 0)
    s = slider(description, lo * factor, Range(lo * factor, hi * factor, step * factor),
               css=f"ml-param-{name.replace('_', '-')}", fmt=fmt,
               tooltip=f"{name}: {info['meaning']}")
    s.style.description_width = PARAMETER_DESCRIPTION_WIDTH
    return s, factor


class ParameterPanel:
    """Preset chooser and, folded away in an Accordion, one slider per muscle parameter.

    The sliders are built when the accordion is first opened or Python first asks for them
    (:attr:`sliders`): folded, they are a sixth of a lab's widgets that the page would create
    and draw unseen. Until then the panel shows the preset's values unchanged, and
    :meth:`parameters` is the preset. ``on_build(callback)`` calls ``callback(sliders)`` once
    they exist (at once if they do).
    """

    def __init__(self, preset: str = "soleus"):
        self.preset = widgets.Dropdown(options=list(ml.PRESETS), value=preset,
                                       description="muscle preset",
                                       style={"description_width": DESCRIPTION_WIDTH},
                                       layout=widgets.Layout(width=SLIDER_WIDTH))
        self.preset.add_class("ml-preset")
        self._sliders: dict[str, widgets.FloatSlider] | None = None
        self._built_callbacks = []
        self.factors = {name: display_unit(ml.parameter_info(name)["unit"])[1]
                        for name in PARAMETER_NAMES}
        self.body = widgets.VBox([])
        self.accordion = widgets.Accordion(children=[self.body], titles=("Muscle parameters",),
                                           selected_index=None)
        self.accordion.add_class("ml-parameters")
        self.accordion.observe(self._on_open, "selected_index")
        self.base = ml.preset(preset)
        self.load(self.base)

    @property
    def sliders(self) -> dict[str, widgets.FloatSlider]:
        """One slider per parameter (display units), by field name; built on first use."""
        if self._sliders is None:
            self._build()
        return self._sliders

    @property
    def built(self) -> bool:
        """Whether the sliders exist yet."""
        return self._sliders is not None

    def on_build(self, callback) -> None:
        """Call ``callback(sliders)`` once the sliders are built (now, if they are)."""
        if self.built:
            callback(self._sliders)
        else:
            self._built_callbacks.append(callback)

    def _on_open(self, change) -> None:
        if change["new"] is not None:
            self._build()

    def _build(self) -> None:
        if self._sliders is not None:
            return
        sliders = {}
        for name in PARAMETER_NAMES:
            sliders[name], _ = parameter_slider(name)
        self._sliders = sliders
        self.load(self.base)
        note = widgets.HTML(
            "<small>Ranges come from the model's parameter table (model.md §3). A setting "
            "the model rejects is explained in the status line.</small>")
        self.body.children = [*sliders.values(), note]
        callbacks, self._built_callbacks = self._built_callbacks, []
        for callback in callbacks:
            callback(sliders)

    @property
    def controls(self):
        return (self.preset, *self.sliders.values())

    def load(self, p: ml.MuscleParameters) -> None:
        """Show the values of ``p`` (the range of a slider widens if a value lies outside)."""
        self.base = p
        for name, s in (self._sliders or {}).items():
            value = getattr(p, name) * self.factors[name]
            if not s.min <= value <= s.max:
                set_range(s, Range(min(s.min, value), max(s.max, value), s.step))
            s.value = value

    def parameters(self) -> ml.MuscleParameters:
        """The parameter set shown: the preset, with the fields whose slider moved replaced.

        Fields whose slider still shows the preset's value keep the exact preset value, so the
        reference results (model.md §8) come out to the digit. Raises ValueError for a set the
        model rejects (e.g. LM_min above LM_opt).
        """
        if self._sliders is None:  # not built: nothing moved
            return self.base
        changes = {}
        for name, s in self._sliders.items():
            base = getattr(self.base, name)
            if not math.isclose(s.value, base * self.factors[name], rel_tol=1e-12, abs_tol=0.0):
                changes[name] = s.value / self.factors[name]
        if not changes:
            return self.base
        return dataclasses.replace(self.base, name=f"{self.base.name} (modified)", **changes)


# --- time scrubber ------------------------------------------------------------------------


class Scrubber:
    """Play button and time slider (sample index) that move the state point on every figure."""

    def __init__(self):
        self.play = widgets.Play(value=0, min=0, max=1, step=4, interval=40,
                                 description="play", show_repeat=False,
                                 tooltip="play the run: the state point moves on every figure")
        self.play.add_class("ml-play")
        self.index = widgets.IntSlider(value=0, min=0, max=1, step=1, readout=False,
                                       continuous_update=True, description="time",
                                       tooltip="move the state point along the run",
                                       layout=widgets.Layout(width="100%"))
        self.index.add_class("ml-scrubber")
        self.label = widgets.HTML("t = 0.000 s", layout=widgets.Layout(min_width="110px"))
        self.label.add_class("ml-time-label")
        widgets.jslink((self.play, "value"), (self.index, "value"))
        self.box = widgets.HBox([self.play, self.index, self.label],
                                layout=widgets.Layout(width="100%", align_items="center"))

    def set_samples(self, n: int, index: int) -> None:
        """New run of ``n`` samples; put the state point on ``index``."""
        n = max(int(n), 2)
        index = min(max(int(index), 0), n - 1)
        for w in (self.index, self.play):
            with w.hold_trait_notifications():
                if index > w.max:
                    w.max = n - 1
                    w.value = index
                else:
                    w.value = index
                    w.max = n - 1
