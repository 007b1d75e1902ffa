"""The whole teaching app: the three labs as tabs."""

from __future__ import annotations

import ipywidgets as widgets

from .labs import GenericLab, IsometricLab, IsotonicLab

TAB_TITLES = ("Isometric", "Isotonic", "Generic")


class App(widgets.VBox):
    """``ml.ui.App()``: a VBox holding a Tab with the isometric, isotonic and generic labs.

    The labs are ``app.isometric``, ``app.isotonic`` and ``app.generic``; the Tab is
    ``app.tabs``.
    """

    def __init__(self, preset: str = "soleus"):
        self.isometric = IsometricLab(preset)
        self.isotonic = IsotonicLab(preset)
        self.generic = GenericLab(preset)
        self.tabs = widgets.Tab(children=list(self.labs), titles=TAB_TITLES)
        self.tabs.add_class("ml-tabs")
        super().__init__(children=[self.tabs], layout=widgets.Layout(width="100%"))
        self.add_class("ml-app")

    @property
    def labs(self) -> tuple:
        return (self.isometric, self.isotonic, self.generic)
