"""``musclelab compare``: the evolution law against the classic Hill models (model.md §9).

One experiment run with the three formulations on the same curves, then the thesis's
comparison (the activation the rigid-tendon model needs to follow the evolution law's run, and
the lag of the evolution law re-run with it) and the energy audit (model.md §10).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import musclelab as ml

from ..errors import CliError
from ..messages import one_line
from ..subcommands import add_run_options, chosen

HELP = "the evolution law against the classic Hill models (model.md §9)"
DESCRIPTION = ("Run one experiment with the three formulations on the same curves: the "
               "evolution law, the classic Hill model with an elastic tendon and with a "
               "tendon rigid in speed (AnyBody's 3-element muscle). Prints their final "
               "states, rise times, lags, peak speeds and work; the activation the "
               "rigid-tendon model needs to follow the evolution law's run, and the lag "
               "of the evolution law re-run with it (the thesis's comparison); and the "
               "energy audit. --out DIR writes the three runs as CSV files.")


def add_arguments(parser) -> None:
    """--duration, --samples and --out DIR."""
    s = add_run_options(parser)
    s.add_argument("--out", metavar="DIR",
                   help="also write each formulation's run as DIR/<name>.csv and the "
                        "rigid-tendon model's required activation as "
                        "DIR/required_activation.csv")


def _ms(value, scale=1e3, fmt="{:.1f}") -> str:
    """``value`` in display units, or "-" where there is none (no "-0.0")."""
    if value is None:
        return "-"
    text = fmt.format(value * scale)
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def _table(c) -> list[str]:
    s = c.summary
    free = "tendon force" if s.response == "tendon_force" else "muscle length"
    lines = [f"Response: the {free} (rise time 10-90 %; lag: how much later the evolution "
             "law reaches half of its change).",
             f"{'formulation':14s} {'LM end':>9s} {'FT end':>9s} {'rise':>8s} {'lag':>8s} "
             f"{'v min':>9s} {'v max':>9s} {'work':>9s}",
             f"{'':14s} {'[mm]':>9s} {'[N]':>9s} {'[ms]':>8s} {'[ms]':>8s} {'[mm/s]':>9s} "
             f"{'[mm/s]':>9s} {'[J]':>9s}"]
    for name in c.results:
        if name in c.refused:
            lines.append(f"{name:14s} not run: {one_line(c.refused[name])}")
            continue
        lines.append(
            f"{name:14s} {_ms(s.final_muscle_length[name]):>9s} "
            f"{_ms(s.final_tendon_force[name], 1, '{:.0f}'):>9s} {_ms(s.rise_time[name]):>8s} "
            f"{_ms(s.lag[name]):>8s} {_ms(s.peak_shortening_speed[name]):>9s} "
            f"{_ms(s.peak_lengthening_speed[name]):>9s} "
            f"{_ms(s.external_work[name], 1, '{:.3g}'):>9s}")
        if not c.results[name].ok:
            lines.append(f"{'':14s} stopped early: {one_line(c.results[name].message)}")
    return lines


def _analyses(evolution, parameters, analysis) -> list[str]:
    lag_words = ("lags by " + _ms(analysis.lag) + " ms" if analysis.lag is not None
                 else "has no lag to measure (its response does not change)")
    lines = ["Rigid-tendon model on the evolution law's histories (model.md §9):",
             f"  {one_line(analysis.message)}",
             f"  the evolution law re-run with its activation {lag_words}"]
    lines += [f"  {name}: {figure}" for name, figure in analysis.figures.items()]
    audit = ml.energy_audit(evolution, parameters)
    lines += ["Energy audit of the evolution law (model.md §10):",
              f"  work in {audit.work_in:.4g} J = stored {audit.stored_change:.4g} J + "
              f"dissipated {audit.dissipated:.4g} J (residual {audit.residual:.2g} J); "
              + ("the second law holds at every sample" if not audit.violated.any()
                 else f"the second law fails at {int(audit.violated.sum())} samples")]
    return lines


def run(args) -> int:
    chosen_ = chosen(args)
    c = chosen_.options.call(ml.compare, chosen_.experiment, chosen_.parameters,
                             duration=args.duration, samples=args.samples)
    lines = [f"{chosen_.title} experiment with {chosen_.parameters.name}: {chosen_.words}; "
             f"{args.duration:g} s, {args.samples} samples.", *_table(c)]
    evolution = c.results["evolution"]
    if evolution.t.size > 1:
        analysis = ml.rigid_tendon_analysis(evolution, chosen_.parameters)
        lines += _analyses(evolution, chosen_.parameters, analysis)
        if args.out is not None:
            _write(c, analysis, args.out)
            lines.append(f"Wrote {', '.join(f'{n}.csv' for n in c.results if n not in c.refused)}"
                         f" and required_activation.csv to {args.out}.")
    print("\n".join(lines))
    return 0


def _write(c, analysis, folder) -> None:
    path = Path(folder)
    try:
        path.mkdir(parents=True, exist_ok=True)
        for name, res in c.results.items():
            if name not in c.refused:
                res.to_csv(path / f"{name}.csv")
        table = np.column_stack([analysis.t, analysis.activation,
                                 analysis.required_activation, analysis.virtual_activation])
        np.savetxt(path / "required_activation.csv", table, delimiter=",", fmt="%.10g",
                   header="t [s],activation [1],required_activation [1],"
                          "virtual_activation [1]", comments="")
    except ValueError as err:  # ml.io.FileAccessError too: the path and what to do
        raise CliError(f"--out: {err}") from None
    except OSError as err:
        raise CliError(f"--out: cannot write to {folder!r}: {err.strerror or err}") from None
