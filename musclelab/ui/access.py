"""Accessible labs: a name for every control, a status line that is announced, a visible focus.

ipywidgets 8 draws a slider's keyboard target, the ``.noUi-handle`` (``role="slider"``),
without an accessible name (its description is a ``<label>`` that labels nothing), the buttons
of a Play widget as icons without text, and, in JupyterLab's light theme, the titles of the
tabs and accordions not chosen in ``#6d6d6d`` on ``#eeeeee`` (4.45:1, below WCAG AA's 4.5:1);
the slider handles have no focus outline. No trait of ipywidgets reaches those elements, so
:data:`SCRIPT`, a few lines of JavaScript, puts it right in the page, for every widget at once:

* each slider handle gets ``aria-label``: its slider's description (the visible label, so that
  what a student sees is what a screen reader says), "… (from)" and "… (to)" for the two
  handles of a range slider; the editable readout becomes a named ``textbox``;
* each button without text gets a name from its icon ("play", "pause", "stop", "repeat")
  unless it has one (a tooltip is one);
* the content of a widget with CSS class :data:`LIVE` (the status line) becomes a polite live
  region (``role="status"``, ``aria-live="polite"``): a screen reader reads each new message;
* a figure inside a widget of class :data:`DESCRIBED` becomes an image (``role="img"``) named
  by the text of its :data:`FIGURE_LABEL` element (a caption a student sees too);
* a style sheet (:data:`CSS`): text at AA contrast, a visible focus ring inside the labs, and
  the figures' boxes not scrollable regions (bqplot draws a figure a few pixels wider than its
  box, which made the box scroll, a region a keyboard cannot reach).

It runs again (at most every :data:`DEBOUNCE_MS`) after widgets are added to the page, so a
tab built when first chosen, a regenerated slider or a new lab are covered too (not after the
SVG elements a figure's redraw adds: a slider move costs it nothing). Where it runs:
in a kernel, :class:`AccessibleNames` (an anywidget without a view, one per kernel, created by
every lab's view: :func:`front_end`) runs it when its model reaches the page (Voila,
JupyterLab); the offline site, which has no anywidget, loads it as a script of its own
(``musclelab.site``).
"""

from __future__ import annotations

import json

import anywidget

#: CSS class of a widget whose content a screen reader announces when it changes.
LIVE = "ml-live"
#: A widget holding a figure (inside a widget of class DESCRIBED_FIGURE) and, somewhere in it,
#: an element of class FIGURE_LABEL whose text names the figure: the figure becomes
#: ``role="img"`` with that text as its ``aria-label`` (the outcome map, musclelab/ui/map_panel.py).
DESCRIBED, DESCRIBED_FIGURE, FIGURE_LABEL = "ml-described", "ml-described-figure", "ml-figure-label"
#: How long the script waits after a change of the page before it names what was added [ms].
DEBOUNCE_MS = 120
#: Focus ring: colour and width (3:1 against white and the light theme's greys).
FOCUS_COLOUR, FOCUS_WIDTH = "#1a5fb4", "2px"

#: What the labs look like beyond ipywidgets' own style (see the module docstring).
CSS = f"""
.ml-app .widget-tab > .lm-TabBar .lm-TabBar-tab,
.ml-app .widget-tab > .lm-TabBar .lm-TabBar-tabLabel,
.ml-controls .jupyter-widget-Collapse-header,
.ml-figures .jupyter-widget-Collapse-header {{
  color: var(--jp-ui-font-color1, #1a1a1a);
}}
.ml-app :focus-visible, .ml-controls :focus-visible, .ml-figures :focus-visible {{
  outline: {FOCUS_WIDTH} solid {FOCUS_COLOUR} !important;
  outline-offset: 2px;
}}
.ml-controls .noUi-handle:focus-visible, .ml-figures .noUi-handle:focus-visible {{
  box-shadow: 0 0 0 4px #ffffff, 0 0 0 6px {FOCUS_COLOUR};
}}
.ml-figures .widget-box {{
  overflow: visible;
}}
"""

#: The script (see the module docstring): defines ``musclelabAccess(document)``, which is
#: idempotent (one observer per page).
SCRIPT = (r"""
function musclelabAccess(doc) {
  const win = doc.defaultView || window;
  if (win.__musclelabAccess) { return; }
  win.__musclelabAccess = true;
  const ICONS = {play: 'play', pause: 'pause', stop: 'stop', retweet: 'repeat',
                 repeat: 'repeat', undo: 'undo'};
  function set(el, name, value) {
    if (el.getAttribute(name) !== value) { el.setAttribute(name, value); }
  }
  function description(widget) {
    const label = widget.querySelector(':scope > .widget-label');
    if (!label) { return ''; }
    return (label.textContent || '').trim() || (label.getAttribute('title') || '').trim();
  }
  function nameSliders(root) {
    root.querySelectorAll('.widget-slider').forEach((slider) => {
      const name = description(slider);
      if (!name) { return; }
      const handles = slider.querySelectorAll('.noUi-handle');
      handles.forEach((handle, i) => {
        const own = handles.length > 1 ? `${name} (${i ? 'to' : 'from'})` : name;
        set(handle, 'aria-label', own);
      });
      const readout = slider.querySelector(':scope > .widget-readout');
      if (readout && readout.isContentEditable) {
        set(readout, 'role', 'textbox');
        set(readout, 'aria-label', `${name}: value`);
      }
    });
  }
  function nameButtons(root) {
    root.querySelectorAll('button').forEach((button) => {
      if ((button.textContent || '').trim() || button.getAttribute('title')
          || button.getAttribute('aria-label') || button.getAttribute('aria-labelledby')) {
        return;
      }
      const icon = button.querySelector('i.fa');
      if (!icon) { return; }
      const kind = [...icon.classList].map((c) => c.replace(/^fa-/, ''))
        .find((c) => c !== 'fa');
      if (!kind) { return; }
      const name = ICONS[kind] || kind.replace(/-/g, ' ');
      set(button, 'aria-label', name);
      set(button, 'title', name);
    });
  }
  function liveRegions(root) {
    root.querySelectorAll('.""" + LIVE + r""" > .widget-html-content').forEach((el) => {
      set(el, 'role', 'status');
      set(el, 'aria-live', 'polite');
    });
  }
  function nameFigures(root) {
    root.querySelectorAll('.""" + DESCRIBED + r"""').forEach((box) => {
      const label = box.querySelector('.""" + FIGURE_LABEL + r"""');
      const figure = box.querySelector('.""" + DESCRIBED_FIGURE + r""" .bqplot');
      if (!label || !figure) { return; }
      set(figure, 'role', 'img');
      set(figure, 'aria-label', (label.textContent || '').trim());
    });
  }
  function run() {
    const root = doc.body;
    if (!root) { return; }
    nameSliders(root);
    nameButtons(root);
    liveRegions(root);
    nameFigures(root);
  }
  const style = doc.createElement('style');
  style.id = 'ml-access-style';
  style.textContent = """ + json.dumps(CSS) + r""";
  (doc.head || doc.documentElement).appendChild(style);
  let timer = null;
  function soon() {
    if (timer === null) { timer = win.setTimeout(() => { timer = null; run(); }, """
          + str(DEBOUNCE_MS) + r"""); }
  }
  // only elements a widget adds count: a figure's redraw, which adds SVG elements on every
  // slider move, does not run the script again (nothing there to name)
  function added(records) {
    for (const record of records) {
      for (const node of record.addedNodes) {
        if (node.nodeType === 1 && !(node instanceof win.SVGElement)) { soon(); return; }
      }
    }
  }
  new win.MutationObserver(added).observe(doc.documentElement, {childList: true, subtree: true});
  run();
}
""")

#: The front end of :class:`AccessibleNames`: run :data:`SCRIPT` once the model is there.
ESM = SCRIPT + """
export default {
  initialize() { musclelabAccess(document); },
};
"""


class AccessibleNames(anywidget.AnyWidget):
    """Runs :data:`SCRIPT` in the page that shows the labs (see the module docstring).

    It has no view: it only needs to exist in the kernel and in the front end."""

    _esm = ESM


_front_end: AccessibleNames | None = None


def front_end() -> AccessibleNames:
    """The kernel's one :class:`AccessibleNames`, created on first use (again if it was
    closed)."""
    global _front_end
    if _front_end is None or _front_end.comm is None:
        _front_end = AccessibleNames()
    return _front_end


def page_script() -> str:
    """:data:`SCRIPT` as a classic script that runs it at once (for a page without a kernel:
    the offline site)."""
    return SCRIPT + "\nmusclelabAccess(document);\n"
