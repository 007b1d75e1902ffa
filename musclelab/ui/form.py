"""The controls of one experiment, built from its description (:class:`ExperimentForm`).

One slider per :class:`~musclelab.experiments.Input`, in display units (:mod:`.defaults`):
labelled "{label} {symbol} [{unit}]", its tooltip the input's meaning, its CSS class the
input's (``Input.css``), its range and starting value the description's for the parameter set.
An optional input gets a checkbox "start at {what None means}" above its slider, which is
disabled while the box is ticked and shows, after each run, the value the run used. The form
turns its values into the experiment (``description.build``), and into words for the status
line. Nothing here knows one experiment from another.
"""

from __future__ import annotations

import ipywidgets as widgets

from .controls import readout_format, set_range, slider
from .defaults import (
    Range,
    display_default,
    display_range,
    display_step,
    display_unit,
    snap,
)


class ExperimentForm:
    """The controls of the experiment ``description`` (see the module docstring).

    ``sliders`` maps each input's name to its slider, ``defaulted`` each optional input's
    name to its checkbox; ``controls`` lists them in the order shown (a checkbox above its
    slider), ``box`` holds them. :meth:`control` finds one by the lab's attribute name
    (``Input.control``; a checkbox: ``"<control>_default"``).
    """

    def __init__(self, description):
        self.description = description
        self.sliders: dict[str, widgets.FloatSlider] = {}
        self.defaulted: dict[str, widgets.Checkbox] = {}
        self._by_name: dict[str, widgets.Widget] = {}
        controls = []
        for item in description.inputs:
            unit = display_unit(item.unit)[0]
            words = f"{item.label} {item.symbol}" + (f" [{unit}]" if unit else "")
            step = display_step(item)
            s = slider(words, 0.0, Range(0.0, 1.0, step), css=item.css,
                       fmt=readout_format(step), tooltip=item.meaning)
            self.sliders[item.name] = s
            self._by_name[item.control] = s
            if item.optional:
                box = widgets.Checkbox(value=True, description=f"start at {item.optional}",
                                       indent=False, tooltip=f"start at {item.optional}",
                                       style={"description_width": "initial"},
                                       layout=widgets.Layout(width="100%"))
                box.add_class(f"{item.css}-default")
                box.observe(self._on_default, "value")
                self.defaulted[item.name] = box
                self._by_name[f"{item.control}_default"] = box
                s.disabled = True
                controls.append(box)
            controls.append(s)
        self.controls = tuple(controls)
        self.box = widgets.VBox(list(controls), layout=widgets.Layout(width="100%"))
        self.box.add_class(f"ml-form-{description.name.replace('_', '-')}")

    def control(self, name: str) -> widgets.Widget:
        """The control the lab calls ``name`` (KeyError if this form has none)."""
        return self._by_name[name]

    def __contains__(self, name: str) -> bool:
        return name in self._by_name

    def _on_default(self, change) -> None:
        for name, box in self.defaulted.items():
            self.sliders[name].disabled = bool(box.value)

    def apply(self, p) -> None:
        """The ranges and starting values of parameter set ``p``; optional inputs back to what
        None means (their boxes ticked)."""
        for item in self.description.inputs:
            s = self.sliders[item.name]
            set_range(s, display_range(item, p))
            s.value = display_default(item, p)
        for box in self.defaulted.values():
            box.value = True

    def _given(self, item) -> bool:
        box = self.defaulted.get(item.name)
        return box is None or not box.value

    def values(self, overrides=None) -> dict:
        """Input name -> value in SI (None for an optional input left to its default);
        ``overrides`` maps sliders to values to use instead of theirs (a run computed ahead)."""
        out = {}
        for item in self.description.inputs:
            s = self.sliders[item.name]
            value = overrides[s] if overrides and s in overrides else s.value
            out[item.name] = (float(value) / display_unit(item.unit)[1]
                              if self._given(item) else None)
        return out

    def experiment(self, activation, overrides=None):
        """The experiment of the values shown (see :meth:`values`); ValueError if invalid."""
        return self.description.build(self.values(overrides), activation)

    def words(self) -> str:
        """The values shown, for the status line: "L = 407.0 mm, LM0 = 52.0 mm" (an optional
        input left to its default is left out)."""
        parts = []
        for item in self.description.inputs:
            if self._given(item):
                s = self.sliders[item.name]
                unit = display_unit(item.unit)[0]
                parts.append(f"{item.symbol} = {s.value:{s.readout_format}}"
                             + (f" {unit}" if unit else ""))
        return ", ".join(parts)

    def show_used(self, result) -> None:
        """Put on each optional input's disabled slider the value the run ``result`` used: the
        start state for the initial muscle length (``Input.start``), else the experiment's
        field of that name."""
        for name, box in self.defaulted.items():
            if not box.value:
                continue
            item = self.description.input(name)
            if item.start:
                used = float(result.muscle_length[0]) if result.t.size else None
            else:
                used = getattr(result.experiment, item.name, None)
            if used is None:
                continue
            s = self.sliders[name]
            value = snap(float(used) * display_unit(item.unit)[1], s.step)
            s.value = min(max(value, s.min), s.max)

