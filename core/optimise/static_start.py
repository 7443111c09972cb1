"""The static design step: the lowest loaded STE under the study's constraints that need no sweep.

What it solves
--------------
The study's own problem with its dynamics replaced by the classic static proxy: minimise
the loaded static transmission error peak-to-peak ``ste_pp_um`` — over the study's
scenarios with the aggregate of its first objective (a robust study: the load-weighted mean
over the load spectrum and the mounting errors), else over its torques (the largest) —
subject to every constraint of the study that needs no DTE sweep — those the loaded contact
decides (the ``mesh`` stage: pattern centre and width, edge load, peak contact pressure,
K_Hβ, loaded contact ratio, relief, stiffness) and those of the meshed rotor's modes (the
``modal`` stage: the resonance margin) —, over the study's own free parameters and bounds.
Constraints on the dynamics (a sweep metric) are not part of it.

Each evaluation is the loaded contact of every scenario, with the rotor's static deflection
where the scenarios ask for it, and the modes when a constraint reads them
(:func:`bevelmod.optimise.pipeline.evaluate_design` at the ``mesh`` or ``modal`` stage: no
sweep), about 1/20 of a robust trial. The search is a seeded multivariate TPE of ``[search]
static_trials`` evaluations in memory (its first third random); its best feasible design is
enqueued as a trial of the study (``[search] warm_start = "static"``), where the DTE decides.

Why this proxy: a flat loaded STE is the classic low-noise design rule (D. B. Welbourn,
"Fundamental knowledge of gear noise — a survey", IMechE Conf. Noise and Vibration of
Engines and Transmissions, Cranfield 1979; J. D. Smith, *Gear Noise and Vibration*, 2nd ed.,
Marcel Dekker 2003), and unlike the
convex step (:mod:`.convex`, one torque, aligned, a frozen pattern) it sees the load
spectrum, the misalignment and the crown's effect on the pattern, so its design is feasible
under the study's pattern (and resonance) constraints. It is a start, not the answer: the
DTE also depends on the rotor's modes, which the trials then weigh.
"""

from __future__ import annotations

import warnings
from dataclasses import replace

import optuna

from ..errors import BevelmodError
from .spec import ObjectiveChoice, StudySpec

__all__ = ["PROXY", "WarmStartWarning", "proxy_spec", "static_constraints", "static_start_params"]

#: the proxy objective: loaded STE peak-to-peak [µm]
PROXY = "ste_pp_um"


class WarmStartWarning(UserWarning):
    """A design step of ``[search] warm_start`` found no design to enqueue."""


def static_constraints(spec: StudySpec) -> tuple:
    """The study's constraints that need no DTE sweep (``none``, ``mesh`` and ``modal`` stages)."""
    from .objectives import objective_registry
    registry = objective_registry()
    return tuple(b for b in spec.constraints if registry.get(b.metric).needs != "sweep")


def proxy_spec(spec: StudySpec) -> StudySpec:
    """The study with the proxy objective and its constraints that need no sweep (module docstring)."""
    aggregate = spec.objectives[0].aggregate
    proxy = ObjectiveChoice(PROXY, "minimize", "mean" if aggregate == "min" else aggregate)
    return replace(spec, objectives=(proxy,),
                   constraints=static_constraints(spec), compare=(), cases=(),
                   search=replace(spec.search, sampler="tpe", warm_start=(), pruning="none",
                                  startup_trials=max(1, spec.search.static_trials // 3)))


def static_start_params(spec: StudySpec, scenarios=None) -> dict:
    """The best feasible design of the static step (module docstring), or ``{}`` (with a
    :class:`WarmStartWarning`) when none of its evaluations is feasible. ``scenarios``: the
    study's scenario set (a robust study)."""
    from .run import TrialObjective
    from .samplers import make_sampler
    proxy = proxy_spec(spec)
    objective = TrialObjective(proxy, scenarios)
    verbosity = optuna.logging.get_verbosity()
    optuna.logging.set_verbosity(optuna.logging.ERROR)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            study = optuna.create_study(direction="minimize", sampler=make_sampler(proxy, spec.search.seed))
            study.optimize(objective, n_trials=spec.search.static_trials, catch=(BevelmodError,))
    finally:
        optuna.logging.set_verbosity(verbosity)
    feasible = [t for t in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
                if t.user_attrs.get("feasible")]
    if not feasible:
        names = ", ".join(b.metric for b in proxy.constraints)
        warnings.warn(f"the static warm start found no design meeting the constraints ({names}) in its "
                      f"{spec.search.static_trials} evaluations: nothing enqueued for it (raise [search] "
                      "static_trials, or check the bounds)", WarmStartWarning, stacklevel=2)
        return {}
    return dict(min(feasible, key=lambda t: t.value).params)
