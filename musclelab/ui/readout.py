"""The numbers of the rigid-versus-elastic lab, in words and in a small table.

:func:`describe_comparison` is the status line's sentence: the evolution law's outcome (as for
any lab), the lag of its response behind the classic models, the thesis's lag of the evolution
law re-run with the rigid model's activation, and why a formulation did not run.
:class:`ComparisonReadout` (CSS class ``ml-readout``) is an HTML table under the figures: per
formulation the final state, rise time, lag, peak speed, the work done on the unit and the
integrated energy balance, and the thesis's work figures.
"""

from __future__ import annotations

import html
import math

import ipywidgets as widgets

from .comparison import FORMULATIONS, TITLES, WORDS
from .figures.style import FORMULATION_COLOURS
from .status import Status, describe

#: A lag shorter than this [s] is "at the same time" (a sample of a 401-sample, 1-s run is
#: 2.5 ms; the half-response time is interpolated between samples).
SAME_TIME_S = 5e-4


def _quantity(summary) -> str:
    return "force" if summary.response == "tendon_force" else "length"


def lag_words(snap) -> str:
    """The lags in words: the evolution law's half response behind each classic model's
    (:attr:`musclelab.ComparisonSummary.lag`), and the thesis's comparison (the evolution law
    re-run with phi3E against its own run, :attr:`musclelab.RigidTendonAnalysis.lag`)."""
    summary = snap.summary
    quantity = _quantity(summary)
    parts = []
    for name in ("rigid_hill", "elastic_hill"):
        lag = summary.lag.get(name)
        if snap.runs[name].refused or lag is None:
            continue
        if abs(lag) < SAME_TIME_S:
            parts.append(f"at the same time as {WORDS[name]}")
        else:
            parts.append(f"{abs(lag) * 1e3:.0f} ms {'after' if lag > 0 else 'before'} "
                         f"{WORDS[name]}")
    if parts:
        text = (f"Lag: the evolution law reaches half of its {quantity} change "
                f"{' and '.join(parts)}.")
    else:
        text = f"Lag: the {quantity} hardly changes, or no classic model ran: nothing to time."
    a = snap.analysis
    if a is not None and a.lag is not None:
        if abs(a.lag) < SAME_TIME_S:
            text += (" Re-run with the rigid model's activation φ3E, the evolution law keeps "
                     "its own timing (the thesis's comparison).")
        else:
            text += (f" Re-run with the rigid model's activation φ3E, it "
                     f"{'lags' if a.lag > 0 else 'runs ahead of'} its own run by "
                     f"{abs(a.lag) * 1e3:.0f} ms (the thesis's comparison).")
    return text


def formulation_notes(snap) -> list[str]:
    """A sentence for every formulation that was refused or stopped, for phi3E leaving
    [0, 1], and for the activation the evolution law needs to follow the rigid model's run
    leaving it."""
    notes = []
    for run in snap.runs.values():
        who = WORDS[run.name][0].upper() + WORDS[run.name][1:]
        if run.refused:
            notes.append(f"{who} did not run. {run.message}")
        elif run.stopped:
            notes.append(f"{who} stopped early. {run.message}")
    if snap.analysis is not None and snap.analysis.outside:
        notes.append(snap.analysis.message)
    if snap.analysis_note:
        notes.append(snap.analysis_note)
    if snap.evolution_activation_note and (snap.rigid_inverse is None
                                           or not snap.rigid_inverse.ok):
        notes.append(snap.evolution_activation_note)  # said where it leaves [0, 1]
    return notes


def describe_comparison(snap) -> Status:
    """The status line of the rigid-versus-elastic lab for ``snap``."""
    base = describe(snap.base)
    details = " ".join([*formulation_notes(snap), base.details]).strip()
    return Status(base.level, f"{base.text} {lag_words(snap)}", details)


# --- the table ------------------------------------------------------------------------------


def _number(value, fmt: str, scale: float = 1.0) -> str:
    if value is None or isinstance(value, bool):
        return "—"
    value = float(value) * scale
    return format(value, fmt) if math.isfinite(value) else "—"


def _rows(snap) -> list[tuple[str, dict]]:
    """(row label, formulation -> text) of the table."""
    s = snap.summary
    rows = [
        ("final muscle length [mm]", {n: _number(s.final_muscle_length[n], ".1f", 1e3)
                                      for n in FORMULATIONS}),
        ("final tendon force [N]", {n: _number(s.final_tendon_force[n], ".0f")
                                    for n in FORMULATIONS}),
        (f"rise time 10–90 % of the {_quantity(s)} change [ms]",
         {n: _number(s.rise_time[n], ".0f", 1e3) for n in FORMULATIONS}),
        ("lag of the evolution law at half response [ms]",
         {n: ("—" if n == "evolution" else _number(s.lag[n], ".0f", 1e3))
          for n in FORMULATIONS}),
        ("peak shortening speed [m/s]", {n: _number(s.peak_shortening_speed[n], ".3f")
                                         for n in FORMULATIONS}),
        ("work on the unit ∫FT dL [J]", {n: _number(s.external_work[n], ".3g")
                                         for n in FORMULATIONS}),
    ]
    audits = {n: snap.runs[n].audit for n in FORMULATIONS}
    for label, attr in (("energy in ∫P dt [J]", "work_in"),
                        ("stored energy change ΔΨ [J]", "stored_change"),
                        ("dissipated ∫D dt [J]", "dissipated"),
                        ("balance residual [J]", "residual")):
        rows.append((label, {n: _number(getattr(a, attr), ".4g") if a is not None else "—"
                             for n, a in audits.items()}))
    return rows


def _unclamped_words(snap) -> str:
    free, evolution = snap.free_audit, snap.runs["evolution"].audit
    if free is None or evolution is None:
        return ""
    change = free.dissipated - evolution.dissipated
    if free.violated.any():
        t = free.t[free.violated]
        return (f"Without the clamp of eq. 2.9 (FCE = k (v + vmax) also below −vmax) the "
                f"dissipation is negative on {int(free.violated.sum())} samples between "
                f"{t[0]:.3f} and {t[-1]:.3f} s: the second law is broken there. ∫D dt changes "
                f"by {change:.4g} J.")
    return ("Without the clamp of eq. 2.9 the dissipation stays ≥ 0 in this run "
            f"(∫D dt changes by {change:.4g} J): the muscle never shortens faster than vmax "
            "while the active element is strong enough to matter.")


class ComparisonReadout:
    """The ``ml-readout`` HTML widget: the comparison's figures as a table."""

    def __init__(self):
        self.widget = widgets.HTML("", layout=widgets.Layout(width="100%"))
        self.widget.add_class("ml-readout")
        self.rows: list[tuple[str, dict]] = []

    def show(self, snap, unclamped: bool = False) -> None:
        """Write the table of ``snap``; ``unclamped``: add the evolution law's energy balance
        without the clamp of eq. 2.9."""
        self.rows = _rows(snap)
        head = "".join(
            # the formulation's colour as a bar under its name (text in that colour would fall
            # below WCAG AA's contrast)
            f"<th style='text-align:right;padding:1px 8px;color:#1a1a1a;"
            f"border-bottom:3px solid {FORMULATION_COLOURS[n]}'>"
            f"{html.escape(TITLES[n])}</th>" for n in FORMULATIONS)
        body = "".join(
            f"<tr><td style='padding:1px 8px 1px 0'>{html.escape(label)}</td>"
            + "".join(f"<td style='text-align:right;padding:1px 8px'>{html.escape(values[n])}"
                      "</td>" for n in FORMULATIONS) + "</tr>"
            for label, values in self.rows)
        notes = []
        if snap.analysis is not None:
            a = snap.analysis
            notes.append(a.message)
            notes += [str(v) for v in a.figures.values()]
        if unclamped:
            notes.append(_unclamped_words(snap))
        items = "".join(f"<li>{html.escape(n)}</li>" for n in notes if n)
        value = (f"<div style='font-size:12px;line-height:1.35'>"
                 f"<table style='border-collapse:collapse'><tr><th></th>{head}</tr>{body}"
                 f"</table><ul style='margin:4px 0 0 0;padding-left:18px'>{items}</ul></div>")
        if self.widget.value != value:
            self.widget.value = value

    def value(self, label: str, name: str) -> str:
        """The text of row ``label`` (its start suffices) for formulation ``name``."""
        for row, values in self.rows:
            if row.startswith(label):
                return values[name]
        raise KeyError(label)
