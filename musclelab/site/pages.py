"""The frame every page of the site shares: MathJax served from ``static/``, the navigation bar,
the site's stylesheet, and the pages that are not notebooks (the index, and the frame of the
model and API pages)."""

from __future__ import annotations

import html
import json
from dataclasses import dataclass
from importlib import resources

from .assets import MATHJAX, STATIC

INDEX, MODEL_PAGE, API_PAGE = "index.html", "model.html", "api.html"
SITE_CSS = "site.css"
#: The script that names the widgets' controls and announces the status line
#: (:mod:`musclelab.ui.access`), loaded by every notebook page.
ACCESS_JS = "musclelab-access.js"
#: What the equations of the pages are written in: TeX between $...$ or \(...\) inline, $$...$$
#: or \[...\] displayed (as in Jupyter's markdown cells). MathJax draws them as SVG (no fonts to
#: load, sharp in print).
MATHJAX_CONFIG = {
    "tex": {"inlineMath": [["$", "$"], ["\\(", "\\)"]],
            "displayMath": [["$$", "$$"], ["\\[", "\\]"]],
            "processEscapes": True, "processEnvironments": True, "tags": "ams"},
    "svg": {"fontCache": "global"},
    "options": {"ignoreHtmlClass": "tex2jax_ignore|jupyter-widgets",
                "processHtmlClass": "tex2jax_process"},
}


@dataclass(frozen=True)
class Link:
    """A page of the site: its file name and the words that link to it."""

    href: str
    title: str


#: ipywidgets typesets widget descriptions with MathJax 2's ``MathJax.Hub.Queue(["Typeset",
#: MathJax.Hub, element])`` whenever ``window.MathJax`` exists; MathJax 3 has
#: ``typesetPromise`` instead. This gives MathJax 3 that one call of a ``Hub``; it runs right
#: after MathJax has loaded, before any widget is drawn.
MATHJAX2_HUB_JS = """(function () {
  var mj = window.MathJax;
  mj.Hub = {Queue: function () {
    for (var i = 0; i < arguments.length; i++) {
      var call = arguments[i];
      if (Array.isArray(call) && call[0] === "Typeset" && call[2]) {
        mj.startup.promise.then(function (element) {
          return function () { return mj.typesetPromise([element]); };
        }(call[2])).catch(function (err) { console.error("MathJax could not typeset", err); });
      }
    }
  }};
})();"""


def mathjax_html(static: str = STATIC) -> str:
    """The script tags that load MathJax 3 from the site itself, configured by
    :data:`MATHJAX_CONFIG`, with :data:`MATHJAX2_HUB_JS` for the widgets."""
    return (f"<script>window.MathJax = {json.dumps(MATHJAX_CONFIG)};</script>\n"
            f"<script id=\"MathJax-script\" src=\"{static}/{MATHJAX}\"></script>\n"
            f"<script>\n{MATHJAX2_HUB_JS}\n</script>")


def nav_html(links: list[Link], current: str) -> str:
    """The navigation bar: the index, the model page and the API reference, and the page
    shown (not a link)."""
    items = []
    for link in links:
        label = html.escape(link.title)
        if link.href == current:
            items.append(f"<span aria-current='page'>{label}</span>")
        else:
            items.append(f"<a href='{html.escape(link.href)}'>{label}</a>")
    return f"<nav class='ml-site-nav'>{' · '.join(items)}</nav>"


def site_links() -> list[Link]:
    """What the navigation bar of every page links to."""
    return [Link(INDEX, "musclelab: contents"), Link(MODEL_PAGE, "The model"),
            Link(API_PAGE, "API reference")]


def site_css() -> str:
    """The site's stylesheet (``static/site.css``): page frame, navigation, print rules."""
    return resources.files(__package__).joinpath("static", SITE_CSS).read_text(encoding="utf-8")


def access_js() -> str:
    """The script ``static/musclelab-access.js`` (:func:`musclelab.ui.access.page_script`):
    the labs of a page without a kernel get the accessible names and styles they get in one."""
    from ..ui.access import page_script

    return page_script()


def standalone_page(title: str, body: str, current: str, *, math: bool = True,
                    static: str = STATIC) -> str:
    """A page of the site that is not a notebook: ``body`` (HTML) in the shared frame."""
    head_math = mathjax_html(static) if math else ""
    return (
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1.0\">\n"
        f"<title>{html.escape(title)}</title>\n"
        f"<link rel=\"stylesheet\" href=\"{static}/{SITE_CSS}\">\n{head_math}\n</head>\n"
        f"<body class=\"ml-page\">\n{nav_html(site_links(), current)}\n"
        f"<main class=\"ml-page-main\">\n{body}\n</main>\n</body>\n</html>\n"
    )


def index_page(notebook_pages: list[Link], *, model: bool = True) -> str:
    """``index.html``: one line per notebook page (its first heading), then the model page and
    the API reference."""
    lines = "".join(f"<li><a href='{html.escape(p.href)}'>{html.escape(p.title)}</a></li>"
                    for p in notebook_pages)
    reference = [f"<li><a href='{MODEL_PAGE}'>The model</a>: the equations, the parameters "
                 f"and the reference results</li>"] if model else []
    reference.append(f"<li><a href='{API_PAGE}'>API reference</a>: the public functions and "
                     f"classes of <code>musclelab</code>, <code>musclelab.io</code> and "
                     f"<code>musclelab.ui</code></li>")
    body = (
        "<h1>musclelab: muscle–tendon mechanics, a teaching lab</h1>\n"
        "<p>An exact solver of the evolution law for the contractile element (Rodríguez Roca "
        "2019) behind interactive figures. These pages work from disk, without a network and "
        "without Python: the figures show the runs stored when the site was made (the "
        "sliders need a running kernel, <code>make app</code>); every figure prints.</p>\n"
        f"<h2>Notebooks</h2>\n<ul class='ml-index'>{lines}</ul>\n"
        f"<h2>Reference</h2>\n<ul class='ml-index'>{''.join(reference)}</ul>\n"
    )
    return standalone_page("musclelab", body, INDEX, math=False)
