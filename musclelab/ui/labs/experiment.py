"""The lab of one experiment, built from its description (:class:`ExperimentLab`).

Its controls are the description's form (:mod:`..form`), its introduction the description's
title and text; its run is one ``ml.simulate`` + ``ml.equilibria`` (:mod:`..snapshot`).
:func:`lab_class` gives every registered experiment (``ml.EXPERIMENTS``) its own subclass,
named after it (``IsometricLab`` for "isometric"), so that a new experiment has a lab, a tab
and an entry in the comparison lab without a line of code here.
"""

from __future__ import annotations

import html
import importlib

import ipywidgets as widgets

import musclelab as ml

from .. import lab_class_name
from ..form import ExperimentForm
from ..snapshot import take_snapshot
from .base import Lab

#: The Parameters section of every experiment's lab (numpydoc).
LAB_PARAMETERS = """
    Parameters
    ----------
    preset : str, optional
        The muscle preset the lab starts with (a name of ``ml.PRESETS``).
    description : ExperimentDescription, optional
        The experiment (default: the class's own).
    **kw
        ``samples`` and ``defer``, as for :class:`~musclelab.ui.labs.base.Lab`.
    """


class ExperimentLab(Lab):
    __doc__ = """The lab of the experiment ``description`` (an
    :class:`~musclelab.experiments.ExperimentDescription`; default: the class's own, see
    :func:`lab_class`).
""" + LAB_PARAMETERS

    description = None

    def __init__(self, preset: str = "soleus", *, description=None, **kw):
        if description is not None:
            self.description = description
        if self.description is None:
            raise ValueError("ExperimentLab needs an experiment description (see "
                             "musclelab.ui.labs.lab_class)")
        d = self.description
        self.kind = d.name
        self.title = d.title
        self.intro = f"<b>{html.escape(d.title)} experiment.</b> {html.escape(d.text)}"
        #: the sections the description asks for, by name (folded: built when first opened)
        self.panels = {}
        super().__init__(preset, **kw)
        for name in d.panels:
            module, cls = PANELS[name]
            panel = getattr(importlib.import_module(f"...{module}", __name__), cls)(self)
            self.panels[name] = panel
            if self.snapshot is not None:
                panel.show(self.snapshot)
        if self.panels:
            view = self.view.box
            view.children = (*view.children, *(p.box for p in self.panels.values()))

    def _redraw_block(self, snap, index: int) -> None:
        super()._redraw_block(snap, index)
        for panel in self.panels.values():
            panel.show(snap)

    def unfold(self) -> None:
        super().unfold()
        for panel in self.panels.values():  # a page without a kernel: drawn and shown
            panel.build()
            panel.box.selected_index = 0

    def _make_controls(self) -> list:
        self.form = ExperimentForm(self.description)
        return list(self.form.controls)

    def forms(self) -> tuple:
        return (self.form,)

    def _control_rows(self) -> list:
        #: Outcome map (musclelab/ui/map_panel.py): its panel is built when first turned on
        self.map_toggle = widgets.ToggleButton(
            value=False, description="Outcome map", icon="th",
            tooltip="Outcome map: how the run ends over two of this lab's settings; a click "
                    "on the map moves the sliders there")
        self.map_toggle.add_class("ml-map-toggle")
        self.map_toggle.observe(lambda change: self._guarded(self._outcome_map,
                                                             bool(change["new"])), "value")
        self.map_panel = None
        return [self.map_toggle, self.form.box]

    @property
    def outcome_map(self) -> bool:
        """True while the outcome map is shown (the toggle)."""
        return bool(self.map_toggle.value)

    @outcome_map.setter
    def outcome_map(self, on: bool) -> None:
        self.map_toggle.value = bool(on)  # its observer does the rest

    def _outcome_map(self, on: bool) -> None:
        from ..map_panel import MapPanel

        children = list(self._controls_box.children)
        if on:
            if self.map_panel is None:
                self.map_panel = MapPanel(self, **self.map_options)
            if self.map_panel.box not in children:
                children.insert(children.index(self.map_toggle) + 1, self.map_panel.box)
                self._controls_box.children = children
            self.map_panel.refresh()
        elif self.map_panel is not None:
            self.map_panel.stop()
            self._controls_box.children = [c for c in children if c is not self.map_panel.box]

    #: Keyword arguments of the map panel when it is built (tests: ``cells``, ``executor``).
    map_options: dict = {}

    def _update_block(self) -> bool:
        ok = super()._update_block()
        if ok and self.map_panel is not None and self.map_toggle.value:
            self.map_panel.refresh()
        return ok

    def _take(self, *inputs):
        return take_snapshot(*inputs)

    def settings_words(self) -> str:
        return ", ".join(w for w in (self.form.words(), self.activation_panel.describe()) if w)


#: The sections a description's ``panels`` name: name -> (module of musclelab.ui, class),
#: imported when a lab that shows it is built.
PANELS = {"force_velocity": ("force_velocity_panel", "ForceVelocityPanel")}

_CLASSES: dict = {}


def lab_class(name: str) -> type:
    """The :class:`ExperimentLab` subclass of the registered experiment ``name`` (one class
    per description, made on first use); ValueError for a name not in ``ml.EXPERIMENTS``."""
    if name not in ml.EXPERIMENTS:
        raise ValueError(f"no experiment {name!r}; the experiments are "
                         f"{', '.join(ml.EXPERIMENTS)}")
    description = ml.EXPERIMENTS[name]
    cls = _CLASSES.get(name)
    if cls is None or cls.description is not description:
        cls = type(lab_class_name(name), (ExperimentLab,), {
            "description": description, "kind": description.name,
            "title": description.title, "__module__": __name__,
            "__doc__": f"The {description.name} lab: {description.summary}.\n\n    "
                       f"{description.text}\n" + LAB_PARAMETERS})
        _CLASSES[name] = cls
    return cls
