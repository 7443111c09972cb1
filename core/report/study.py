"""The dashboard of a study output folder (``bevelmod study report DIR``).

Reads what ``bevelmod study run`` wrote (layout in docs/study-files.md):

* ``study.json`` -- the resolved study: name, storage URL, objectives with directions,
  the study file it came from;
* ``best.json`` -- the baseline and the best design(s), each with its metrics, parameters,
  modification set and the paths of its sweep / modes tables;
* ``trials.csv`` (or ``trials.parquet``) -- one row per trial (a study without search,
  ``[[cases]]``, has none: its ``reference.csv`` is shown as a table instead);
* the optuna storage (``study.db`` by default) -- for optuna's own analysis: parameter
  importances (:func:`optuna.importance.get_param_importances`) and the Pareto front
  (``study.best_trials``).

The mesh-level figures (stiffness, STE, contact pattern, flank shapes) are recomputed for
the baseline and the best design from the study file and each design's modification set
(one loaded tooth contact each: seconds), so they do not depend on what the study saved.
"""

from __future__ import annotations

import json
import math
import warnings
from dataclasses import replace
from pathlib import Path

import pandas as pd

from ..errors import BevelmodError, InputError
from ..modifications import ModificationSpec
from .build import MAX_FIGURE_DESIGNS, DesignResult, RobustParts, StudyResult, build_dashboard
from .design import campbell_frame, campbell_frame_from_modes, label_peaks, mesh_parts, peaks_from_tables, worst_torque

__all__ = ["read_study_folder", "study_dashboard"]


def _read_json(path: Path, required: bool) -> dict | None:
    if not path.exists():
        if required:
            raise InputError("DIR", str(path.parent), f"is not a study output folder: {path.name} is missing "
                             "(run `bevelmod study run STUDYFILE` first)")
        return None
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError("file", str(path), f"is not readable JSON ({exc})") from None


def _read_table(path: Path) -> pd.DataFrame | None:
    if not path.exists():
        return None
    try:
        return pd.read_parquet(path) if path.suffix == ".parquet" else pd.read_csv(path)
    except Exception as exc:  # a truncated or foreign file: say which one
        raise InputError("file", str(path), f"is not a readable table ({type(exc).__name__}: {exc})") from None


def _design_list(best: dict) -> list[dict]:
    designs = [best["baseline"]] if best.get("baseline") else []
    chosen = best.get("best") or []
    designs += chosen if isinstance(chosen, list) else [chosen]
    return designs


def _label(design: dict, index: int) -> str:
    if design.get("label"):
        return str(design["label"])
    return "baseline" if design.get("trial") is None else f"trial {design['trial']}"


def _modifications(design: dict) -> tuple[ModificationSpec, ...]:
    return tuple(ModificationSpec(m["law"], m.get("member", "both"), m.get("params", {}))
                 for m in design.get("modifications") or ())


def _objectives(info: dict, best: dict) -> tuple[list[str], list[str]]:
    entries = info.get("objectives") or best.get("objectives") or []
    names, directions = [], []
    for entry in entries:
        if isinstance(entry, dict):
            names.append(entry["name"])
            directions.append(entry.get("direction", "minimize"))
        else:
            names.append(str(entry))
            directions.append("minimize")
    return names, directions


def _optuna_analysis(url: str | None, name: str, objectives: list[str]) -> tuple[dict, list[int], list[str]]:
    """Importances per objective and the Pareto front from the optuna storage, with notes."""
    notes: list[str] = []
    if not url:
        return {}, [], ["no optuna storage recorded in study.json: importances and the Pareto front are "
                        "taken from trials.csv only"]
    import optuna

    if url.startswith("sqlite:///") and not Path(url.removeprefix("sqlite:///")).exists():
        return {}, [], [f"optuna storage {url} not found: no parameter importances"]
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    try:
        study = optuna.load_study(study_name=name, storage=url)
    except Exception as exc:  # a storage we cannot open must not cost the rest of the dashboard
        return {}, [], [f"optuna storage {url} could not be opened ({type(exc).__name__}): no parameter importances"]
    complete = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    importances: dict[str, dict[str, float]] = {}
    n_params = len({p for t in complete for p in t.params})
    if len(complete) >= 4 and n_params >= 2:
        for i, objective in enumerate(objectives or ["objective"]):
            # importance of reaching GOOD values: optuna's default evaluator looks at low targets
            sign = -1.0 if study.directions[i] == optuna.study.StudyDirection.MAXIMIZE else 1.0
            target = lambda t, i=i, sign=sign: sign * t.values[i]  # noqa: E731
            try:
                with warnings.catch_warnings():
                    warnings.filterwarnings("ignore", message=".*computes the importances of params to achieve low")
                    imp = optuna.importance.get_param_importances(study, target=target)
            except (ValueError, RuntimeError) as exc:
                notes.append(f"importances of {objective}: {exc}")
                continue
            importances[objective] = {k: float(v) for k, v in imp.items() if math.isfinite(v)}
    elif complete:
        notes.append(f"parameter importances need at least 4 complete trials and 2 parameters "
                     f"(have {len(complete)} and {n_params})")
    front = [t.number for t in study.best_trials] if len(study.directions) > 1 else []
    return importances, front, notes


def read_study_folder(folder: str | Path, *, mesh: bool = True) -> tuple[list[DesignResult], StudyResult, dict]:
    """The designs (baseline first), the trials and the study info of a study output folder."""
    folder = Path(folder)
    if not folder.is_dir():
        raise InputError("DIR", str(folder), "no such study output folder")
    best = _read_json(folder / "best.json", required=True)
    info = _read_json(folder / "study.json", required=False) or {}
    cases = best.get("kind") == "cases"
    trials = pd.DataFrame() if cases else _read_table(folder / "trials.parquet")
    if trials is None:
        trials = _read_table(folder / "trials.csv")
    if trials is None:
        raise InputError("DIR", str(folder), "is not a study output folder: trials.csv is missing")
    if "trial" not in trials.columns and "number" in trials.columns:
        trials = trials.rename(columns={"number": "trial"})
    name = info.get("study") or info.get("name") or best.get("study") or folder.name
    objectives, directions = _objectives(info, best)
    importances, front, notes = ({}, [], []) if cases else _optuna_analysis(info.get("storage"), name, objectives)

    spec = _study_spec(info, notes) if mesh else None
    drawn = spec
    if spec is not None and spec.scenarios is not None:  # a robust study's tables: at its nominal scenario
        from ..optimise.scenarios import nominal_scenario, scenario_input
        drawn = scenario_input(spec, nominal_scenario(spec.scenarios), None)[0]
    designs, loads = [], []
    for i, design in enumerate(_design_list(best)):
        label = _label(design, i)
        parts: dict = {}
        loaded = None
        if spec is not None and i < MAX_FIGURE_DESIGNS:
            try:
                loaded, parts, _ = mesh_parts(contact_gear(drawn, _modifications(design)),
                                              slices=spec.analysis.slices, positions=spec.analysis.positions)
            except BevelmodError as exc:
                notes.append(f"mesh of {label} not recomputed: {exc}")
        loads.append((loaded, _modifications(design)))
        sweep = worst_torque(_read_table(folder / design["sweep"])) if design.get("sweep") else None
        modes = _read_table(folder / design["modes"]) if design.get("modes") else None
        campbell_file = _design_file(folder, design, "campbell", label)
        peaks_file = _design_file(folder, design, "peaks", label)
        designs.append(DesignResult(
            label=label,
            metrics={k: v for k, v in (design.get("metrics") or {}).items() if isinstance(v, int | float)},
            params=design.get("params") or {},
            campbell=campbell_frame_from_modes(_read_table(campbell_file) if campbell_file else modes),
            sweep=sweep,
            peaks=label_peaks(_read_table(peaks_file)) if peaks_file else peaks_from_tables(sweep, modes),
            **parts,
        ))
    if spec is not None and designs and all(d.campbell is None for d in designs):
        designs = _add_campbell(spec, designs, loads, notes)
    robust = None
    if spec is not None and spec.scenarios is not None:
        robust = _robust_parts(folder, spec, best, info, notes)
    study = StudyResult(name=name, trials=trials, objectives=objectives, directions=directions,
                        importances=importances, front=front, notes=tuple(notes),
                        references=_references(best), robust=robust)
    return designs, study, info


def _references(best: dict) -> tuple[DesignResult, ...]:
    """The warm starts and the ``[[compare]]`` designs of best.json, for the summary table."""
    from ..optimise.outputs import warm_start_designs, warm_start_label
    designs = [{**d, "label": warm_start_label(d)} for d in warm_start_designs(best)] \
        + list(best.get("compare") or [])
    return tuple(DesignResult(label=str(d["label"]), params=d.get("params") or {},
                              metrics={k: v for k, v in (d.get("metrics") or {}).items() if isinstance(v, int | float)})
                 for d in designs)


def _best_designs(best: dict) -> list[dict]:
    chosen = best.get("best") or []
    return list(chosen if isinstance(chosen, list) else [chosen])


def _robust_parts(folder: Path, spec, best: dict, info: dict, notes: list[str]) -> RobustParts | None:
    """The spread over the scenarios (scenarios.csv) of the baseline, the warm start, the
    compare designs and the best designs, and the best design at its worst scenario."""
    from ..optimise.outputs import warm_start_designs, warm_start_label
    frame = _read_table(folder / "scenarios.parquet")
    frame = _read_table(folder / "scenarios.csv") if frame is None else frame
    if frame is None or "design" not in frame:
        notes.append("scenarios.csv (with its design column) is missing: no spread over the scenarios")
        return None
    if "counted" in frame:
        frame = frame[frame["counted"].astype(bool)]
    rows = {"baseline": "baseline"}
    rows.update({warm_start_label(d): f"trial-{d['trial']}" for d in warm_start_designs(best)})
    rows.update({str(d["label"]): str(d["label"]) for d in best.get("compare") or ()})
    chosen = _best_designs(best)
    rows.update({f"best (trial {d['trial']})": f"trial-{d['trial']}" for d in chosen[:MAX_FIGURE_DESIGNS]})
    bounds = {b.metric: (b.low, b.high) for b in spec.constraints}
    parts = RobustParts(frame, rows, bounds)
    if not chosen or chosen[0].get("metrics", {}).get("worst_scenario") is None:
        return replace(parts, missing="the study has no best design with a worst scenario")
    scenario = _stored_scenario(info, spec, int(chosen[0]["metrics"]["worst_scenario"]), notes)
    if scenario is None:
        return replace(parts, missing="the study's scenario set could not be read from its storage")
    try:
        return replace(parts, worst=describe_scenario(scenario, spec),
                       **_worst_scenario_frames(spec, scenario, chosen[0].get("params") or {}))
    except BevelmodError as exc:
        return replace(parts, worst=describe_scenario(scenario, spec), missing=f"not computed: {exc}")


def _stored_scenario(info: dict, spec, index: int, notes: list[str]):
    """Scenario ``index`` of the set stored with the study (optuna user attribute)."""
    import optuna

    from ..optimise.scenarios import Scenario
    try:
        study = optuna.load_study(study_name=info.get("study") or spec.name, storage=info["storage"])
        stored = study.user_attrs["scenario_set"]["scenarios"]
    except Exception as exc:  # noqa: BLE001 - a storage we cannot open must not cost the dashboard
        notes.append(f"scenario set not read from the storage ({type(exc).__name__}): no worst-scenario figures")
        return None
    return next((Scenario.from_record(r) for r in stored if r["scenario"] == index), None)


def describe_scenario(scenario, spec) -> str:
    """``scenario 5 (torque 20 N m; offset_mm = 0.03, ... + the rotor's static deflection;
    manufacturing tpm.amount_um +0.31)``: a scenario named by its number and values."""
    from ..optimise.pipeline import torques

    torque = scenario.torque if scenario.torque is not None else torques(spec)[0]
    mounting = ", ".join(f"{k} = {v:.4g}" for k, v in scenario.misalignment.items()) or "no mounting deviation"
    if scenario.system_deflection:
        mounting += " + the rotor's static deflection"
    parts = [f"torque {torque:g} N m", mounting]
    if scenario.manufacturing:
        parts.append("manufacturing " + ", ".join(f"{k} {v:+.4g}" for k, v in scenario.manufacturing.items()))
    return f"scenario {scenario.index} ({'; '.join(parts)})"


#: the V–H grid about a scenario's mounting: ± this many modules in offset and pinion axial, points per axis
VH_SPAN_MODULES, VH_POINTS = 0.05, 5


def _worst_scenario_frames(spec, scenario, params: dict) -> dict:
    """``vh`` (the V–H grid about the scenario's mounting; None for a spur pair) and
    ``pressure_map`` of the design ``params`` in ``scenario`` (its torque, misalignment and
    manufacturing offsets, :func:`bevelmod.optimise.scenarios.scenario_input`)."""
    import numpy as np

    from ..gear.mesh import analyse_mesh
    from ..gear.vh import vh_grid
    from ..optimise.scenarios import scenario_input
    from .frames import pressure_map_frame

    study, _, modifications = scenario_input(spec, scenario, params)
    gear = contact_gear(study, modifications)
    a = spec.analysis
    pressure = pressure_map_frame(analyse_mesh(gear, slices=a.slices, positions=a.positions))
    vh = None
    if gear.kind == "bevel":
        span = np.linspace(-VH_SPAN_MODULES, VH_SPAN_MODULES, VH_POINTS) * gear.module * 1e3
        vh = vh_grid(gear, span, span, slices=a.slices, positions=a.positions)
    return {"vh": vh, "pressure_map": pressure}


def _design_file(folder: Path, design: dict, kind: str, label: str) -> Path | None:
    """``design[kind]`` (a path relative to the folder), else ``<kind>/<label>.csv`` if present."""
    if design.get(kind):
        return folder / design[kind]
    path = folder / kind / f"{label}.csv"
    return path if path.exists() else None


def _add_campbell(spec, designs: list[DesignResult], loads, notes: list[str]) -> list[DesignResult]:
    """Compute the Campbell diagram of the best design (the study saved none at several speeds)."""
    import numpy as np

    index = 1 if len(designs) > 1 else 0
    loaded, mods = loads[index]
    if loaded is None:
        return designs
    from ..rotor import build_model, load_system_file

    hi = spec.conditions.speed_range_rpm[1]
    try:
        model = build_model(load_system_file(spec.system_file), modifications=mods,
                            excitation=loaded.mesh_excitation())
        frame = campbell_frame(model, np.linspace(0.0, hi, 21))
    except BevelmodError as exc:
        notes.append(f"Campbell diagram not computed: {exc}")
        return designs
    designs[index] = replace(designs[index], campbell=frame)
    return designs


def _study_spec(info: dict, notes: list[str]):
    """The study spec named by study.json (for the mesh recomputation), or None with a note."""
    source = info.get("source") or info.get("study_file")
    if not source:
        notes.append("study.json names no study file: mesh figures not recomputed")
        return None
    try:
        from ..optimise import load_study_file
    except ImportError:
        from ..optimise.spec import load_study_file
    try:
        return load_study_file(source)
    except BevelmodError as exc:
        notes.append(f"study file not readable, mesh figures not recomputed: {exc}")
        return None


def contact_gear(spec, modifications):
    """The study's gear pair with ``modifications`` as its loaded contact sees it: at the
    first torque, with the system and gear files' ``[misalignment]`` (and a scenario's, for a
    study of one scenario; :func:`bevelmod.optimise.pipeline.contact_system`)."""
    from ..optimise.pipeline import contact_system, torques

    modifications = tuple(modifications)
    return contact_system(spec, modifications, torques(spec)[0]).gear.with_modifications(modifications)


def study_dashboard(folder: str | Path, *, out: str | Path | None = None, quiet: bool = False) -> Path:
    """Write the dashboard of a study output folder; return the HTML file's path.

    Parameters
    ----------
    folder
        The study's output folder (``bevelmod study run`` wrote it).
    out
        Where to write ``dashboard.html`` and ``figures/`` (default: ``folder``). Checked
        writable before anything is computed.
    quiet
        Accepted for symmetry with the CLI's ``--quiet`` (the dashboard draws no bar).
    """
    from .dashboard import Dashboard

    folder = Path(folder)
    if not folder.is_dir():
        raise InputError("DIR", str(folder), "no such study output folder")
    board = Dashboard("", out=out or folder)  # check the output folder before the work
    designs, study, info = read_study_folder(folder)
    board.title = f"bevelmod study: {study.name}"
    board.subtitle = info.get("description") or f"{len(study.trials)} trials · objectives: {', '.join(study.objectives)}"
    conditions = info.get("conditions") or {}
    operating = conditions.get("operating_speeds_rpm") or []
    teeth = next((d.mesh.attrs.get("pinion_teeth") for d in designs if d.mesh is not None), None) or info.get("pinion_teeth")
    directions = dict(zip(study.objectives, ["min" if d.startswith("min") else "max" for d in study.directions]))
    reference = _read_table(folder / "reference.csv")
    if reference is not None and len(reference):
        board.add_table("Ours against the paper (reference.csv)",
                        reference.to_html(index=False, na_rep="", float_format=lambda v: f"{v:.5g}"))
    return build_dashboard(designs, out=board.out, title=board.title, subtitle=board.subtitle,
                           pinion_teeth=teeth, operating_speed_rpm=operating[0] if operating else None,
                           study=study, directions=directions, dashboard=board)
