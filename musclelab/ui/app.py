"""The whole teaching app: a tab per experiment and the comparison, each built when wanted."""

from __future__ import annotations

import gc
import html
import os

import ipywidgets as widgets

import musclelab as ml

from .ankle import AnkleLab
from .labs import ComparisonLab, lab_class

#: The tabs after one per experiment of ``ml.EXPERIMENTS``: the comparison, then the ankle.
COMPARISON = "comparison"
COMPARISON_TITLE = "Rigid vs elastic"
ANKLE, ANKLE_TITLE = "ankle", "Ankle"
#: Set to "1" in the environment, ``App()`` builds every lab at once (see ``build_all``): the
#: HTML export sets it for the kernels it runs, so that every tab of an exported page has its lab.
BUILD_ALL_ENV = "MUSCLELAB_BUILD_ALL_LABS"


def build_lab(name: str, preset: str):
    """The lab called ``name`` (an experiment of ``ml.EXPERIMENTS``, "comparison" or
    "ankle")."""
    if name == ANKLE:
        return AnkleLab(preset)
    return ComparisonLab(preset) if name == COMPARISON else lab_class(name)(preset)


class App(widgets.VBox):
    """``ml.ui.App()``: a VBox holding a Tab with one lab per experiment of
    ``ml.EXPERIMENTS`` (in its order), the rigid-versus-elastic comparison and the ankle.

    ``app.lab(name)`` is the lab of an experiment (``app.lab("isometric")``, also
    ``app.isometric``) or ``app.comparison``; the Tab is ``app.tabs``. Only the first lab is
    built at once: a lab's widgets are a third of the page, and the browser draws every
    tab's widgets when the page opens. The others are built when their tab is first selected
    (a line of text holds their place until then) or when Python first asks for them.
    ``build_all=True`` builds them all at once, for a page without a kernel (the HTML
    export); the default ``None`` reads ``BUILD_ALL_ENV`` from the environment ("1": build
    all).

    Parameters
    ----------
    preset : str, optional
        The muscle preset every lab starts with (a name of ``ml.PRESETS``).
    build_all : bool or None, optional
        Build every lab at once (True), only the first (False), or as ``BUILD_ALL_ENV`` says
        (None).
    """

    def __init__(self, preset: str = "soleus", *, build_all: bool | None = None):
        self.preset = preset
        #: the labs' names, in tab order
        self.names = (*ml.EXPERIMENTS, COMPARISON, ANKLE)
        titles = (*(d.title for d in ml.EXPERIMENTS.values()), COMPARISON_TITLE, ANKLE_TITLE)
        self._labs: dict = {}
        if build_all is None:
            build_all = os.environ.get(BUILD_ALL_ENV, "") == "1"
        first = self.names if build_all else self.names[:1]
        # every tab not built yet shows one placeholder (one widget model on the page, not
        # one per tab: each model costs the page's first render ~1 ms to create)
        self._placeholder = None if build_all else _placeholder()
        self.tabs = widgets.Tab(
            children=[build_lab(name, preset) if name in first else self._placeholder
                      for name in self.names], titles=titles)
        self._labs = {name: lab for name, lab in zip(self.names, self.tabs.children)
                      if name in first}
        self.tabs.add_class("ml-tabs")
        if build_all:  # no kernel to build the folded parts later
            for lab in self._labs.values():
                lab.unfold()
        self.tabs.observe(self._on_tab, "selected_index")
        super().__init__(children=[self.tabs], layout=widgets.Layout(width="100%"))
        self.add_class("ml-app")

    def lab(self, kind: str):
        """The lab of ``kind`` (an experiment's name, or "comparison"), built and put in its
        tab on first use."""
        if kind not in self.names:
            raise ValueError(f"kind must be one of {', '.join(self.names)}; got {kind!r}")
        if kind not in self._labs:
            lab = build_lab(kind, self.preset)
            self._labs[kind] = lab
            children = list(self.tabs.children)
            children[self.names.index(kind)] = lab
            self.tabs.children = children
        return self._labs[kind]

    def __getattr__(self, name):
        # app.isometric, app.isotonic, ...: the lab of each registered experiment
        if not name.startswith("_") and name in self.__dict__.get("names", ()):
            return self.lab(name)
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    @property
    def comparison(self):
        return self.lab(COMPARISON)

    @property
    def ankle(self):
        return self.lab(ANKLE)

    @property
    def experiment_labs(self) -> tuple:
        """The labs of one muscle (every experiment's and the comparison), built if needed."""
        return tuple(self.lab(name) for name in self.names if name != ANKLE)

    @property
    def labs(self) -> tuple:
        """Every lab, in tab order (built if they were not yet)."""
        return tuple(self.lab(name) for name in self.names)

    def built(self) -> tuple:
        """The names of the labs built so far, in tab order."""
        return tuple(name for name in self.names if name in self._labs)

    def _on_tab(self, change) -> None:
        index = change["new"]
        if index is None or not 0 <= index < len(self.names):
            return
        try:
            self.lab(self.names[index])
        except Exception as exc:  # noqa: BLE001 - a callback: never a traceback on the page
            children = list(self.tabs.children)
            children[index] = widgets.HTML(
                f"<p class='ml-lab-error'>This lab could not be built: "
                f"{html.escape(type(exc).__name__)}: {html.escape(str(exc))}</p>")
            self.tabs.children = children


def freeze_heap() -> None:
    """Collect, then move every object alive into the garbage collector's permanent generation
    (:func:`gc.freeze`): the widgets of the labs, some 10^5 objects, live as long as the page,
    and a full collection that walks them is a stall in the middle of a slider drag; frozen,
    they are no longer walked. It acts on the whole process, so it belongs where the
    process is prepared, not in a widget: the app notebook does it once the app is built, and
    the class server once a kernel has run its notebook (benchmarks do it after building the
    labs they drive)."""
    gc.collect()
    gc.freeze()


def _placeholder() -> widgets.HTML:
    """What a tab shows until its lab is built (when the tab is first chosen)."""
    box = widgets.HTML("<p style='color:#555;padding:12px'>Building this lab…</p>")
    box.add_class("ml-lab-placeholder")
    return box
