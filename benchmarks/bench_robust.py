"""Benchmark of robust studies (run by hand; nothing here is asserted in a test).

1. One trial over 16 scenarios (4 load cases x 4 Sobol samples of a TPM amount tolerance)
   against the same design over one scenario, at the resolution of the shipped
   ``min-dte-peak`` study (10 slices, 32 positions, 51 speeds): full evaluations (no
   pruning) and the coarse worst-first pass alone (what a pruned trial costs at most).
2. Trials per minute of a robust study and of the nominal one (the shipped pruning on),
   and the share of pruned trials.
3. ``--grid N``: the shipped ``robust-crowning`` study against a brute-force grid of N points
   per free parameter on the same robust objective and constraints (the study machinery with
   the ``grid`` sampler, no pruning, ``--processes`` workers), and the shipped optimiser
   (its convex and static warm starts, TPE, its pruning) with at most 10 % of the grid's
   trials: is its best within 2 % of the grid's, and what does it cost against the grid
   (trial durations, plus the static step's mesh-only search)? ``--keep DIR`` keeps the
   grid's storage, so a second run resumes it instead of evaluating it again.

    .venv/bin/python benchmarks/bench_robust.py
    .venv/bin/python benchmarks/bench_robust.py --designs 2 --trials 12
    .venv/bin/python benchmarks/bench_robust.py --no-ratio --grid 4 --seeds 1 2 3 --keep runs/bench-grid

Every timed evaluation is of a design not evaluated before (repeat r shifts the TPM amount
by r nm), so no content-keyed cache of an earlier evaluation answers it: each is what a new
trial of a study costs. Wall and CPU (process) times are both printed: on a shared machine
the wall times carry its load (printed with the figures).
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

import optuna
from _timing import machine_load

ROOT = Path(__file__).resolve().parents[1]

#: the benchmark's load spectrum: (torque [N m], time share)
LOADS = ((5, 0.2), (10, 0.4), (15, 0.3), (20, 0.1))
#: its ``[scenarios]`` table (``samples`` to fill in): 4 load cases x Sobol samples of a TPM tolerance
SCENARIOS = "\n" + "".join(f"[[scenarios.load]]\ntorque_Nm = {t}\nweight = {w}\n" for t, w in LOADS) + """\
[scenarios.misalignment]
samples = {samples}
[scenarios.manufacturing]
"tpm.amount_um" = {{ std = 0.3 }}
"""


def study_file(folder: Path, samples: int, loads: bool = True) -> Path:
    """``min-dte-peak.toml`` with a ``[scenarios]`` table (paths made absolute)."""
    text = (ROOT / "studies" / "min-dte-peak.toml").read_text()
    text = text.replace('system = "systems/paper-rotor.toml"', f'system = "{ROOT / "studies/systems/paper-rotor.toml"}"')
    text = text.replace('output = "runs/min-dte-peak"', f'output = "{folder / "out"}"')
    if loads:
        scen = SCENARIOS.format(samples=samples)
    else:  # one scenario: the gear file's torque, no tolerance
        scen = '\n[[scenarios.load]]\ntorque_Nm = 10\nweight = 1\n'
    path = folder / "study.toml"
    path.write_text(text + scen)
    return path


def _evaluation_seconds(study) -> float:
    """Sum of the trials' durations [s]: what the evaluations cost (a resumed grid too)."""
    return sum(t.duration.total_seconds() for t in study.trials if t.duration is not None)


def grid_comparison(points: int, processes: int, seeds, work: Path) -> None:
    """Section 3 of the module docstring: print the grid's best and each optimiser run's."""
    from dataclasses import replace

    from bevelmod.optimise import load_study_file, run_study
    from bevelmod.optimise.outputs import best_trials
    from bevelmod.optimise.robust import scenario_set
    from bevelmod.optimise.static_start import static_start_params
    spec = load_study_file(ROOT / "studies" / "robust-crowning.toml")
    objective = spec.objectives[0].name
    count = points ** len(spec.free)
    grid = replace(spec, output=work / "grid", search=replace(spec.search, sampler="grid", grid_points=points,
                                                               trials=count, pruning="none", warm_start=()))
    study = run_study(grid, workers=processes, quiet=True, outputs=False)  # a kept grid resumes: nothing new
    grid_cost = _evaluation_seconds(study)
    best = best_trials(study, grid)[0]
    print(f"\n# robust-crowning against a grid of {points} points per free parameter ({count} designs, "
          f"{processes} workers): best {objective} {best.value:.4f} um at {best.params}; its evaluations "
          f"{grid_cost:.0f} s (sum of the trials' durations)")
    budget = count // 10
    print(f"\nThe shipped optimiser ({'+'.join(spec.search.warm_start)} warm starts, {spec.search.sampler}, "
          f"{spec.search.pruning} pruning) with {budget} trials, the warm starts among them; cost = its trials' "
          "durations plus the static step's mesh-only search (timed on its own), against the grid's.\n")
    print("| seed | optimiser best [um] | grid best [um] | ratio | within 2 % | trials (complete+pruned) | "
          "% of grid's trials | static step's design [um] | static search [s] | cost [s] (% of grid's) | crown [um] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for seed in seeds:
        run = replace(spec, output=work / f"tpe-{seed}", search=replace(spec.search, seed=seed, trials=budget))
        shutil.rmtree(run.output, ignore_errors=True)  # each run anew
        found = run_study(run, quiet=True, outputs=False)
        start = time.perf_counter()
        static_start_params(run, scenario_set(found, run))
        search = time.perf_counter() - start
        mine = best_trials(found, run)[0]
        states = [t.state for t in found.trials]
        complete = states.count(optuna.trial.TrialState.COMPLETE)
        pruned = states.count(optuna.trial.TrialState.PRUNED)
        static = next((t for t in found.trials if t.user_attrs.get("warm_start") == "static"), None)
        cost = _evaluation_seconds(found) + search
        print(f"| {seed} | {mine.value:.4f} | {best.value:.4f} | {mine.value / best.value:.3f} "
              f"| {'yes' if mine.value <= 1.02 * best.value else 'no'} | {complete}+{pruned} "
              f"| {100.0 * len(states) / count:.1f} | {'-' if static is None else f'{static.value:.4f}'} "
              f"| {search:.0f} | {cost:.0f} ({100.0 * cost / grid_cost:.1f} %) "
              f"| {mine.params.get('lcr.amount_um', 0.0):.2f} |", flush=True)


def timed(call, params: dict, repeat: int) -> tuple[float, float]:
    """(wall, CPU) [s] of the fastest of ``repeat`` calls, each on a new design (module docstring)."""
    best = (float("inf"), float("inf"))
    for r in range(repeat):
        design = {**params, "tpm.amount_um": params["tpm.amount_um"] + 1e-3 * r}
        start, start_cpu = time.perf_counter(), time.process_time()
        call(design)
        best = min(best, (time.perf_counter() - start, time.process_time() - start_cpu))
    return best


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=3, help="designs timed (default 3)")
    parser.add_argument("--repeat", type=int, default=2, help="best of N per design (default 2)")
    parser.add_argument("--trials", type=int, default=20, help="trials of the study runs (default 20)")
    parser.add_argument("--no-ratio", action="store_true", help="skip sections 1 and 2")
    parser.add_argument("--grid", type=int, default=0, help="section 3: grid points per free parameter (0: skip)")
    parser.add_argument("--processes", type=int, default=2, help="workers of the grid (default 2)")
    parser.add_argument("--seeds", type=int, nargs="*", default=[1, 2], help="optimiser seeds of section 3")
    parser.add_argument("--keep", type=Path, default=None,
                        help="work in this folder and keep it: a grid run there before resumes (not evaluated again)")
    args = parser.parse_args(argv)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    import warnings
    warnings.filterwarnings("ignore")
    from bevelmod.optimise import load_study_file, run_study
    from bevelmod.optimise.robust import RobustEvaluator
    from bevelmod.optimise.scenarios import draw_scenarios

    work = args.keep or Path(tempfile.mkdtemp(prefix="bench-robust-"))
    work.mkdir(parents=True, exist_ok=True)
    try:
        if args.grid:
            grid_comparison(args.grid, args.processes, args.seeds, work)
        if args.no_ratio:
            return 0
        (work / "16").mkdir(exist_ok=True)
        (work / "1").mkdir(exist_ok=True)
        robust = load_study_file(study_file(work / "16", samples=4))
        single = load_study_file(study_file(work / "1", samples=1, loads=False))
        evaluators = {n: RobustEvaluator(s, draw_scenarios(s.scenarios)) for n, s in ((16, robust), (1, single))}
        designs = [{"tpm.amount_um": 0.5 + 1.5 * i, "tpm.start_u": 0.3 + 0.2 * i} for i in range(args.designs)]
        evaluators[1].evaluate(designs[0])  # warm the caches (system, unloaded TCA) for both
        print(f"# {len(evaluators[16].scenarios)} vs 1 scenario; {robust.conditions.speeds} speeds "
              f"(coarse {robust.conditions.coarse_speeds}), {robust.analysis.slices} slices, "
              f"{robust.analysis.positions} positions")
        print(f"# {machine_load()}")
        print("\n| design | 1 scenario wall / CPU [s] | 16 scenarios wall / CPU [s] | ratio wall / CPU "
              "| 16 coarse worst-first wall / CPU [s] |")
        print("|---|---|---|---|---|")
        ratios = []
        order = list(range(16))
        for params in designs:
            one = timed(evaluators[1].evaluate, params, args.repeat)
            many = timed(evaluators[16].evaluate, params, args.repeat)
            coarse = timed(lambda p: evaluators[16].evaluate(p, coarse_order=order, on_bound=lambda b, s: True),
                           params, args.repeat)
            ratios.append((many[0] / one[0], many[1] / one[1]))
            print(f"| {params} | {one[0]:.3f} / {one[1]:.3f} | {many[0]:.3f} / {many[1]:.3f} | "
                  f"{ratios[-1][0]:.1f} / {ratios[-1][1]:.1f} | {coarse[0]:.3f} / {coarse[1]:.3f} (first scenario) |",
                  flush=True)
        print(f"\nmean ratio 16 / 1 scenario (full trials), wall: {sum(r[0] for r in ratios) / len(ratios):.1f}, "
              f"CPU: {sum(r[1] for r in ratios) / len(ratios):.1f}")
        print("\n| study | trials | complete | pruned | scenarios swept per pruned trial | replayed | wall [s] "
              "| CPU [s] | trials/min (wall) | trials/min (CPU) |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        for label, folder, samples, loads in (("nominal (1 scenario)", work / "n", 1, False),
                                              ("robust (16 scenarios)", work / "r", 4, True)):
            shutil.rmtree(folder, ignore_errors=True)
            folder.mkdir()
            spec = load_study_file(study_file(folder, samples=samples, loads=loads))
            from dataclasses import replace
            spec = replace(spec, search=replace(spec.search, trials=args.trials))
            start, start_cpu = time.perf_counter(), time.process_time()
            study = run_study(spec, quiet=True, outputs=False)
            wall, cpu = time.perf_counter() - start, time.process_time() - start_cpu
            states = [t.state for t in study.trials]
            complete = states.count(optuna.trial.TrialState.COMPLETE)
            pruned = states.count(optuna.trial.TrialState.PRUNED)
            replayed = sum("evaluated_as" in t.user_attrs for t in study.trials)
            swept = [t.user_attrs.get("scenarios_swept", 1) for t in study.trials
                     if t.state == optuna.trial.TrialState.PRUNED]
            mean_swept = f"{sum(swept) / len(swept):.1f}" if swept else "-"
            print(f"| {label} | {len(states)} | {complete} | {pruned} | {mean_swept} | {replayed} | {wall:.0f} "
                  f"| {cpu:.0f} | {len(states) / wall * 60:.1f} | {len(states) / cpu * 60:.1f} |", flush=True)
    finally:
        if args.keep is None:
            shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
