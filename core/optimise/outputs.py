"""The study's output folder, written atomically (:mod:`bevelmod._io`).

``study.json``
    the resolved study: name, storage URL, free parameters, objectives, constraints.
``trials.csv``, ``trials.parquet``
    one row per trial (:func:`trials_frame`), the same columns in every study but the
    parameters: ``trial``, ``state``, ``feasible``, ``datetime_start``, ``datetime_complete``,
    ``duration``, ``duration_s``, the study's parameters with optuna's prefix
    (``params_tpm.amount_um``), every metric the pipeline or a registered objective can
    record (``dte_peak_um`` ...; NaN where the trial did not compute it),
    ``violation_<metric>`` and ``coarse_<objective>`` likewise, ``worker``, ``fail_reason``,
    ``warm_start``.
``best.json``
    ``{"study", "objectives", "best": DESIGN (or a list: the Pareto set), "baseline": DESIGN,
    "warm_start": DESIGN or null, "warm_starts": [DESIGN, ...], "compare": [DESIGN, ...]}`` (the
    first warm-start trial; every warm-start trial with its ``step``; the ``[[compare]]``
    designs, each with its ``note``); a DESIGN holds ``label``, ``trial``, ``params``, ``modifications``, ``metrics``,
    ``feasible`` and the names of its ``sweep``/``modes``/``mesh`` tables.
``sweeps/<label>.csv``, ``modes/<label>.csv``, ``mesh/<label>.csv``, ``peaks/<label>.csv``, ``campbell/<label>.csv``
    the baseline's and each best design's DTE sweep (``SweepResult.to_frame()``), modes
    (``ModalResult.to_frame()``, at the operating speeds or at rest), loaded mesh over one
    period, labelled DTE peaks (``SweepResult.peaks_frame()``) and Campbell diagram
    (``CampbellResult.to_frame()``, 13 speeds from rest to the top of the band).
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import optuna
import pandas as pd
from optuna.trial import TrialState

from .._io import read_input, write_json, write_table
from ..errors import InputError
from .objectives import objective_registry
from .spec import StudySpec

__all__ = ["DESIGN_TABLES", "MAX_SWEPT_DESIGNS", "OUTPUT_FILES", "best_trials", "design_record", "metric_columns",
           "read_best", "study_summary", "trials_frame", "write_design_frames", "write_outputs"]

#: a Pareto set larger than this has sweeps written for its first designs only
MAX_SWEPT_DESIGNS = 10
#: the tables written per design: DESIGN key -> folder ``sweeps``, ``modes``, ``mesh``, ``peaks``, ``campbell``
DESIGN_TABLES = ("sweep", "modes", "mesh", "peaks", "campbell")


#: the files a study writes into its output folder (checked before any trial runs)
OUTPUT_FILES = ("study.json", "study.db", "trials.csv", "trials.parquet", "best.json", "dashboard.html")


def study_summary(spec: StudySpec, url: str) -> dict:
    """The resolved study, as ``study.json`` holds it."""
    registry = objective_registry()
    return {
        "study": spec.name,
        "description": spec.description,
        "source": str(spec.source),
        "system": str(spec.system_file),
        "gear": str(spec.gear_file) if spec.gear_file else None,
        "storage": url,
        "sampler": spec.search.sampler,
        "seed": spec.search.seed,
        "trials": spec.search.trials,
        "warm_start": list(spec.search.warm_start),
        "static_trials": spec.search.static_trials,
        "objectives": [{"name": o.name, "direction": o.direction, "unit": registry.get(o.name).unit,
                        "aggregate": o.aggregate} for o in spec.objectives],
        "params": [{"name": p.name, "law": spec.modifications[p.modification].law,
                    "member": spec.modifications[p.modification].member, "param": p.key,
                    "low": p.low, "high": p.high, "step": p.step, "log": p.log} for p in spec.free],
        "constraints": [{"metric": b.metric, "min": b.low, "max": b.high, "aggregate": b.aggregate}
                        for b in spec.constraints],
        "scenarios": spec.scenarios.definition() if spec.scenarios is not None else None,
        "conditions": {
            "speed_range_rpm": list(spec.conditions.speed_range_rpm),
            "speeds": spec.conditions.speeds,
            "coarse_speeds": spec.conditions.coarse_speeds,
            "torques_Nm": list(spec.conditions.torques) if spec.conditions.torques else None,
            "operating_speeds_rpm": list(spec.conditions.operating_speeds_rpm),
            "mesh_orders": list(spec.conditions.mesh_orders),
            "energy_fraction_min": spec.conditions.energy_fraction_min,
        },
    }


#: trial columns of every trials table, before the parameters
TRIAL_COLUMNS = ("trial", "state", "feasible", "datetime_start", "datetime_complete", "duration", "duration_s")
#: text columns of every trials table, after the metrics (NA where a trial has none)
TEXT_COLUMNS = ("worker", "fail_reason", "warm_start")
#: the ``state`` categories: optuna's trial states
STATES = tuple(s.name for s in TrialState)


def metric_columns() -> list[str]:
    """Every metric column of a trials table: the pipeline's metrics, then each registered
    objective that is not one of them (plugins' objectives)."""
    from .pipeline import METRICS

    return list(dict.fromkeys((*METRICS, *objective_registry().objectives)))


def trials_frame(study: optuna.Study, spec: StudySpec | None = None) -> pd.DataFrame:
    """One row per trial, in optuna's conventions, with the same columns in every study.

    Like :meth:`optuna.Study.trials_dataframe`: ``params_<name>`` for each parameter (the
    study's free parameters, ``spec.free``, else those the trials have), ``datetime_start``
    and ``datetime_complete`` as datetimes and ``duration`` as a timedelta (``duration_s``
    the same in seconds), ``state`` categorical over optuna's states. Then every metric of
    :func:`metric_columns` (NaN where the trial did not compute it; integer metrics as
    nullable integers), ``violation_<metric>`` for each of them (NaN unless the study
    constrains that metric), ``coarse_<objective>`` for each sweep objective (NaN unless the
    trial was first swept coarsely), and ``worker``, ``fail_reason``, ``warm_start`` (NA when
    absent). ``feasible`` is true or false for COMPLETE trials (every constraint holds), NA
    for the rest: a pruned, failed or running trial had no constraint evaluated.
    """
    from .pipeline import INTEGER_METRICS

    trials = study.get_trials(deepcopy=False)
    registry = objective_registry()
    metrics = metric_columns()
    coarse = [f"coarse_{o.name}" for o in registry.objectives.values() if o.needs == "sweep"]
    names = ([p.name for p in spec.free] if spec is not None
             else list(dict.fromkeys(k for t in trials for k in t.params)))
    known = set(metrics) | set(TEXT_COLUMNS) | {"feasible"} | {f"violation_{m}" for m in metrics} | set(coarse)
    extra = sorted({k for t in trials for k in t.user_attrs if k not in known
                    and not isinstance(t.user_attrs[k], dict | list)})
    rows = []
    for t in trials:
        attrs = t.user_attrs
        complete = t.state == TrialState.COMPLETE
        row = {"trial": t.number, "state": t.state.name,
               "feasible": bool(attrs.get("feasible", True)) if complete else pd.NA,
               "datetime_start": t.datetime_start, "datetime_complete": t.datetime_complete}
        row.update({f"params_{n}": t.params.get(n, math.nan) for n in names})
        for key in (*metrics, *(f"violation_{m}" for m in metrics), *coarse, *extra):
            value = attrs.get(key)
            row[key] = value if isinstance(value, int | float) and not isinstance(value, bool) else math.nan
        row.update({k: attrs[k] if isinstance(attrs.get(k), str) and attrs[k] else pd.NA for k in TEXT_COLUMNS})
        rows.append(row)
    columns = [*TRIAL_COLUMNS[:5], *(f"params_{n}" for n in names), *metrics,
               *(f"violation_{m}" for m in metrics), *coarse, *extra, *TEXT_COLUMNS]
    frame = pd.DataFrame(rows, columns=[c for c in columns if c not in ("duration", "duration_s")])
    frame["trial"] = frame["trial"].astype("int64")
    frame["state"] = pd.Categorical(frame["state"], categories=STATES)
    frame["feasible"] = frame["feasible"].astype("boolean")
    for col in ("datetime_start", "datetime_complete"):
        frame[col] = pd.to_datetime(frame[col])
    duration = frame["datetime_complete"] - frame["datetime_start"]
    frame.insert(5, "duration", duration)
    frame.insert(6, "duration_s", duration.dt.total_seconds())
    for col in columns[5:]:
        if col in TEXT_COLUMNS:
            frame[col] = frame[col].astype("string")
        elif col in INTEGER_METRICS:
            frame[col] = pd.array([None if math.isnan(v) else int(v) for v in frame[col]], dtype="Int64")
        else:
            frame[col] = frame[col].astype("float64")
    return frame


def best_trials(study: optuna.Study, spec: StudySpec) -> list[optuna.trial.FrozenTrial]:
    """The best feasible trial (one objective) or the feasible Pareto set (several)."""
    if spec.multi_objective:
        return sorted(study.best_trials, key=lambda t: t.values)
    try:
        return [study.best_trial]
    except ValueError:  # nothing complete, or nothing feasible
        return []


def design_record(label: str, trial, params: dict, modifications, metrics: dict, feasible: bool) -> dict:
    """One DESIGN of ``best.json``."""
    return {
        "label": label,
        "trial": trial,
        "params": {k: _num(v) for k, v in params.items()},
        "modifications": [{"law": m.law, "member": m.member, "params": {k: _num(v) for k, v in m.params.items()}}
                          for m in modifications],
        "metrics": {k: _num(v) for k, v in metrics.items()},
        "feasible": bool(feasible),
        **{kind: None for kind in DESIGN_TABLES},
    }


def _num(v):
    if isinstance(v, bool | str) or v is None:
        return v
    if isinstance(v, int | np.integer):
        return int(v)
    v = float(v)
    return v if math.isfinite(v) else None


def _trial_metrics(trial, spec: StudySpec) -> dict:
    skip = {"worker", "fail_reason", "feasible", "warm_start"}
    return {k: v for k, v in trial.user_attrs.items()
            if k not in skip and not k.startswith(("violation_", "coarse_")) and isinstance(v, int | float)
            and not isinstance(v, bool)}


def write_outputs(study: optuna.Study, spec: StudySpec, folder: str | Path, *, sweeps: bool = True,
                  quiet: bool = True) -> dict:
    """Write the tables, ``best.json`` and (``sweeps=True``) the designs' sweeps; return best.json."""
    folder = Path(folder)
    frame = trials_frame(study, spec)
    write_table(folder / "trials.csv", frame)
    write_table(folder / "trials.parquet", frame)
    from .robust import write_scenario_tables
    write_scenario_tables(study, folder)
    baseline_attr = study.user_attrs.get("baseline", {"metrics": {}})
    metrics = baseline_attr.get("metrics", {})
    from .compare import is_feasible
    known = replace(spec, constraints=tuple(b for b in spec.constraints if b.metric in metrics))
    baseline = design_record("baseline", None, {}, (), metrics, "error" not in baseline_attr
                             and is_feasible(known, metrics))
    if "error" in baseline_attr:  # it did not converge: no value (docs/columns.md, best.json error)
        baseline["error"] = baseline_attr["error"]
    best = [_trial_record(t, spec) for t in best_trials(study, spec)]
    warm = warm_start_trials(study)
    compare = [{**design_record(e["label"], None, e["params"], spec.modifications_for(e["params"]), e["metrics"],
                                e["feasible"]), "note": e.get("note", ""), **({"error": e["error"]} if "error" in e else {})}
               for e in study.user_attrs.get("compare") or ()]
    if sweeps and spec.needs() != "none":
        if "error" not in baseline:
            _write_design_tables(spec, folder, baseline, ())
        for record in best[:MAX_SWEPT_DESIGNS]:
            _write_design_tables(spec, folder, record, spec.modifications_for(record["params"]))
    counts = {s.name: 0 for s in TrialState}
    for t in study.get_trials(deepcopy=False):
        counts[t.state.name] += 1
    registry = objective_registry()
    document = {
        "study": spec.name,
        "objectives": [{"name": o.name, "direction": o.direction, "unit": registry.get(o.name).unit}
                       for o in spec.objectives],
        "trials": {k.lower(): v for k, v in counts.items() if v},
        "best": best if spec.multi_objective else (best[0] if best else None),
        "baseline": baseline,
        "warm_start": _trial_record(warm[0], spec, "warm-start") if warm else None,
        "warm_starts": [{**_trial_record(t, spec, "warm-start"), "step": t.user_attrs["warm_start"]} for t in warm],
        "compare": compare,
    }
    if spec.scenarios is not None:
        stored = study.user_attrs.get("scenario_set", {}).get("scenarios", [])
        document["scenarios"] = {
            "count": sum(1 for r in stored if r["counted"]), "loads": len(spec.scenarios.loads),
            "samples": spec.scenarios.samples,
            "aggregates": {**{b.metric: b.aggregate for b in spec.constraints},
                           **{o.name: o.aggregate for o in spec.objectives}}}
    if not best:
        document["why_no_best"] = ("no complete trial satisfies every constraint" if counts["COMPLETE"]
                                   else "no trial has completed yet")
    write_json(folder / "best.json", document)
    return document


def _trial_record(t, spec: StudySpec, label: str | None = None) -> dict:
    """The DESIGN of trial ``t`` (label ``trial-N`` unless given)."""
    params = {p.name: t.params[p.name] for p in spec.free if p.name in t.params}
    complete = t.state == TrialState.COMPLETE
    return design_record(label or f"trial-{t.number}", t.number, params, spec.modifications_for(params),
                         _trial_metrics(t, spec), complete and t.user_attrs.get("feasible", True))


def warm_start_trials(study: optuna.Study) -> list:
    """The trials the design steps of ``[search] warm_start`` enqueued (``warm_start`` user
    attribute: the step), in trial order."""
    return [t for t in study.get_trials(deepcopy=False) if t.user_attrs.get("warm_start")]


def warm_start_designs(best: dict) -> list[dict]:
    """best.json's warm-start DESIGNs, each with its ``step`` (``warm_starts``; a best.json
    written before it: its ``warm_start``)."""
    if best.get("warm_starts") is not None:
        return list(best["warm_starts"])
    return [{**best["warm_start"], "step": "convex"}] if best.get("warm_start") else []


def warm_start_label(design: dict) -> str:
    """``warm-start <step> (trial N)``: a warm start's name in ``study show`` and the dashboard."""
    return f"warm-start {design.get('step', 'convex')} (trial {design['trial']})"


def _write_design_tables(spec: StudySpec, folder: Path, record: dict, modifications) -> None:
    from .pipeline import evaluate_design
    if spec.scenarios is not None:  # a robust study's tables: at its nominal scenario
        from .scenarios import nominal_scenario, scenario_input
        spec = scenario_input(spec, nominal_scenario(spec.scenarios), None)[0]
    result = evaluate_design(spec, modifications, fidelity="fine", keep_frames=True)
    write_design_frames(folder, record, result.frames)


def write_design_frames(folder: Path, record: dict, frames: dict) -> None:
    """Write a design's tidy ``frames`` (:data:`DESIGN_TABLES` kinds) to ``<kind>/<label>.csv``
    (``sweeps/`` for the sweep) and put each path, relative to ``folder``, in ``record``."""
    for kind in DESIGN_TABLES:
        frame = frames.get(kind)
        if frame is None:
            continue
        sub = folder / ("sweeps" if kind == "sweep" else kind)
        sub.mkdir(exist_ok=True)
        path = sub / f"{record['label']}.csv"
        write_table(path, frame)
        record[kind] = str(path.relative_to(folder))


def read_best(folder: str | Path) -> dict:
    """``best.json`` of a study output folder, or :class:`InputError`."""
    path = Path(folder) / "best.json"
    if not Path(folder).is_dir():
        raise InputError("DIR", str(folder), "is not a folder")
    if not path.exists():
        raise InputError("DIR", str(folder), "holds no best.json (run `bevelmod study run` first)")
    try:
        document = json.loads(read_input(path, "best.json").decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError("best.json", str(path), f"is not readable JSON ({exc})") from None
    check_best_shape(document, str(path))
    return document


#: keys of best.json and the JSON types each may hold (docs/study-files.md)
BEST_KEYS = {"study": (str,), "objectives": (list,), "trials": (dict,), "best": (dict, list, type(None)),
             "baseline": (dict, type(None))}


def check_best_shape(document, source: str) -> None:
    """:class:`InputError` unless ``document`` has the shape :func:`write_outputs` writes."""
    if not isinstance(document, dict):
        raise InputError("best.json", type(document).__name__, "must be a JSON object as `bevelmod study run` "
                         "writes it", source)
    for key, types in BEST_KEYS.items():
        if key not in document:
            raise InputError(f"best.json {key}", "(missing)", "is required (written by `bevelmod study run`)",
                             source)
        if not isinstance(document[key], types):
            raise InputError(f"best.json {key}", document[key], "must be a JSON " + " or ".join(
                {dict: "object", list: "array", str: "string", type(None): "null"}[t] for t in types), source)
    for o in document["objectives"]:
        if not isinstance(o, dict) or not all(isinstance(o.get(k), str) for k in ("name", "direction")):
            raise InputError("best.json objectives", o, "must be objects with 'name' and 'direction' strings",
                             source)
    for state, count in document["trials"].items():
        if isinstance(count, bool) or not isinstance(count, int):
            raise InputError(f"best.json trials.{state}", count, "must be an integer count", source)
    designs = document["best"] if isinstance(document["best"], list) else [document["best"]]
    compare = document.get("compare", [])
    warm = document.get("warm_starts", [])
    if not isinstance(compare, list) or not isinstance(warm, list) \
            or not isinstance(document.get("warm_start"), dict | type(None)):
        raise InputError("best.json compare", compare, "must be a JSON array of designs (and warm_starts an "
                         "array, warm_start an object or null)", source)
    named = [("best.json baseline", document["baseline"]), ("best.json warm_start", document.get("warm_start"))] \
        + [(f"best.json warm_starts[{i}]", d) for i, d in enumerate(warm)] \
        + [(f"best.json best[{i}]", d) for i, d in enumerate(designs)] \
        + [(f"best.json compare[{i}]", d) for i, d in enumerate(compare)]
    for field, design in named:
        if design is None:
            continue
        if not isinstance(design, dict) or not isinstance(design.get("label"), str) \
                or not isinstance(design.get("metrics"), dict) or not isinstance(design.get("params"), dict):
            raise InputError(field, design, "must be an object with a 'label' string and 'params' and 'metrics' "
                             "objects", source)
