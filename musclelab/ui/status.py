"""The status line: what is happening, in plain words, and errors without tracebacks.

:func:`describe` turns a snapshot into a sentence such as "Steady state at A: muscle length
32.3 mm, tendon force 1434 N."; :func:`explain_error` turns an exception into one a student can
act on. :class:`StatusLine` is the HTML widget (CSS classes ``ml-status`` and ``ml-live``: a live
region, announced by screen readers, see :mod:`.access`) that shows them.
"""

from __future__ import annotations

import html
from dataclasses import dataclass

import ipywidgets as widgets

import musclelab as ml

from .access import LIVE

#: A run ends "at" an equilibrium when its final muscle length is this close to it [mm].
AT_EQUILIBRIUM_MM = 0.5
KEPT = "The plots still show the last valid setting."
COLOURS = {"ok": "#1b5e20", "info": "#0d47a1", "warning": "#8a4b00", "error": "#b71c1c"}
BACKGROUNDS = {"ok": "#e8f5e9", "info": "#e3f2fd", "warning": "#fff3e0", "error": "#ffebee"}


@dataclass(frozen=True)
class Status:
    """A message for the status line: ``level`` is ok, info, warning or error."""

    level: str
    text: str
    details: str = ""


def _distance(mark, length_mm: float) -> float:
    """Distance [mm] from a muscle length to an equilibrium (0 inside a rest interval)."""
    if mark.interval_mm is not None:
        lo, hi = mark.interval_mm
        return max(lo - length_mm, 0.0, length_mm - hi)
    return abs(mark.length_mm - length_mm)


def _where(mark) -> str:
    """Words for an equilibrium outside the physical range or an interval of rest."""
    if mark.interval_mm is not None:
        lo, hi = mark.interval_mm
        return (f" Every muscle length from {lo:.1f} to {hi:.1f} mm is at rest here: tendon and "
                "parallel element are both slack.")
    if mark.outside == "beyond LM_max":
        return (f" {mark.label} lies beyond LM_max: the contractile element makes almost no "
                "force there, the parallel element alone holds the load.")
    if mark.outside:
        return f" {mark.label} lies below LM_min, outside the muscle's working range."
    return ""


def describe(snap) -> Status:
    """Plain-words summary of a run: the steady state reached and its force, or why it stopped."""
    res = snap.result
    details = " ".join(part for part in (measures_summary(res), events_summary(snap)) if part)
    if not res.ok:
        return Status("warning", f"{res.message} The plots show the run up to that point.",
                      details)
    LM, FT = float(snap.muscle_length[-1]), float(snap.tendon_force[-1])
    steady = any(e.name == "steady_state" for e in res.events)
    mark = min(snap.marks, key=lambda mk: _distance(mk, LM), default=None)
    if steady and mark is not None and _distance(mark, LM) <= AT_EQUILIBRIUM_MM:
        text = (f"Steady state at {mark.label}: muscle length {LM:.1f} mm, tendon force "
                f"{FT:.0f} N.{_where(mark)}")
        return Status("ok", text, details)
    if steady:
        return Status("ok", res.message, details)
    text = res.message
    v = float(snap.contraction_speed[-1])
    ahead = [mk for mk in snap.marks if mk.stable and (mk.length_mm - LM) * v > 0]
    if ahead:
        target = min(ahead, key=lambda mk: abs(mk.length_mm - LM))
        text += f" It is moving towards {target.label} ({target.length_mm:.1f} mm)."
    return Status("info", text, details)


def measures_summary(result) -> str:
    """``"Measured: <meaning> = 7.25 mm; ..."`` for the figures an experiment measures
    (:attr:`musclelab.Result.measures`), lengths in mm."""
    items = []
    for measure in result.measures.values():
        value, unit = measure.value, measure.unit
        if unit == "m":
            value, unit = value * 1e3, "mm"
        items.append(f"{measure.meaning} = {value:.4g} {unit}")
    return ("Measured: " + "; ".join(items) + ".") if items else ""


def events_summary(snap) -> str:
    """``"Events: tendon taut at 0.080 s; ..."`` for the events marked on the time plot."""
    items = [f"{label} at {t:.3f} s" for _, t, label, _ in snap.events]
    return ("Events: " + "; ".join(items) + ".") if items else ""


def explain_error(exc: BaseException) -> Status:
    """A status for an exception: the model's own words for a setting it rejects, and a short
    "Something went wrong" (no traceback) for anything unexpected."""
    if isinstance(exc, ml.ModelDomainError):
        return Status("error", f"{exc} {KEPT}")
    if isinstance(exc, (OverflowError, FloatingPointError)):
        return Status("error", "This setting is outside what the model can compute: a force "
                      "grows beyond the range of floating-point numbers (for instance a very "
                      f"stretched tendon or parallel element). Try a less extreme setting. {KEPT}")
    if isinstance(exc, ValueError):
        text = str(exc).rstrip(".")
        return Status("error", f"This setting is outside the model: {text}. {KEPT}")
    return Status("error", f"Something went wrong: {type(exc).__name__}: {exc}. {KEPT}")


class StatusLine:
    """The ``ml-status`` HTML widget."""

    def __init__(self):
        self.widget = widgets.HTML(value="", layout=widgets.Layout(width="100%",
                                                                    min_height="4.8em"))
        self.widget.add_class("ml-status")
        self.widget.add_class(LIVE)  # announced by screen readers (see .access)
        self.status = Status("info", "")
        #: first line, e.g. "Isometric: L = 407.0 mm, LM0 = 52.0 mm, φ = 1.00": the setting the
        #: plots show (the lab sets it with each valid run; it shows with the next message)
        self.caption = ""

    @property
    def text(self) -> str:
        return self.status.text

    @property
    def level(self) -> str:
        return self.status.level

    def show(self, status: Status) -> None:
        self.status = status
        details = (f"<br><span style='color:#444'>{html.escape(status.details)}</span>"
                   if status.details else "")
        caption = (f"<span class='ml-setting' style='color:#222;font-weight:600'>"
                   f"{html.escape(self.caption)}</span><br>" if self.caption else "")
        self.widget.value = (
            f"<div style='padding:4px 10px;border-radius:4px;line-height:1.35;"
            f"color:{COLOURS[status.level]};background:{BACKGROUNDS[status.level]}'>"
            f"{caption}{html.escape(status.text)}{details}</div>"
        )

    def show_error(self, exc: BaseException) -> None:
        self.show(explain_error(exc))
