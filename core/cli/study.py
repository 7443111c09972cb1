"""``bevelmod study run|show|report``: optimisation studies with optuna.

``run STUDY.toml [--trials N] [--workers N] [--storage URL] [--out DIR] [--seed S] [--quiet]``
    run (or resume) the study; ``--trials N`` adds N trials, as optuna's ``n_trials``; run
    again on the same folder and the study continues.
``show DIR [--json]``
    the best designs and the baseline of a study output folder.
``report DIR``
    the HTML dashboard of a study output folder (:mod:`bevelmod.report`).
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import sys
import warnings

from ._common import add_json_flag, add_quiet_flag, emit_json, limited_int, positive_int


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("study", help="optimisation studies: run, show, report")
    sub = p.add_subparsers(dest="study_command", metavar="SUBCOMMAND", parser_class=type(p))
    sub.required = True

    run = sub.add_parser("run", help="run or resume a study file")
    run.add_argument("study", help="study file (TOML)")
    run.add_argument("--trials", type=positive_int, help="add N trials (default: up to the file's trials)")
    run.add_argument("--workers", type=limited_int("workers"), default=1, help="worker processes sharing the storage")
    run.add_argument("--storage", metavar="URL", help="database URL (default: SQLite file in the output folder)")
    run.add_argument("--out", metavar="DIR", help="output folder (default: the study file's output)")
    run.add_argument("--seed", type=_seed, help="sampler seed (default: the study file's)")
    add_quiet_flag(run)
    run.add_argument("--no-report", action="store_true", help="do not write the HTML dashboard")
    run.set_defaults(func=run_command)

    show = sub.add_parser("show", help="best designs and baseline of a study output folder")
    show.add_argument("folder", metavar="DIR")
    add_json_flag(show)
    show.set_defaults(func=show_command)

    report = sub.add_parser("report", help="HTML dashboard of a study output folder")
    report.add_argument("folder", metavar="DIR")
    report.add_argument("--out", metavar="DIR", help="dashboard folder (default: DIR)")
    report.set_defaults(func=report_command)


def _seed(text: str) -> int:
    """argparse type of ``--seed``: an integer in :data:`bevelmod.optimise.spec.SEED_RANGE`."""
    from ..optimise.spec import SEED_RANGE
    low, high = SEED_RANGE
    try:
        value = int(text)
    except ValueError:
        value = low - 1
    if not low <= value <= high:
        raise argparse.ArgumentTypeError(f"{text!r}: must be an integer in [{low}, {high}] (= 2^32 - 1)")
    return value


def _quiet_optuna() -> None:
    import optuna
    optuna.logging.set_verbosity(optuna.logging.ERROR)  # failed trials: one line each from the bar
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)


def run_command(args) -> int:
    _quiet_optuna()
    from ..optimise import load_study_file, run_study
    spec = load_study_file(args.study)
    folder = spec.output if args.out is None else args.out
    study = run_study(spec, trials=args.trials, workers=args.workers, storage=args.storage, out=folder,
                      seed=args.seed, quiet=args.quiet)
    from ..optimise.outputs import read_best
    best = read_best(folder)
    written = "cases.csv, reference.csv" if spec.cases else "trials.csv, trials.parquet"
    print(f"wrote {folder}/{written}, best.json", file=sys.stderr)
    if not args.no_report:
        _dashboard(folder)
    _print_best(best, len(study.trials) if study is not None else 0)
    return 0


def _dashboard(folder, out=None, required=False) -> None:
    if importlib.util.find_spec("bevelmod.report") is None or \
            not hasattr(importlib.import_module("bevelmod.report"), "study_dashboard"):
        if required:
            from ..errors import InputError
            raise InputError("report", str(folder), "the dashboard (bevelmod.report) is not installed")
        return
    from ..report import study_dashboard
    path = study_dashboard(folder, out=out, quiet=True)
    print(f"wrote {path}", file=sys.stderr)


def show_command(args) -> int:
    from ..optimise.outputs import read_best
    best = read_best(args.folder)
    if args.json:
        emit_json(best)
        return 0
    _print_best(best, sum(best.get("trials", {}).values()))
    return 0


def report_command(args) -> int:
    from ..optimise.outputs import read_best
    read_best(args.folder)  # a clear error for a folder that is not a study output
    _dashboard(args.folder, out=args.out, required=True)
    return 0


def _print_best(best: dict, trials: int) -> None:
    """A table: one column per design (baseline, warm start, the ``[[compare]]`` designs, the
    best ...), one row per parameter and metric (a robust study's aggregates and spread
    included), then whether each design is feasible."""
    from ..optimise.outputs import warm_start_designs, warm_start_label
    designs = [best["baseline"]] if best["baseline"] else []
    designs += [{**d, "label": warm_start_label(d)} for d in warm_start_designs(best)]
    designs += best.get("compare") or []
    chosen = best.get("best")
    designs += chosen if isinstance(chosen, list) else ([chosen] if chosen else [])
    if best.get("kind") == "cases":
        print(f"study {best['study']}: {len(chosen)} cases, no search")
        designs = chosen
    else:
        print(f"study {best['study']}: {trials} trials; objectives: "
              + ", ".join(f"{o['direction']} {o['name']}" for o in best["objectives"]))
        print(pruned_share(best.get("trials", {})))
    robust = best.get("scenarios")
    if robust:
        print(f"scenarios: {robust['count']} ({robust['loads']} load cases x {robust['samples']} samples); "
              + ", ".join(f"{k} = {v}" for k, v in robust["aggregates"].items())
              + "; spread over the scenarios: scenario_min_* .. scenario_max_*")
    if not chosen:
        print(f"no best design: {best.get('why_no_best', 'no feasible trial')}")
    rows = []
    for d in designs:
        rows.extend(k for k in d["params"] if k not in rows)
    for name in [o["name"] for o in best["objectives"]] + list((robust or {}).get("aggregates", {})):
        # the objectives and constrained metrics first, each with its spread over the scenarios
        for key in (name, f"scenario_min_{name}", f"scenario_max_{name}"):
            if key not in rows and any(key in d["metrics"] for d in designs):
                rows.append(key)
    for d in designs:
        rows.extend(k for k in d["metrics"] if k not in rows)
    best_ones = [] if best.get("kind") == "cases" else (chosen if isinstance(chosen, list) else [chosen])
    labels = [d["label"] for d in designs]
    labels = [("best " if any(d is b for b in best_ones) else "") + lab for d, lab in zip(designs, labels)]
    sizes = [max(14, len(lab)) for lab in labels]
    width = max([len(r) for r in rows] + [10])
    print(f"{'':{width}s}  " + "  ".join(f"{lab:>{n}s}" for lab, n in zip(labels, sizes)))
    for row in rows + ([] if best.get("kind") == "cases" else ["feasible"]):
        cells = []
        for d, n in zip(designs, sizes):
            v = d.get("feasible") if row == "feasible" else d["params"].get(row, d["metrics"].get(row))
            cells.append(f"{v:>{n}.6g}" if isinstance(v, int | float) and not isinstance(v, bool)
                         else f"{'' if v is None else str(v).lower():>{n}}")
        print(f"{row:{width}s}  " + "  ".join(cells))
    for d in designs:
        if d.get("note"):
            print(f"{d['label']}: {d['note']}")
        if d.get("error"):
            print(f"{d['label']}: no value: {d['error']}")


def pruned_share(counts: dict) -> str:
    """One line: the trials by state and the pruned share of the finished ones."""
    finished = counts.get("complete", 0) + counts.get("pruned", 0)
    share = 100.0 * counts.get("pruned", 0) / finished if finished else 0.0
    return ("trials: " + ", ".join(f"{v} {k}" for k, v in counts.items())
            + f"; pruned share {share:.0f} % of the {finished} finished (pruned trials inform the sampler: "
            "docs/study-files.md)")
