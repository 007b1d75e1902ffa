"""The equilibrium each settled lane of a sweep is at, many lanes at once (model.md §7).

:func:`musclelab.equilibria` scans ``g(LM) = load(LM) - FPE(LM) - phi F0M fL(LM)`` on a grid
(:func:`musclelab.statics.intersections`: SCAN_POINTS muscle lengths and the kinks) and labels
the sign changes and the runs of zeros A, B, C, ... in order. A settled lane sits on one of
them; its label is the number of those found below it. :func:`labels` makes the same scan for
many lanes as one array (the lanes of the vectorised kernel: a constant, step or ramp
activation, a held length or a constant load at the run's end) and picks, for each, the grid
cell of a stable or neutral equilibrium that holds its final muscle length (the nearest one
where none does: a lane still creeping towards it). Other lanes ask :func:`musclelab.equilibria`
itself.
"""

from __future__ import annotations

import numpy as np

from ..curves import MAX_EXPONENT
from ..equilibria import equilibria
from ..statics import LABELS, SCAN_POINTS, SCAN_RANGE, ZERO_FORCE
from .lanes import ISOMETRIC, _Lanes, covered

#: Lanes scanned together (the grid of each is SCAN_POINTS + 2 muscle lengths).
CHUNK = 500


def labels(lanes, final_muscle_length, steady, duration: float) -> np.ndarray:
    """The label of the equilibrium each steady lane settles at ("" for the others)."""
    out = np.full(len(lanes), "", dtype=object)
    fast, slow = [], []
    for i in np.flatnonzero(steady):
        (fast if covered(lanes[i]) else slow).append(int(i))
    # a chunk's lanes share a parameter set where they can (and its muscle line), and their
    # grids end together
    sets = {}
    fast.sort(key=lambda i: (_set_index(sets, lanes[i].parameters), final_muscle_length[i]))
    for start in range(0, len(fast), CHUNK):
        part = fast[start:start + CHUNK]
        found = _scan([lanes[i] for i in part], final_muscle_length[part], duration)
        out[part] = found
        slow += [i for i, label in zip(part, found) if label is None]
    for i in slow:
        lane = lanes[i]
        found = [e for e in equilibria(lane.experiment, lane.parameters, time=duration)
                 if e.kind != "unstable"]
        LM = final_muscle_length[i]
        out[i] = min(found, key=lambda e: _distance(e, LM)).label if found else ""
    return out


def _set_index(sets: dict, parameters) -> int:
    """The index of ``parameters`` among the parameter sets met so far (by value)."""
    try:
        return sets.setdefault(parameters, len(sets))
    except TypeError:  # unhashable: a set of its own
        return sets.setdefault(("unhashable", id(parameters)), len(sets))


def _distance(equilibrium, LM: float) -> float:
    if equilibrium.interval is not None:
        low, high = equilibrium.interval
        return 0.0 if low <= LM <= high else min(abs(LM - low), abs(LM - high))
    return abs(equilibrium.muscle_length - LM)


#: The scan reaches this many grid cells above a lane's final muscle length: enough for the
#: cell of the equilibrium it sits at. A lane counted steady (speed below 1e-3 vmax) may still
#: creep towards an equilibrium beyond: :func:`musclelab.equilibria` labels it.
REACH = 3


def _scan(lanes, LM_end, duration):
    """:func:`musclelab.statics.intersections` of each lane's load line at ``duration`` and
    its muscle line, as one array (the grid up to REACH cells above ``LM_end``): the label
    of the stable or neutral equilibrium whose cell holds ``LM_end`` (None where none
    does)."""
    x = _Lanes(lanes)
    row = x.row
    # the load line at the run's end: the held length, or the load (a quick release is
    # released before the end of its run: sweep checks the duration)
    held = x.kind == ISOMETRIC
    n = len(lanes)
    LM_max = row["max_LM0"] / 2.0  # input_limits: 2 LM_max
    lo = SCAN_RANGE[0] * LM_max
    hi = np.minimum(SCAN_RANGE[1] * LM_max, np.where(held, x.L, np.inf) * (1 - 1e-9))
    spacing = (hi - lo) / (SCAN_POINTS - 1)
    top = np.minimum(np.ceil((LM_end - lo) / spacing) + REACH, SCAN_POINTS - 1)
    columns = int(np.max(top)) + 1
    base = lo[:, None] + spacing[:, None] * np.arange(columns)[None, :]
    base[:, -1] = np.where(top == SCAN_POINTS - 1, hi, base[:, -1])  # linspace's last point
    kinks = np.column_stack([row["L0M"], np.where(held, x.L - row["slack"], np.nan)])
    reach = base[np.arange(n), top.astype(np.int64)]
    grid = np.concatenate([base, kinks], axis=1)
    inside = (grid >= lo[:, None]) & (grid <= np.minimum(hi, reach)[:, None])
    grid = np.where(inside, grid, np.nan)
    with np.errstate(all="ignore"):
        # the activation at the run's end (RampActivation.scalar)
        span = np.where(x.te > x.ts, x.te - x.ts, 1.0)
        level = np.where(duration < x.ts, x.phi0, np.where(
            duration >= x.te, x.phi1, x.phi0 + (x.phi1 - x.phi0) * (duration - x.ts) / span))
        if _one_muscle(row, lo, spacing):  # the muscle line on the shared grid, once
            muscle = _muscle({name: value[:1] for name, value in row.items()}, base[:1])
            g = np.concatenate([
                _line(row, held, x.L, x.load, base)
                - (level[:, None] * row["F0M"][:, None] * muscle[1] + muscle[0]),
                _g(row, held, x.L, x.load, level, kinks)], axis=1)
        else:
            g = _g(row, held, x.L, x.load, level, grid)
    order = np.argsort(grid, axis=1)  # NaN (outside the scan) last
    grid = np.take_along_axis(grid, order, axis=1)
    g = np.where(np.isnan(grid), np.nan, np.take_along_axis(g, order, axis=1))
    valid = ~np.isnan(grid)
    zero = valid & (np.abs(g) <= ZERO_FORCE * row["F0M"][:, None])
    positive = valid & (g > 0) & ~zero
    negative = valid & (g < 0) & ~zero
    LM = LM_end[:, None]
    below, upto = (grid < LM).sum(axis=1), (grid <= LM).sum(axis=1)  # NaN: neither
    # rows with a zero on their grid, or LM_end on two grid points at once: the general count
    general = zero.any(axis=1) | (upto - below > 1)
    # the cells where g changes sign, and those where it falls (both ends valid)
    change = (positive[:, :-1] & negative[:, 1:]) | (negative[:, :-1] & positive[:, 1:])
    falls = positive[:, :-1] & negative[:, 1:]
    found, k = _signs_only(change, falls, below, upto)
    if general.any():
        rows = np.flatnonzero(general)
        found[rows], k[rows] = _with_zeros(grid[rows], g[rows], valid[rows], zero[rows],
                                           change[rows], falls[rows], LM_end[rows])
    letters = np.array(list(LABELS), dtype=object)
    out = np.full(n, None, dtype=object)
    fine = found & (k < len(LABELS))
    out[fine] = letters[k[fine]]
    beyond = found & (k >= len(LABELS))
    out[beyond] = [f"E{j + 1}" for j in k[beyond]]
    return out


def _signs_only(change, falls, below, upto):
    """``(found, k)`` for rows without a grid zero: the cell that holds ``LM_end`` is the
    first falling one among the (one or two) cells with ``x_i <= LM_end <= x_i+1``
    (``below``, ``upto``: the grid points under it, and up to it), and its label the number
    of sign changes up to it (:func:`_with_zeros` for the others)."""
    n = falls.shape[0]
    rows = np.arange(n)
    cells = falls.shape[1]
    first = below - 1  # the cell [x_below-1, x_below] holds LM_end if LM_end > x_below-1
    second = below  # [x_below, x_below+1] holds it if LM_end == x_below
    ok1 = (first >= 0) & (first < cells)
    ok1[ok1] = falls[rows[ok1], first[ok1]]
    ok2 = ~ok1 & (upto > below) & (second < cells)
    ok2[ok2] = falls[rows[ok2], second[ok2]]
    found = ok1 | ok2
    cell = np.where(ok1, first, second)
    k = np.full(n, -1)
    if found.any():
        counted = np.cumsum(change, axis=1)
        k[found] = counted[rows[found], cell[found]] - 1
    return found, k


def _with_zeros(grid, g, valid, zero, change, falls, LM_end):
    """``(found, k)`` as :func:`musclelab.statics.intersections` labels the grid's items
    (sign changes and runs of zeros, model.md §7): the stable or neutral item nearest
    ``LM_end``, found where it holds ``LM_end``, and its index."""
    n = grid.shape[0]
    # runs of zeros: where each starts, and whether a single zero is stable
    start = zero & ~np.concatenate([np.zeros((n, 1), bool), zero[:, :-1]], axis=1)
    col = np.arange(grid.shape[1])
    run_start = np.maximum.accumulate(np.where(start, col, -1), axis=1)
    # the items intersections() finds, in order: a sign change in cell i, a run from i
    item = np.concatenate([change, np.zeros((n, 1), bool)], axis=1) | start
    index = np.cumsum(item, axis=1) - 1  # the label of an item starting at a column
    left = np.concatenate([np.zeros((n, 1)), g[:, :-1]], axis=1)
    right = np.concatenate([g[:, 1:], np.zeros((n, 1))], axis=1)
    last_valid = valid.sum(axis=1) - 1
    right = np.where(col[None, :] >= last_valid[:, None], 0.0, right)
    runs_long = _run_lengths(zero, grid)
    single_stable = (left >= 0) & (right <= 0)
    keep_zero = zero & (runs_long | single_stable)
    # distance of each candidate to LM_end: a falling cell [x_i, x_i+1], a kept zero point
    LM = LM_end[:, None]
    low, high = grid[:, :-1], grid[:, 1:]
    d_cell = np.where(falls, np.where((low <= LM) & (LM <= high), 0.0,
                                      np.minimum(np.abs(LM - low), np.abs(LM - high))), np.inf)
    d_zero = np.where(keep_zero, np.abs(LM - grid), np.inf)
    d = np.concatenate([d_cell, np.full((n, 1), np.inf)], axis=1)
    # a zero point inside a long run is as far as the run's nearest point: 0 inside
    d = np.minimum(d, d_zero)
    best = np.argmin(np.where(np.isnan(d), np.inf, d), axis=1)
    rows = np.arange(n)
    found = d[rows, best] == 0.0
    where = np.where(zero[rows, best], run_start[rows, best], best)
    return found, index[rows, where]


def _run_lengths(zero, grid):
    """Per grid point: True where it is in a run of zeros longer than 1e-6 m (an interval of
    rest, :func:`musclelab.statics.intersections`)."""
    n, m = zero.shape
    col = np.arange(m)
    start = zero & ~np.concatenate([np.zeros((n, 1), bool), zero[:, :-1]], axis=1)
    end = zero & ~np.concatenate([zero[:, 1:], np.zeros((n, 1), bool)], axis=1)
    first = np.maximum.accumulate(np.where(start, col, -1), axis=1)
    last = np.minimum.accumulate(np.where(end, col, m)[:, ::-1], axis=1)[:, ::-1]
    rows = np.arange(n)[:, None]
    x_first = grid[rows, np.clip(first, 0, m - 1)]
    x_last = grid[rows, np.clip(last, 0, m - 1)]
    return zero & (last > first) & (x_last - x_first > 1e-6)


#: The constants of the muscle line and the scan's grid: lanes that share them share the
#: muscle line on the grid (a map's lanes share one parameter set).
MUSCLE_CONSTANTS = ("inv_L0M", "L0M", "k_pe", "c2", "mu", "inv_two_var", "F0M")


def _one_muscle(row, lo, spacing) -> bool:
    """True if every lane has the same grid and the same muscle constants."""
    return all(np.all(v == v[0]) for v in (lo, spacing, *(row[k] for k in MUSCLE_CONSTANTS)))


def _g(row, held, L, load, level, LM):
    """``load(LM) - FPE(LM) - phi F0M fL(LM)`` on each lane's grid (rows)."""
    fpe, fl = _muscle(row, LM)
    return _line(row, held, L, load, LM) - (fpe + level[:, None] * row["F0M"][:, None] * fl)


def _line(row, held, L, load, LM):
    """The load line at ``LM``: the tendon's force at the held length, or the load."""
    stretch = L[:, None] - LM - row["slack"][:, None]
    tendon = np.where(stretch > 0.0, row["ft_scale"][:, None] * np.expm1(
        np.minimum(row["ft_rate"][:, None] * np.maximum(stretch, 0.0), MAX_EXPONENT)), 0.0)
    return np.where(held[:, None], tendon, load[:, None])


def _muscle(row, LM):
    """``(FPE(LM), fL(LM))`` on each lane's grid (rows), the curves of model.md §4."""
    col = {name: row[name][:, None] for name in MUSCLE_CONSTANTS}
    lam = LM * col["inv_L0M"]
    s = lam * lam - 1.0
    fpe = np.where(LM > col["L0M"], col["k_pe"] * lam * s
                   * np.exp(np.minimum(col["c2"] * s * s, MAX_EXPONENT)), 0.0)
    d = LM - col["mu"]
    return fpe, np.exp(-d * d * col["inv_two_var"])
