"""The offline HTML site (musclelab/site, `make html`): its pages, what they load, their stored
widget state and their static figures; the pieces (ticks, SVG, state trimming, the API and
model pages); the command line. One export per session (conftest's ``exported_site``); the
pages in a real browser: tests/browser/test_site_pages.py."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import nbformat
import numpy as np
import pytest
from site_pages import (
    MODEL_SAMPLE,
    NODE_MODULES,
    REPO,
    SVG_NS,
    css_urls,
    figure_ids,
    links,
    path_points,
    resources,
    static_figures,
    tag_attributes,
    widget_state,
)

import musclelab as ml
from musclelab.site import api_page, model_page, static_figure
from musclelab.site.assets import SHIPPED_MODULES
from musclelab.site.errors import ExportError
from musclelab.site.widget_state import WIDGET_VIEW, Models, array, references, trimmed

NOTEBOOKS = sorted((REPO / "notebooks").glob("*.ipynb"))
#: Static figures carry pixel coordinates with two decimals.
PIXEL = 0.006
REMOTE = re.compile(r"^\s*(https?:)?//", re.IGNORECASE)


def _page(site, name: str) -> str:
    return (site.out / name).read_text(encoding="utf-8")


def _notebook_pages(site) -> list[Path]:
    return [site.out / f"{nb.stem}.html" for nb in NOTEBOOKS]


def _first_heading(path: Path) -> str:
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            match = re.search(r"^#+\s+(.+)$", cell.source, re.MULTILINE)
            if match:
                return match.group(1).strip()
    raise AssertionError(f"{path.name} has no heading")


# --- the site as a whole --------------------------------------------------------------------


def test_a_page_per_notebook_and_an_index_that_links_them(exported_site):
    assert len(NOTEBOOKS) >= 4  # the app and the three tutorials at least
    index = {href: text for href, text, nav in links(_page(exported_site, "index.html"))
             if not nav}
    for nb in NOTEBOOKS:
        page = f"{nb.stem}.html"
        assert (exported_site.out / page).is_file(), page
        assert index.get(page) == _first_heading(nb), \
            f"index.html does not name {page} by its first heading"
    for page in ("model.html", "api.html"):
        assert (exported_site.out / page).is_file() and page in index
    # every page links to the index, the model page and the API reference (but itself)
    for page in exported_site.out.glob("*.html"):
        nav = {href for href, _, in_nav in links(page.read_text(encoding="utf-8")) if in_nav}
        assert nav == {"index.html", "model.html", "api.html"} - {page.name}, page.name


def test_pages_load_nothing_from_a_network_and_every_local_file_is_there(exported_site):
    out = exported_site.out
    for page in sorted(out.glob("*.html")):
        text = page.read_text(encoding="utf-8")
        found = resources(text)
        # the widget manager is added by a script of the page, require.js loads bqplot by path
        found += [("widget manager", u)
                  for u in re.findall(r"var widgetRendererSrc = '([^']+)'", text)]
        for paths in re.findall(r"require\.config\(\{paths: (\{.*?\})\}\);", text):
            found += [("require.js path", f"{p}.js") for p in json.loads(paths).values()
                      if p.endswith("/index")]
        found += [("widget CDN", a["data-jupyter-widgets-cdn"])
                  for _, a in tag_attributes(text) if "data-jupyter-widgets-cdn" in a]
        assert found, page.name
        for what, url in found:
            assert not REMOTE.match(url), f"{page.name} loads {url} ({what})"
            assert not url.startswith(("file:", "/")), f"{page.name}: {url} is not relative"
            if what == "widget CDN" or url.startswith(("data:", "#")):
                continue
            target = (out / url.split("#")[0].split("?")[0]).resolve()
            assert target.is_file(), f"{page.name} needs {url} ({what}): not in the site"
        kinds = {what for what, _ in found}
        assert "link stylesheet" in kinds or "stylesheet" in kinds
        if page.stem in {nb.stem for nb in NOTEBOOKS}:
            srcs = [u for what, u in found if what == "script"]
            assert any(u.endswith("require.js") for u in srcs)
            assert any(u.endswith("tex-svg-full.js") for u in srcs)
            assert {"widget manager", "require.js path", "widget CDN"} <= kinds
    for css in out.rglob("*.css"):
        for url in css_urls(css.read_text(encoding="utf-8")):
            assert not REMOTE.match(url), f"{css.name} loads {url}"
    assert (out / "static" / "bqplot" / "index.js").stat().st_size > 100_000


def test_the_stored_widget_state_needs_no_kernel(exported_site):
    for page in _notebook_pages(exported_site):
        text = page.read_text(encoding="utf-8")
        state = widget_state(text)
        assert state is not None, page.name
        models = state["state"]
        modules = {m["model_module"] for m in models.values()}
        assert modules <= SHIPPED_MODULES, f"{page.name}: {modules - SHIPPED_MODULES}"
        assert "anywidget" not in modules  # the batch channel is left out
        for mid, m in models.items():
            for ref in references(m["state"]):
                assert ref in models, f"{page.name}: {m['model_name']} {mid} refers to {ref}"
            for buffer in m.get("buffers", []):
                node = m["state"]
                for key in buffer["path"][:-1]:
                    node = node[key]
                assert isinstance(node, dict | list), (page.name, mid, buffer["path"])
            if "disabled" in m["state"]:
                assert m["state"]["disabled"] is True, f"{page.name}: {m['model_name']} live"
        views = [json.loads(v)["model_id"] for v in re.findall(
            rf'<script type="{re.escape(WIDGET_VIEW)}">\s*(.*?)\s*</script>', text, re.DOTALL)]
        assert views and all(v in models for v in views), page.name


def _reachable_figures(models: Models, root) -> list:
    out, stack = [], [root]
    while stack:
        m = stack.pop(0)
        if m.name == "FigureModel":
            out.append(m)
            continue
        stack[0:0] = models.refs(m.get("children"))
    return out


def test_the_app_page_shows_every_lab_in_its_tab(exported_site):
    state = widget_state(_page(exported_site, "app.html"))
    models = Models(state)
    (tab,) = models.named("TabModel")
    labs = models.refs(tab.get("children"))
    assert [lab.dom_classes for lab in labs] == [
        ("ml-lab-isometric",), ("ml-lab-isotonic",), ("ml-lab-generic",),
        ("ml-lab-quick_release",), ("ml-lab-comparison",), ("ml-lab-ankle",)]
    for lab in labs:
        figures = _reachable_figures(models, lab)
        # three figures per lab; the comparison lab adds the activations and the energy, the
        # quick-release lab its force-velocity section (unfolded on a page without a kernel);
        # the ankle lab has six of its own
        extra = {("ml-lab-comparison",): 2, ("ml-lab-quick_release",): 1,
                 ("ml-lab-ankle",): 3}
        assert len(figures) == 3 + extra.get(lab.dom_classes, 0)
        for figure in figures:
            lines = [m for m in models.refs(figure.get("marks"))
                     if m.name == "LinesModel" and m.get("visible")]
            # the ankle's drawing: a few segments, each a handful of points
            least = 2 if "ml-fig-ankle-drawing" in (figure.get("_dom_classes") or ()) else 10
            assert any(np.isfinite(array(m.get("y"))).sum() > least for m in lines), \
                f"{lab.dom_classes}: a figure without data"
            if "Activations" in figure.get("title"):  # the rigid-tendon analysis was drawn
                (required,) = [m for m in lines if "φ3E, required by the rigid-tendon model"
                               in (m.get("labels") or [])]
                row = list(required.get("labels")).index(
                    "φ3E, required by the rigid-tendon model")
                assert np.isfinite(np.atleast_2d(array(required.get("y")))[row]).sum() > 10


def _lines_match(points, expected) -> bool:
    return len(points) == len(expected) and bool(np.all(np.abs(
        np.asarray(points) - np.asarray(expected)) <= PIXEL))


def test_every_figure_has_a_static_svg_with_its_lines_data(exported_site):
    for page in _notebook_pages(exported_site):
        text = page.read_text(encoding="utf-8")
        models = Models(widget_state(text))
        svgs = {svg.get("data-model-id"): svg for svg in static_figures(text)}
        assert sorted(svgs) == sorted(figure_ids(widget_state(text))), page.name
        for fid, svg in svgs.items():
            figure = models[fid]
            assert svg.find(f"{SVG_NS}title").text == figure.get("title")
            plot = svg.find(f".//{SVG_NS}clipPath/{SVG_NS}rect")
            width, height = float(plot.get("width")), float(plot.get("height"))
            axis_labels = {t.text for t in svg.iter(f"{SVG_NS}text")
                           if t.get("class") == "axislabel"}
            # the labels of the axes shown (the ankle's drawing hides its axes)
            shown = [models.ref(a) for a in figure.get("axes")]
            assert axis_labels == {a.get("label") for a in shown if a.get("visible", True)}
            drawn = 0
            for mark in models.refs(figure.get("marks")):
                if mark.name != "LinesModel" or not mark.get("visible"):
                    continue
                sx, sy = (models.ref(mark.get("scales")[d]) for d in ("x", "y"))
                x, y = array(mark.get("x")), array(mark.get("y"))
                rows = y.shape[0] if y.ndim == 2 else 1
                xs = x if x.ndim == 2 else np.tile(x, (rows, 1))
                ys = y if y.ndim == 2 else y[None, :]
                group = [g for g in svg.iter(f"{SVG_NS}g") if g.get("data-model-id") == mark.id]
                paths = [path_points(p.get("d")) for g in group for p in g.iter(f"{SVG_NS}path")
                         if p.get("class") == "line"]
                for row_x, row_y in zip(xs, ys):
                    ok = np.isfinite(row_x) & np.isfinite(row_y)
                    px = (row_x[ok] - sx.get("min")) / (sx.get("max") - sx.get("min")) * width
                    py = (1 - (row_y[ok] - sy.get("min")) / (sy.get("max") - sy.get("min"))) \
                        * height
                    expected = list(zip(px, py))
                    inside = (px >= 0) & (px <= width) & (py >= 0) & (py <= height)
                    if inside.any():
                        assert any(_lines_match(p, expected) for p in paths), \
                            f"{page.name}: a line of {mark.id} is not in its static figure"
                        drawn += 1
                for p in paths:  # and nothing else is
                    assert any(_lines_match(p, list(zip(
                        (rx[np.isfinite(rx) & np.isfinite(ry)] - sx.get("min"))
                        / (sx.get("max") - sx.get("min")) * width,
                        (1 - (ry[np.isfinite(rx) & np.isfinite(ry)] - sy.get("min"))
                         / (sy.get("max") - sy.get("min"))) * height)))
                        for rx, ry in zip(xs, ys))
            assert drawn >= 2, f"{page.name}: {figure.get('title')} has {drawn} lines"


def test_the_print_stylesheet_swaps_the_live_widgets_for_the_static_figures(exported_site):
    css = (exported_site.out / "static" / "site.css").read_text(encoding="utf-8")
    screen, _, printed = css.partition("@media print")
    assert re.search(r"\.ml-print-figures\s*\{\s*display:\s*none", screen)
    assert re.search(r"\.ml-widget-output > \.jupyter-widgets\s*\{\s*display:\s*none",
                     printed)
    assert re.search(r"\.ml-print-figures\s*\{\s*display:\s*block", printed)
    for page in _notebook_pages(exported_site):
        text = page.read_text(encoding="utf-8")
        classes = [a.get("class", "") for _, a in tag_attributes(text)]
        views = re.findall(rf'<script type="{re.escape(WIDGET_VIEW)}">', text)
        assert classes.count("ml-widget-output") == len(views) > 0
        assert classes.count("ml-print-figures") == len(views)
        assert "<!--ml-print-figures" not in text  # every place got its figures


def test_every_notebook_page_loads_the_accessibility_script(exported_site):
    """The labs of a page without a kernel get their controls' names from the script a kernel
    would run (musclelab/ui/access.py); the browser tests check what it does there."""
    from musclelab.ui.access import page_script

    script = exported_site.out / "static" / "musclelab-access.js"
    assert script.read_text(encoding="utf-8") == page_script()
    for page in _notebook_pages(exported_site):
        text = page.read_text(encoding="utf-8")
        assert len(re.findall(r'<script [^>]*src="static/musclelab-access\.js"', text)) == 1


def test_model_page_is_the_markdown_with_its_math_for_mathjax(exported_site):
    text = _page(exported_site, "model.html")
    assert '<script id="MathJax-script" src="static/mathjax/tex-svg-full.js">' in text
    sample = model_page.render(MODEL_SAMPLE)[0]
    assert "<h1" in sample and "A sample model page" in sample
    assert "<table>" in sample and "<td>$F^M_0$</td>" in sample
    assert r"$\sigma = (L^M_{max} - L^M_{opt}) / \sqrt{2 \ln 100}$" in sample
    assert r"$$f_L(L^M) = \exp\!\left(-\frac{(L^M - L^M_{opt})^2}{2\sigma^2}\right)$$" in sample
    assert "<code>tau_0 = phi * F0M * fL(LM)</code>" in sample and "<em>" not in sample
    assert model_page.title_of(MODEL_SAMPLE.read_text()) == "A sample model page"


def test_the_export_takes_one_kernel_per_notebook_and_reports_it(exported_site):
    pages = {p.file: p for p in exported_site.pages}
    # four labs of three figures, the quick release's force-velocity section, the comparison's
    # five, the ankle's six
    assert pages["app.html"].figures == 24
    for nb in NOTEBOOKS:
        if nb.stem != "app":
            # the comparison lab's five; the quick-release lab's three and its force-velocity
            # section, which the tutorial opens; the ankle lab's six
            expected = {"04-rigid-vs-elastic": 5, "05-quick-release": 4,
                        "06-ankle": 6}.get(nb.stem, 3)
            assert pages[f"{nb.stem}.html"].figures == expected
    assert exported_site.size_bytes > 5e6  # the JavaScript alone is ~7 MB
    # every notebook page shows a lab, whose batch channel and accessible names (two
    # anywidgets without a view, musclelab/ui/batch.py and access.py) are left out
    (channel,) = [n for n in exported_site.notes if "anywidget" in n]
    assert exported_site.notes[channel] == 2 * len(NOTEBOOKS)


# --- the pieces ---------------------------------------------------------------------------


@pytest.mark.parametrize(("lo", "hi", "ticks"), [
    (0.0, 1.0, [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]),
    (15.0, 70.0, [15, 20, 25, 30, 35, 40, 45, 50, 55, 60, 65, 70]),
    (0.0, 3600.0, [0, 500, 1000, 1500, 2000, 2500, 3000, 3500]),
    (-0.46, 0.97, [-0.4, -0.2, 0.0, 0.2, 0.4, 0.6, 0.8]),
    (1.0, 0.0, [1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1, 0.0]),
])
def test_ticks_are_those_d3_gives(lo, hi, ticks):
    assert static_figure.nice_ticks(lo, hi) == pytest.approx(ticks, abs=1e-12)


def test_tick_labels_follow_the_axis_format():
    assert static_figure.tick_formatter(".0f", [0, 500])(1500.0) == "1500"
    assert static_figure.tick_formatter(".2f", [0, 0.2])(-0.4) == "\u22120.40"
    default = static_figure.tick_formatter(None, [0.0, 0.1, 0.2])
    assert [default(v) for v in (0.0, 0.30000000000000004, 1.0)] == ["0", "0.3", "1"]
    assert static_figure.tick_formatter(None, [0, 20, 40])(-20.0) == "\u221220"


def _live_figure_state():
    import bqplot as bq
    import ipywidgets as widgets
    from ipywidgets.embed import embed_data

    sx = bq.LinearScale(min=0.0, max=10.0)
    sy = bq.LinearScale(min=-1.0, max=1.0)
    xy = {"x": sx, "y": sy}
    lines = bq.Lines(x=np.linspace(0, 10, 11), y=[np.zeros(11), np.linspace(-1, 1, 11)],
                     scales=xy, colors=["#ff0000", "#0000ff"], line_style="dashed")
    hidden = bq.Lines(x=[0, 10], y=[0.5, 0.5], scales=xy, visible=False)
    size = bq.LinearScale(min=0.0, max=1.0)
    points = bq.Scatter(x=[2.0, 8.0], y=[0.0, 0.5], scales=dict(xy, size=size),
                        size=[1.0, 0.25], default_size=100, names=["A", "B"],
                        selected=[1], selected_style={"fill": "white"}, colors=["#00aa00"])
    label = bq.Label(x=[5.0], y=[0.9], text=["middle"], scales=xy, align="middle")
    fig = bq.Figure(marks=[lines, hidden, points, label], title="A test figure",
                    axes=[bq.Axis(scale=sx, label="x [s]"),
                          bq.Axis(scale=sy, label="y [m]", side="left", tick_format=".1f")],
                    fig_margin={"top": 40, "bottom": 50, "left": 60, "right": 20},
                    layout=widgets.Layout(height="300px"))
    return fig, lines, hidden, points, embed_data(views=[fig])["manager_state"]


def test_a_static_figure_draws_the_figures_own_state():
    fig, lines, hidden, points, state = _live_figure_state()
    models = Models(state)
    svg_text = static_figure.figure_svg(models, models[fig.model_id], width=520)
    import xml.etree.ElementTree as ET

    svg = ET.fromstring(svg_text)
    assert svg.get("viewBox") == "0 0 520 300"
    texts = [t.text for t in svg.iter(f"{SVG_NS}text")]
    assert "A test figure" in texts and "x [s]" in texts and "y [m]" in texts
    assert {"0", "5", "10", "\u22121.0", "0.0", "1.0"} <= set(texts)
    assert "middle" in texts and "A" in texts and "B" in texts
    groups = {g.get("data-model-id"): g for g in svg.iter(f"{SVG_NS}g")
              if g.get("data-model-id")}
    assert hidden.model_id not in groups  # not visible: not drawn
    paths = [p for p in groups[lines.model_id].iter(f"{SVG_NS}path")]
    assert [p.get("stroke") for p in paths] == ["#ff0000", "#0000ff"]
    assert {p.get("stroke-dasharray") for p in paths} == {"10,10"}
    w, h = 520 - 60 - 20, 300 - 40 - 50
    x = np.linspace(0, 10, 11) / 10 * w
    assert _lines_match(path_points(paths[0].get("d")), list(zip(x, np.full(11, h / 2))))
    assert _lines_match(path_points(paths[1].get("d")), list(zip(x, h - x / w * h)))
    circles = list(groups[points.model_id].iter(f"{SVG_NS}circle"))
    assert [c.get("fill") for c in circles] == ["#00aa00", "white"]  # B is selected: hollow
    radii = [float(c.get("r")) for c in circles]
    assert radii == pytest.approx([np.sqrt(100 / np.pi), np.sqrt(25 / np.pi)], abs=0.01)


def test_a_static_figure_writes_no_markup_from_the_state():
    import bqplot as bq
    from ipywidgets.embed import embed_data

    sx, sy = bq.LinearScale(min=0.0, max=1.0), bq.LinearScale(min=0.0, max=1.0)
    lines = bq.Lines(x=[0.0, 1.0], y=[0.0, 1.0], scales={"x": sx, "y": sy})
    fig = bq.Figure(marks=[lines], title="<script>alert(1)</script>",
                    axes=[bq.Axis(scale=sx, label="a <i>label</i>")])
    state = embed_data(views=[fig])["manager_state"]
    # bqplot checks colours; a stored state need not come from bqplot
    state["state"][lines.model_id]["state"]["colors"] = ["red' onmouseover='alert(1)"]
    models = Models(state)
    svg = static_figure.figure_svg(models, models[fig.model_id])
    assert "<script>" not in svg and "<i>" not in svg and "onmouseover" not in svg
    import xml.etree.ElementTree as ET

    (path,) = [p for p in ET.fromstring(svg).iter(f"{SVG_NS}path") if p.get("class") == "line"]
    assert path.get("stroke") == "#1f77b4"  # the colour it was given is not a colour


def _state(models: dict) -> dict:
    return {"version_major": 2, "version_minor": 0, "state": {
        mid: {"model_name": name, "model_module": module, "model_module_version": "1",
              "state": state} for mid, (name, module, state) in models.items()}}


def test_trimming_leaves_out_a_library_without_front_end_unless_it_is_shown():
    state = _state({
        "box": ("VBoxModel", "@jupyter-widgets/controls", {"children": ["IPY_MODEL_fig"]}),
        "fig": ("FigureModel", "bqplot", {"marks": [], "selected": None}),
        "chan": ("AnyModel", "anywidget", {"ready": False}),
    })
    state["state"]["fig"]["buffers"] = [{"path": ["selected", "value"], "data": "",
                                         "encoding": "base64"}]  # stale: selected is None
    out, notes = trimmed(state, SHIPPED_MODULES, views=["box"])
    assert sorted(out["state"]) == ["box", "fig"] and len(notes) == 1 and "anywidget" in notes[0]
    assert "buffers" not in out["state"]["fig"]
    assert "chan" in state["state"]  # the input is left as it was
    with pytest.raises(ExportError, match="displays a anywidget widget"):
        trimmed(state, SHIPPED_MODULES, views=["chan"])
    state["state"]["box"]["state"]["children"].append("IPY_MODEL_chan")
    with pytest.raises(ExportError, match="refers to a anywidget widget"):
        trimmed(state, SHIPPED_MODULES, views=["box"])


def test_the_api_page_documents_every_public_name():
    import musclelab.io as mlio
    import musclelab.ui as mui

    text = api_page.render()
    for prefix, names in (("musclelab", ml.__all__), ("musclelab.io", mlio.__all__),
                          ("musclelab.ui", mui.__all__)):
        for name in names:
            assert f"id='{prefix}.{name}'" in text, f"{prefix}.{name}"
    simulate = re.search(r"<section class='ml-api-entry' id='musclelab.simulate'>(.*?)</section>",
                         text, re.DOTALL).group(1)
    assert "samples: int = 1001" in simulate and "model=&#x27;evolution&#x27;" in simulate
    assert "-&gt; Result" in simulate
    assert "<dt><code>experiment</code> : " in simulate  # the Parameters section
    assert "<h5 class='ml-api-section-title'>Raises</h5>" in simulate
    example = simulate[simulate.index("Examples"):]  # a code block, the prompts kept
    assert "<pre>" in example and "&gt;&gt;&gt;" in example and "import" in example
    assert "href='#musclelab.Result'" in text or 'href="#musclelab.Result"' in text
    assert "&lt;class" not in text  # defaults by name, not repr
    app = re.search(r"id='musclelab.ui.App'>(.*?)</section>", text, re.DOTALL).group(1)
    assert "build_all" in app
    assert "id='musclelab.ui.Lab.update'" in text  # a lab's own methods
    assert "id='musclelab.ui.Lab.observe'" not in text  # not those of ipywidgets


def test_docstring_sections_become_definition_lists():
    linker = api_page.Linker({"musclelab.Result"})
    doc = """One line.

    More text with ``code`` and :class:`~musclelab.Result`.

    Parameters
    ----------
    x : float
        The x, in m.
    flag
        Without a type.

    Returns
    -------
    Result
        What comes back.
    """
    out = api_page.docstring_html(doc, linker)
    assert "<code>code</code>" in out and "href=\"#musclelab.Result\"" in out
    assert "<dt><code>x</code> : <span class='ml-api-type'>float</span></dt>" in out
    assert "<dt><code>flag</code></dt>" in out
    assert "<dt><span class='ml-api-type'>Result</span></dt><dd><p>What comes back.</p>" in out


# --- the command line ---------------------------------------------------------------------


def _cli(*args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "musclelab", *map(str, args)],
                          capture_output=True, text=True, cwd=REPO)


def _one_error_line(proc, status: int, *words) -> None:
    assert proc.returncode == status, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("musclelab: error: "), proc.stderr
    for word in words:
        assert word in lines[0]


def test_export_html_without_the_javascript_says_how_to_get_it(tmp_path):
    proc = _cli("export-html", "--out", tmp_path / "site", "--node-modules", tmp_path / "none")
    _one_error_line(proc, 2, "npm ci", "make html")
    assert not (tmp_path / "site").exists()


def _need_node_modules():
    if not NODE_MODULES.is_dir():
        pytest.skip(f"{NODE_MODULES} is missing (`make test` installs it)")


def test_export_html_never_replaces_a_folder_it_did_not_write(tmp_path):
    _need_node_modules()
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    proc = _cli("export-html", "--out", out, "--node-modules", NODE_MODULES,
                "--model", MODEL_SAMPLE)
    _one_error_line(proc, 2, "other content")
    assert (out / "notes.txt").read_text() == "keep me" and len(list(out.iterdir())) == 1
    proc = _cli("export-html", "--out", tmp_path / "s", "--node-modules", NODE_MODULES,
                "--model", tmp_path / "model.md")
    _one_error_line(proc, 2, "model.md does not exist")


def test_a_failing_notebook_is_named_and_the_previous_site_stays(tmp_path):
    _need_node_modules()
    notebooks = tmp_path / "notebooks"
    notebooks.mkdir()
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# Broken"),
                                         nbformat.v4.new_code_cell("raise ValueError('boom')")])
    nbformat.write(nb, notebooks / "broken.ipynb")
    out = tmp_path / "site"
    out.mkdir()
    (out / ".musclelab-site").write_text("an earlier export\n")
    (out / "index.html").write_text("the earlier site")
    proc = _cli("export-html", "--out", out, "--notebooks", notebooks, "--node-modules",
                NODE_MODULES, "--model", MODEL_SAMPLE)
    _one_error_line(proc, 1, "broken.ipynb", "boom")
    assert (out / "index.html").read_text() == "the earlier site"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notebooks", "site"]  # no leftovers


def test_importing_musclelab_does_not_import_the_exporter():
    code = ("import sys, musclelab, musclelab.cli; "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('nbconvert', 'nbclient')"
            " or m in ('musclelab.site.build', 'musclelab.site.static_figure')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"
    out = subprocess.run([sys.executable, "-c", "import sys, musclelab; "
                          "print('musclelab.site' in sys.modules)"], capture_output=True,
                         text=True, check=True)
    assert out.stdout.strip() == "False"
