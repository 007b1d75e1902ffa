"""Energy audit of a run (model.md §10; thesis eqs. 2.4–2.8).

The evolution law comes from a dissipation inequality. Its elements store energy in the
parallel element and the tendon, ``Psi = PsiPE(LM) + PsiT(LT)``; the internal power of eq. 2.5,
with the contractile element a friction clutch driven at ``r omega = vmax``, is

    P_int = FPE v + FT vT + FCE (v + vmax) + FD v = FT dL/dt + FCE vmax

(the external power on the unit plus the clutch's drive), and the second law asks
``D = P_int - dPsi/dt >= 0``. With ``dPsi/dt = FPE v + FT vT`` (``dPsi/dLM = FPE``,
``dPsi/dLT = FT``) the dissipation is ``D = FCE (v + vmax) + FD v``.

:func:`energy_audit` evaluates this on a run's samples and integrates the balance: the work in,
``∫ P_int dt``, against the change of the stored energy, computed from the strain-energy
functions at the first and last sample, plus the energy dissipated, ``∫ D dt``. The residual
of that balance is no identity: it closes only if the run's speeds really are the rates of its
lengths (``v = dLM/dt``, ``vT = dLT/dt``) and the forces the derivatives of the energies.
Where the loading changes at an instant (a quick release) each phase is integrated on its own
samples, closed by the states on both sides, and the tendon's jump adds a step: the work of the
load through it and the recoil's loss (model.md §10).
The contractile force of eq. 2.9 is clamped to 0 below ``-vmax``; ``clamp=False`` audits the
run with the unclamped ``k (v + vmax)`` instead, which is where the second law fails.

The audit applies the same power of eq. 2.5 to any formulation's run with its own forces and
speeds: the classic Hill models have no damper (``FD = 0``), and the rigid-tendon model assumes
``vT = 0`` while its tendon length changes, which shows in the residual.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import partial

import numpy as np

from .curves import curves_for
from .response import integral
from .result import run_parameters

#: Dissipation above ``-VIOLATION_TOLERANCE F0M vmax`` counts as non-negative (rounding of the
#: forces and speeds, about 1e-16 of them, and of their sums).
VIOLATION_TOLERANCE = 1e-9


@dataclass(frozen=True)
class EnergyAudit:
    """The energy flows of a run on its samples ``t`` [s] (model.md §10).

    Arrays: ``stored_energy`` Psi [J]; ``input_power`` P_int [W] (eq. 2.5);
    ``external_power`` FT dL/dt [W] and ``motor_power`` FCE vmax [W], its two parts;
    ``stored_power`` dPsi/dt = FPE v + FT vT [W]; ``dissipation`` P_int - dPsi/dt [W];
    ``violated``: a bool array, True where the dissipation is negative (the second law
    broken).
    Integrated balance [J]: ``work_in`` = ∫ P_int dt, ``stored_change`` = Psi(end) - Psi(0),
    ``dissipated`` = ∫ D dt and ``residual`` = work_in - stored_change - dissipated (small
    for a consistent run; :attr:`relative_residual` relates it to the largest of the three).
    ``clamped``: whether the contractile force is eq. 2.9's, clamped at -vmax.
    ``phase_changes``: per instant where the run's loading changes (a quick release), the step
    of the balance there: (time [s], work on the unit, stored change, dissipated [J]), included
    in the totals (model.md §10).

    Parameters
    ----------
    t : numpy.ndarray
        The run's sample times [s].
    stored_energy : numpy.ndarray
        Psi [J].
    input_power, external_power, motor_power, stored_power, dissipation : numpy.ndarray
        P_int, FT dL/dt, FCE vmax, dPsi/dt and D = P_int - dPsi/dt [W].
    violated : numpy.ndarray
        Bool, True where D < 0.
    work_in, stored_change, dissipated, residual : float
        The integrated balance [J].
    clamped : bool, optional
        Whether FCE is clamped at -vmax (eq. 2.9).
    phase_changes : tuple, optional
        (time, work, stored change, dissipated) at each phase change [s, J, J, J].
    """

    t: np.ndarray
    stored_energy: np.ndarray
    input_power: np.ndarray
    external_power: np.ndarray
    motor_power: np.ndarray
    stored_power: np.ndarray
    dissipation: np.ndarray
    violated: np.ndarray
    work_in: float
    stored_change: float
    dissipated: float
    residual: float
    clamped: bool = True
    phase_changes: tuple = ()

    @property
    def relative_residual(self) -> float:
        """``|residual|`` over the largest of ``|work_in|``, ``|stored_change|``,
        ``|dissipated|`` (0 if all vanish)."""
        scale = max(abs(self.work_in), abs(self.stored_change), abs(self.dissipated))
        return abs(self.residual) / scale if scale > 0 else 0.0


def energy_audit(result, parameters=None, *, clamp: bool = True) -> EnergyAudit:
    """The energy audit of ``result`` (see the module docstring).

    Parameters
    ----------
    result : Result
        A run of any formulation.
    parameters : MuscleParameters, optional
        The run's parameter set (default: ``result.parameters``; another set is refused).
    clamp : bool, optional
        True (default): the contractile force of eq. 2.9, clamped at ``-vmax``. False
        (evolution-law runs only): ``FCE = k (v + vmax)`` for every speed, the damper force
        the remainder ``FT - FCE - FPE``: the comparison that shows what the clamp is for.

    Returns
    -------
    EnergyAudit
        The flows on the run's samples and the integrated balance. Its ``residual`` is no
        identity, but on a consistent run it is the error of the trapezoidal rule on the
        samples (plus the integrator's, far smaller): it shrinks with the square of the sample
        spacing, and a fast transient sampled coarsely leaves a residual of some tenths of a
        percent (0.4 % with 287 samples over 2.8 s); sample more finely for a tighter balance.

    Examples
    --------
    >>> import musclelab as ml
    >>> res = ml.simulate(ml.Isometric(0.423, 0.048, 1.0), ml.soleus())
    >>> a = ml.energy_audit(res)
    >>> bool(a.violated.any()), a.relative_residual < 1e-3
    (False, True)
    """
    p = run_parameters(result, parameters, what="the energy audit")
    if not isinstance(clamp, bool):
        raise ValueError(f"clamp must be True or False, got {clamp!r}")
    c = curves_for(p)
    vmax = p.max_contraction_speed
    if not clamp and result.model != "evolution":
        raise ValueError("clamp=False recomputes the evolution law's contractile force "
                         f"(eq. 2.9); this run is of the {result.model!r} formulation")
    flows = _flows(result, p, c, clamp)
    power, stored_power, stored = flows["power"], flows["stored_power"], flows["stored"]
    dissipation = power - stored_power
    violated = dissipation < -VIOLATION_TOLERANCE * p.max_isometric_force * vmax
    t = result.t
    # each phase of the loading integrated on its own samples, closed by its states at the
    # phase changes (a quick release: the power jumps there, and the tendon's recoil is no
    # integral but a step of its own, _jump)
    changes = [change for change in result.phase_changes if t.size and change.time <= t[-1]]
    times = [-np.inf, *(change.time for change in changes), np.inf]
    work_in = dissipated = 0.0
    for k in range(len(changes) + 1):
        # the phase's own states at its ends: just after the change before it, just before
        # the change after it
        lead = [(times[k], _flows(changes[k - 1].after, p, c, clamp))] if k else []
        tail = [(times[k + 1], _flows(changes[k].before, p, c, clamp))] \
            if k < len(changes) else []
        if not lead and not tail:
            work_in += integral(power, t)
            dissipated += integral(dissipation, t)
            continue
        inside = (t > times[k]) & (t < times[k + 1])
        seg_t = np.concatenate([[w for w, _ in lead], t[inside], [w for w, _ in tail]])
        seg_power = np.concatenate([[f["power"] for _, f in lead], power[inside],
                                    [f["power"] for _, f in tail]])
        seg_dissipation = np.concatenate(
            [[f["power"] - f["stored_power"] for _, f in lead], dissipation[inside],
             [f["power"] - f["stored_power"] for _, f in tail]])
        work_in += integral(seg_power, seg_t)
        dissipated += integral(seg_dissipation, seg_t)
    steps = []
    for change in changes:
        work, stored_jump = _jump(change, c)
        work_in += work
        dissipated += work - stored_jump
        steps.append((change.time, work, stored_jump, work - stored_jump))
    stored_change = float(stored[-1] - stored[0]) if t.size else 0.0
    return EnergyAudit(
        t=t, stored_energy=stored, input_power=power, external_power=flows["external"],
        motor_power=flows["motor"], stored_power=stored_power, dissipation=dissipation,
        violated=violated, work_in=work_in, stored_change=stored_change,
        dissipated=dissipated, residual=work_in - stored_change - dissipated, clamped=clamp,
        phase_changes=tuple(steps))


def _flows(state, p, c, clamp: bool) -> dict:
    """Eq. 2.5's powers and the stored energy at the samples of ``state`` (a Result, or a
    mapping of its columns at one instant)."""
    get = state.__getitem__ if isinstance(state, Mapping) else partial(getattr, state)
    LM, LT = np.asarray(get("muscle_length")), np.asarray(get("tendon_length"))
    FT, FPE = np.asarray(get("tendon_force")), np.asarray(get("parallel_force"))
    v, vT = np.asarray(get("contraction_speed")), np.asarray(get("tendon_speed"))
    vmax = p.max_contraction_speed
    FCE = np.asarray(get("contractile_force"))
    if not clamp:
        k = p.damping_constant * c.force_length(LM) * np.asarray(get("activation"))
        FCE = k * (v + vmax)
    FD = FT - FCE - FPE
    return {
        "stored": c.parallel.energy(LM) + c.tendon.energy(LT),
        "external": FT * (v + vT),
        "motor": FCE * vmax,
        # eq. 2.5 term by term (FPE v + FT vT + FCE (v + vmax) + FD v): external + motor
        "power": FPE * v + FT * vT + FCE * (v + vmax) + FD * v,
        "stored_power": FPE * v + FT * vT,
    }


def _jump(change, c) -> tuple[float, float]:
    """The work on the unit and the change of its stored energy [J] at a phase change, where
    the massless tendon jumps from its length before to its length after (the muscle's is
    continuous). Released to a load F, the unit's length changes under F: work F (L+ - L-), and
    the tendon's energy beyond it is dissipated (Hill's quick release: the recoil's lost
    energy, never negative, as FT lies between the two forces along the way). A prescribed
    length that jumps stretches the tendon along its own curve: work = the stored change."""
    before, after = change.before, change.after
    stored = float(c.tendon.energy(after["tendon_length"]) - c.tendon.energy(
        before["tendon_length"]))
    if change.controls == "force":
        work = after["tendon_force"] * (after["total_length"] - before["total_length"])
    else:
        work = stored
    return work, stored

