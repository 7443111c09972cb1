"""Optimisation studies with optuna: study files, objectives, constraints, outputs.

The surface is small and hands you optuna's own objects::

    from bevelmod.optimise import load_study_file, run_study
    spec = load_study_file("studies/min-dte-peak.toml")
    study = run_study(spec, trials=20)          # an optuna.Study
    study.trials_dataframe()                    # engineering results are user attributes

:func:`evaluate` is one design through the pipeline; :func:`create_study` opens (or
resumes) the optuna study of a spec without running it; :func:`flatten_ste` and
:func:`warm_start_params` are the convex design step (:mod:`bevelmod.optimise.convex`),
:func:`static_start_params` the static design step (:mod:`bevelmod.optimise.static_start`).
"""

from .convex import flatten_ste, warm_start_params
from .objectives import Objective, objective_registry, reset_objectives
from .outputs import trials_frame, write_outputs
from .pipeline import evaluate
from .run import create_study, run_study
from .spec import StudySpec, load_study_file
from .static_start import static_start_params

__all__ = [
    "Objective",
    "StudySpec",
    "create_study",
    "evaluate",
    "flatten_ste",
    "load_study_file",
    "objective_registry",
    "reset_objectives",
    "run_study",
    "static_start_params",
    "trials_frame",
    "warm_start_params",
    "write_outputs",
]
