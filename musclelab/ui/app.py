"""The whole teaching app: the four labs as tabs, each built when it is first wanted."""

from __future__ import annotations

import gc
import html
import os

import ipywidgets as widgets

from .labs import ComparisonLab, GenericLab, IsometricLab, IsotonicLab

TAB_TITLES = ("Isometric", "Isotonic", "Generic", "Rigid vs elastic")
KINDS = ("isometric", "isotonic", "generic", "comparison")
LAB_CLASSES = {"isometric": IsometricLab, "isotonic": IsotonicLab, "generic": GenericLab,
               "comparison": ComparisonLab}
#: Set to "1" in the environment, ``App()`` builds every lab at once (see ``build_all``): the
#: HTML export sets it for the kernels it runs, so that every tab of an exported page has its lab.
BUILD_ALL_ENV = "MUSCLELAB_BUILD_ALL_LABS"


class App(widgets.VBox):
    """``ml.ui.App()``: a VBox holding a Tab with the isometric, isotonic and generic labs and
    the rigid-versus-elastic comparison.

    The labs are ``app.isometric``, ``app.isotonic``, ``app.generic`` and ``app.comparison``;
    the Tab is ``app.tabs``. Only the isometric lab is built at once: a lab's widgets are a
    third of the page, and the browser draws every tab's widgets when the page opens. The
    others are built
    when their tab is first selected (a line of text holds their place until then) or when
    Python first asks for them. ``build_all=True`` builds them all at once, for a page without
    a kernel (the HTML export); the default ``None`` reads ``BUILD_ALL_ENV`` from the
    environment ("1": build all).
    """

    def __init__(self, preset: str = "soleus", *, build_all: bool | None = None):
        self.preset = preset
        self._labs: dict = {}
        self._placeholders = [_placeholder(title) for title in TAB_TITLES]
        self.tabs = widgets.Tab(children=list(self._placeholders), titles=TAB_TITLES)
        self.tabs.add_class("ml-tabs")
        if build_all is None:
            build_all = os.environ.get(BUILD_ALL_ENV, "") == "1"
        for kind in KINDS if build_all else KINDS[:1]:
            self.lab(kind)
        self.tabs.observe(self._on_tab, "selected_index")
        super().__init__(children=[self.tabs], layout=widgets.Layout(width="100%"))
        self.add_class("ml-app")

    def lab(self, kind: str):
        """The lab of ``kind`` ("isometric", "isotonic", "generic" or "comparison"), built and
        put in its tab on first use."""
        if kind not in LAB_CLASSES:
            raise ValueError(f"kind must be one of {', '.join(KINDS)}; got {kind!r}")
        if kind not in self._labs:
            lab = LAB_CLASSES[kind](self.preset)
            self._labs[kind] = lab
            children = list(self.tabs.children)
            children[KINDS.index(kind)] = lab
            self.tabs.children = children
        return self._labs[kind]

    @property
    def isometric(self):
        return self.lab("isometric")

    @property
    def isotonic(self):
        return self.lab("isotonic")

    @property
    def generic(self):
        return self.lab("generic")

    @property
    def comparison(self):
        return self.lab("comparison")

    @property
    def labs(self) -> tuple:
        """All four labs (built if they were not yet)."""
        return tuple(self.lab(kind) for kind in KINDS)

    def built(self) -> tuple:
        """The kinds of the labs built so far."""
        return tuple(kind for kind in KINDS if kind in self._labs)

    def _on_tab(self, change) -> None:
        index = change["new"]
        if index is None or not 0 <= index < len(KINDS):
            return
        try:
            self.lab(KINDS[index])
        except Exception as exc:  # noqa: BLE001 - a callback: never a traceback on the page
            self._placeholders[index].value = (
                f"<p class='ml-lab-error'>This lab could not be built: "
                f"{html.escape(type(exc).__name__)}: {html.escape(str(exc))}</p>")


def freeze_heap() -> None:
    """Collect, then move every object alive into the garbage collector's permanent generation
    (:func:`gc.freeze`): the widgets of the labs, some 10^5 objects, live as long as the page,
    and a full collection that walks them takes about 50 ms, a stall in the middle of a slider
    drag; frozen, it takes microseconds. It acts on the whole process, so it belongs where the
    process is prepared, not in a widget: the app notebook does it once the app is built, and
    the class server once a kernel has run its notebook (benchmarks do it after building the
    labs they drive)."""
    gc.collect()
    gc.freeze()


def _placeholder(title: str) -> widgets.HTML:
    box = widgets.HTML(f"<p style='color:#555;padding:12px'>Building the {title.lower()} "
                       f"lab…</p>")
    box.add_class("ml-lab-placeholder")
    return box
