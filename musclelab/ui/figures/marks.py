"""What reaches a mark: only what changed, in one message per mark.

Arrays reach a mark only through :func:`set_xy`, which sends nothing that has not changed;
other traits go through :func:`set_attrs`; a scale's domain through :func:`set_scale`, which
keeps it while a drag stays inside (:func:`~.geometry.sticky_domain`: a new domain would
redraw the axes and every mark). :class:`LineSet` gathers the lines of one multi-line Lines
mark, :class:`PointSet` the points of one Scatter (with their names and hollow points), so
that a figure changes two or three marks per update (see :mod:`musclelab.ui.figures`).
"""

from __future__ import annotations

import numpy as np

from .geometry import THIN_EVERY, THIN_TOLERANCE, bent_samples, sticky_domain
from .style import DARK, LEGEND_ROOM


def set_xy(mark, x, y, **extra) -> None:
    """Give ``mark`` new data in one message; points with a non-finite coordinate are dropped."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.shape == y.shape and x.ndim in (1, 2):
        keep = np.isfinite(x) & np.isfinite(y)
        if keep.ndim == 2:  # several lines, one per row: drop a row with any bad point
            keep = keep.all(axis=1)
        if not keep.all():
            x, y = x[keep], y[keep]
            if "text" in extra:  # one text per point (Label marks)
                extra["text"] = np.asarray(extra["text"])[keep]
    with mark.hold_sync():
        # an unchanged array is not sent again: the front end would redraw the mark for nothing
        if not _same(mark.x, x):
            mark.x = x
        if not _same(mark.y, y):
            mark.y = y
        for name, value in extra.items():
            if not _same(getattr(mark, name), value):
                setattr(mark, name, value)


def _same(old, new) -> bool:
    if isinstance(old, np.ndarray) or isinstance(new, np.ndarray):
        old, new = np.asarray(old), np.asarray(new)
        return old.shape == new.shape and old.dtype.kind == new.dtype.kind and bool(
            np.array_equal(old, new))
    return old == new


def set_attrs(widget, **values) -> None:
    """Set traits of ``widget`` in one message, leaving out those that already have the value
    (an unchanged array would otherwise be sent again and redrawn for nothing)."""
    changed = {k: v for k, v in values.items() if not _same(getattr(widget, k), v)}
    if changed:
        with widget.hold_sync():
            for name, value in changed.items():
                setattr(widget, name, value)


def set_scale(scale, lo: float, hi: float, *, sticky: bool = True) -> None:
    """Set a scale's domain to show ``[lo, hi]``; with ``sticky``, only when it must change
    (see :func:`~.geometry.sticky_domain`)."""
    domain = sticky_domain(scale.min, scale.max, lo, hi, sticky=sticky)
    if domain is not None:
        with scale.hold_sync():
            scale.min, scale.max = domain


def set_legend_range(scale, lo: float, hi: float, *, sticky: bool = True) -> None:
    """:func:`set_scale` to show ``[lo, hi]`` with the room above it that a legend at the top
    takes (LEGEND_ROOM of the range: the labs' legends sit over no data)."""
    set_scale(scale, lo, hi + LEGEND_ROOM * (hi - lo), sticky=sticky)


class LineSet:
    """The lines of one multi-line Lines mark, gathered in drawing order, each with its style.

    Non-finite points are dropped line by line (a line left empty is dropped with its style),
    and shorter lines are padded by repeating their last point, so that every line keeps its
    own colour, opacity and fill however the others fare."""

    def __init__(self):
        self.lines: list[tuple[np.ndarray, np.ndarray]] = []
        self.colours: list[str] = []
        self.opacities: list[float] = []
        self.fill_opacities: list[float] = []
        self.labels: list[str] = []

    def add(self, x, y, colour: str, *, label: str = "", opacity: float = 1.0,
            fill_opacity: float = 0.0) -> None:
        x = np.asarray(x, dtype=float).ravel()
        y = np.asarray(y, dtype=float).ravel()
        keep = np.isfinite(x) & np.isfinite(y)
        if not keep.any():
            return
        self.lines.append((x[keep], y[keep]))
        self.colours.append(colour)
        self.opacities.append(float(opacity))
        self.fill_opacities.append(float(fill_opacity))
        self.labels.append(label)

    def arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, y), one row per line, padded to the longest line (at least two points: bqplot
        would squeeze a single line of one point to a 0-d array, which it refuses)."""
        n = max(2, *(len(x) for x, _ in self.lines))
        xs = np.empty((len(self.lines), n))
        ys = np.empty((len(self.lines), n))
        for row, (x, y) in enumerate(self.lines):
            xs[row, :len(x)], xs[row, len(x):] = x, x[-1]
            ys[row, :len(y)], ys[row, len(y):] = y, y[-1]
        return xs, ys

    def shared_x(self) -> np.ndarray | None:
        """The one x array of all the lines, or None if they differ (a line cut short)."""
        if not self.lines:
            return None
        x0 = self.lines[0][0]
        for x, _ in self.lines[1:]:
            if x is not x0 and not (x.shape == x0.shape and np.array_equal(x, x0)):
                return None
        return x0

    def thin(self, span: float, *, tolerance: float = THIN_TOLERANCE,
             every: int = THIN_EVERY) -> None:
        """Leave out the samples where every line is straight (see :func:`bent_samples`), if
        the lines share their x (curves against time); ``span``: the y axis's span."""
        x = self.shared_x()
        if x is None or x.size < 3:
            return
        keep = bent_samples(np.vstack([y for _, y in self.lines]), span,
                            tolerance=tolerance, every=every)
        self.lines = [(x[keep], y[keep]) for _, y in self.lines]

    def send(self, mark, *, fill: bool = False) -> None:
        """Give ``mark`` these lines and their styles in one message (hidden when empty); lines
        that share their x get it once (a 1-D x)."""
        if not self.lines:
            set_attrs(mark, visible=False)
            return
        x, y = self.arrays()
        shared = self.shared_x()
        if shared is not None and shared.size >= 2:
            x = shared
        style = {"colors": self.colours, "opacities": self.opacities}
        if fill:
            style.update(fill_colors=self.colours, fill_opacities=self.fill_opacities)
        if any(self.labels):
            style["labels"] = self.labels
        set_xy(mark, x, y, visible=True, **style)


class PointSet:
    """The points of one Scatter, gathered in drawing order (later points on top), each with
    its colour, relative size (0..1 of the mark's ``default_size``), name and outline style.

    Hollow points are the Scatter's selection, which its ``selected_style`` paints white
    inside; a point with a non-finite coordinate is left out."""

    def __init__(self):
        self.x: list[float] = []
        self.y: list[float] = []
        self.colours: list[str] = []
        self.sizes: list[float] = []
        self.names: list[str] = []
        self.hollow: list[int] = []
        self._arrays = None

    def add(self, x, y, colour: str, size: float, name: str = "", *,
            hollow: bool = False) -> None:
        x, y = float(x), float(y)
        if not (np.isfinite(x) and np.isfinite(y)):
            return
        if hollow:
            self.hollow.append(len(self.x))
        self.x.append(x)
        self.y.append(y)
        self.colours.append(colour)
        self.sizes.append(float(size))
        self.names.append(name)

    def freeze(self) -> None:
        """Turn the lists into the arrays :meth:`send` gives the mark (done once)."""
        self._arrays = dict(
            x=np.asarray(self.x, dtype=float), y=np.asarray(self.y, dtype=float),
            colors=self.colours or [DARK], size=np.asarray(self.sizes, dtype=float),
            names=np.asarray(self.names, dtype=str),
            selected=np.asarray(self.hollow, dtype=np.int32) if self.hollow else None)

    def send(self, mark) -> None:
        """Give ``mark`` these points, styles and names in one message."""
        if self._arrays is None:
            self.freeze()
        a = self._arrays
        set_xy(mark, a["x"], a["y"], colors=a["colors"], size=a["size"], names=a["names"],
               selected=a["selected"])
