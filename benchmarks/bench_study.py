"""Benchmark of the optimisation studies (run by hand; nothing here is asserted in a test).

1. ``min-dte-peak`` against a brute-force grid over the same two parameters (TPM amount and
   start), with the same constraint: the optimiser's best should come within 2 % of the
   grid's best using at most 10 % of the grid's evaluations.
2. Trials per minute with one and two workers.
3. Wall time of each shipped study (default trial counts).

    /work/venv/bin/python benchmarks/bench_study.py                 # everything (~20 min on 2 cores)
    /work/venv/bin/python benchmarks/bench_study.py --grid 11 --no-shipped

The grid runs on ``--processes`` processes (default 2); the studies use their default
single worker unless stated.
"""

from __future__ import annotations

import argparse
import multiprocessing
import shutil
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import optuna

ROOT = Path(__file__).resolve().parents[1]
STUDIES = ROOT / "studies"


_GRID_SPEC = None  # set before the pool forks (a StudySpec does not pickle)


def _evaluate(params):
    from bevelmod.errors import BevelmodError
    from bevelmod.optimise import evaluate
    try:
        return params, evaluate(_GRID_SPEC, params)
    except BevelmodError as exc:
        return params, {"error": str(exc)}


def grid_search(spec, points: int, processes: int):
    """Every point of a points x points grid over the two free parameters; (best, count, seconds)."""
    a, b = spec.free
    grid = [{a.name: float(x), b.name: float(y)}
            for x in np.linspace(a.low, a.high, points) for y in np.linspace(b.low, b.high, points)]
    global _GRID_SPEC
    _GRID_SPEC = spec
    start = time.perf_counter()
    with multiprocessing.get_context("fork").Pool(processes) as pool:
        results = pool.map(_evaluate, grid, chunksize=1)
    seconds = time.perf_counter() - start
    objective = spec.objectives[0].name
    feasible = []
    for params, metrics in results:
        if "error" in metrics:
            continue
        if all(b.violation(metrics.get(b.metric)) <= 0.0 for b in spec.constraints):
            feasible.append((metrics[objective], params))
    best = min(feasible, key=lambda item: item[0])
    return best, len(grid), seconds


def run(spec, folder: Path, **kwargs):
    from bevelmod.optimise import run_study
    start = time.perf_counter()
    study = run_study(spec, out=folder, quiet=True, **kwargs)
    return study, time.perf_counter() - start


def _evaluations(study) -> tuple[int, int]:
    """(complete, pruned) trial counts: both count as evaluations against the grid's."""
    complete = sum(t.state == optuna.trial.TrialState.COMPLETE for t in study.trials)
    pruned = sum(t.state == optuna.trial.TrialState.PRUNED for t in study.trials)
    return complete, pruned


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=int, default=21, help="grid points per parameter (default 21)")
    parser.add_argument("--processes", type=int, default=2, help="processes for the grid")
    parser.add_argument("--seeds", type=int, nargs="*", default=[1, 2, 3], help="optimiser seeds (none: skip)")
    parser.add_argument("--no-grid", action="store_true")
    parser.add_argument("--no-shipped", action="store_true", help="skip the wall time of the shipped studies")
    args = parser.parse_args(argv)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    import warnings
    warnings.filterwarnings("ignore")
    from bevelmod.optimise import load_study_file

    work = Path(tempfile.mkdtemp(prefix="bench-study-"))
    try:
        spec = load_study_file(STUDIES / "min-dte-peak.toml")
        objective = spec.objectives[0].name
        print(f"# min-dte-peak: {objective}, {len(spec.free)} free parameters, "
              f"{spec.search.trials} trials per run, {spec.conditions.speeds} speeds "
              f"(coarse {spec.conditions.coarse_speeds})")
        rows = []
        for seed in args.seeds:
            for warm in ("none", "convex"):
                s = replace(spec, search=replace(spec.search, seed=seed, warm_start=() if warm == "none" else (warm,)))
                study, seconds = run(s, work / f"opt-{seed}-{warm}")
                complete, pruned = _evaluations(study)
                rows.append((seed, warm, study.best_value, complete, pruned, seconds))
                print(f"optimiser seed {seed} warm_start={warm:6s}: best {study.best_value:.4f} um  "
                      f"complete {complete} pruned {pruned}  {seconds:.0f} s  "
                      f"({len(study.trials) / seconds * 60:.1f} trials/min)", flush=True)
        if not args.no_grid:
            (best, params), count, seconds = grid_search(spec, args.grid, args.processes)
            print(f"grid {args.grid}x{args.grid} = {count} evaluations on {args.processes} processes: "
                  f"best {best:.4f} um at {params}  {seconds:.0f} s "
                  f"({count / seconds * 60:.1f} evaluations/min)", flush=True)
            print("\n| seed | warm start | optimiser best [um] | grid best [um] | ratio | trials (complete+pruned) "
                  "| % of grid evaluations | within 2 % |")
            print("|---|---|---|---|---|---|---|---|")
            for seed, warm, value, complete, pruned, secs in rows:
                share = 100.0 * (complete + pruned) / count
                print(f"| {seed} | {warm} | {value:.4f} | {best:.4f} | {value / best:.3f} | "
                      f"{complete}+{pruned} | {share:.1f} | {'yes' if value <= 1.02 * best else 'no'} |")
        # trials per minute, 1 and 2 workers (pruning off so every trial is a full one)
        flat = replace(spec, search=replace(spec.search, pruning="none", trials=12))
        for workers in (1, 2):
            study, seconds = run(flat, work / f"tpm-{workers}", workers=workers)
            print(f"full trials, {workers} worker(s): {len(study.trials)} in {seconds:.0f} s = "
                  f"{len(study.trials) / seconds * 60:.1f} trials/min", flush=True)
        if not args.no_shipped:
            print("\n| shipped study | wall time [s] | trials |")
            print("|---|---|---|")
            for path in sorted(STUDIES.glob("*.toml")):
                s = load_study_file(path)
                study, seconds = run(s, work / path.stem)
                print(f"| {path.name} | {seconds:.0f} | {len(study.trials) if study is not None else len(s.cases)} |",
                      flush=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
