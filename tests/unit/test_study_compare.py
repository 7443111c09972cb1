"""``[[compare]]``: reference designs evaluated on the study's own terms at study start.

A compare design of a nominal study equals :func:`bevelmod.optimise.evaluate` of the same
parameters; of a robust study, the robust evaluator's aggregate over the stored scenario set;
a resumed study does not evaluate it again; best.json, scenarios.csv and ``study show`` carry
it beside the baseline, the warm start and the best design.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import optuna
import pandas as pd
import pytest

from bevelmod.optimise import evaluate, load_study_file, run_study

sys.path.insert(0, str(Path(__file__).parent))
from test_study_scenarios import SPREAD, _physical  # noqa: E402

optuna.logging.set_verbosity(optuna.logging.WARNING)

PARAMS = {"tpm.amount_um": 1.5, "tpm.start_u": 0.5}
COMPARE = """
[[compare]]
label = "hand relief"
note = "a hand-sized relief"
params = { "tpm.amount_um" = 1.5, "tpm.start_u" = 0.5 }
"""


def test_nominal_compare_design_is_evaluate_and_is_not_evaluated_again(tmp_path, monkeypatch):
    path = _physical(tmp_path, "nominal", trials=2, scenarios=COMPARE)
    spec = load_study_file(path)
    assert [(c.label, c.params, c.note) for c in spec.compare] == [("hand relief", PARAMS, "a hand-sized relief")]
    study = run_study(spec)
    expected = evaluate(path, PARAMS)
    best = json.loads((tmp_path / "nominal" / "best.json").read_text())
    (record,) = best["compare"]
    assert record["label"] == "hand relief" and record["trial"] is None and record["note"] == "a hand-sized relief"
    assert record["params"] == PARAMS and record["modifications"][0]["params"]["amount_um"] == 1.5
    for key, value in expected.items():
        assert record["metrics"][key] == pytest.approx(value, rel=1e-12, abs=1e-15), key
    assert record["feasible"] == (expected["contact_ratio_loaded"] >= 1.1)
    assert best["warm_start"] is None
    # resumed: the stored evaluation is used, nothing is evaluated again
    import bevelmod.optimise.compare as compare

    def fail(*args, **kwargs):
        raise AssertionError("a compare design was evaluated again on resume")

    monkeypatch.setattr(compare, "evaluate_reference", fail)
    run_study(spec, trials=1, outputs=False)
    assert len(study.user_attrs["compare"]) == 1


#: SPREAD with two Sobol points and a mounting tolerance (the worst scenario is misaligned)
ROBUST = SPREAD.replace("samples = 8", "samples = 2\noffset_mm = { low = -0.03, high = 0.03 }")


def run_robust(tmp_path: Path):
    """A small robust study with a compare design and the convex warm start: (spec, study,
    output folder)."""
    path = _physical(tmp_path, "robust", trials=2, scenarios=ROBUST + COMPARE)
    path.write_text(path.read_text().replace("seed = 4", 'seed = 4\nwarm_start = "convex"'))
    spec = load_study_file(path)
    return spec, run_study(spec), tmp_path / "robust"


@pytest.fixture(scope="module")
def robust_run(tmp_path_factory):
    """:func:`run_robust`, once for the module."""
    return run_robust(tmp_path_factory.mktemp("robust"))


def test_robust_compare_design_is_the_robust_aggregate(robust_run, capsys):
    from bevelmod.optimise.robust import RobustEvaluator, scenario_set
    spec, study, out = robust_run
    scenarios = scenario_set(study, spec)
    evaluator = RobustEvaluator(spec, scenarios)
    records = evaluator.evaluate(PARAMS)
    metrics, (value,), _ = evaluator.summarise(records)
    best = json.loads((out / "best.json").read_text())
    record = best["compare"][0]["metrics"]
    assert record["dte_peak_um"] == pytest.approx(value, rel=1e-12)
    for key in ("scenario_min_dte_peak_um", "scenario_max_dte_peak_um", "worst_scenario"):
        assert record[key] == pytest.approx(metrics[key], rel=1e-12), key
    base = best["baseline"]["metrics"]
    assert base["scenario_max_dte_peak_um"] >= base["dte_peak_um"]
    assert best["baseline"]["feasible"] == (base["contact_ratio_loaded"] >= 1.1)  # the worst scenario's
    assert best["warm_start"]["trial"] == 0 and best["warm_start"]["label"] == "warm-start"
    assert best["warm_start"]["metrics"]["dte_peak_um"] == study.trials[0].value
    frame = pd.read_csv(out / "scenarios.csv")
    rows = frame[frame["design"] == "hand relief"]
    assert len(rows) == len(scenarios) and rows["trial"].isna().all()
    assert list(rows["dte_peak_um"]) == pytest.approx([r["dte_peak_um"] for r in records], rel=1e-12)
    assert set(frame["design"]) == {"baseline", "hand relief", "trial-0", "trial-1"}
    assert list(frame.loc[frame["design"] == "trial-1", "trial"].unique()) == [1]
    from bevelmod.cli import main
    assert main(["study", "show", str(out)]) == 0
    text = capsys.readouterr().out
    header = next(line for line in text.splitlines() if "baseline" in line and "hand relief" in line)
    columns = header.split("  ")
    assert [c.strip() for c in columns if c.strip()][:3] == ["baseline", "warm-start convex (trial 0)", "hand relief"]
    assert f"trial-{best['best']['trial']}" in header
    spread = next(line for line in text.splitlines() if line.startswith("scenario_max_dte_peak_um"))
    assert f"{record['scenario_max_dte_peak_um']:.6g}" in spread
    assert "pruned share 0 % of the 2 finished" in text and "hand relief: a hand-sized relief" in text
    assert main(["study", "show", str(out), "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert shown["compare"][0]["label"] == "hand relief" and shown["warm_start"]["trial"] == 0


def test_robust_dashboard_shows_the_spread_and_the_worst_scenario(robust_run):
    """The spread figure, and the V–H chart and flank map of the best design at its worst
    scenario, named; the flank map is that scenario's loaded contact (torque, mounting and
    manufacturing offsets applied), rebuilt here from the gear pair by hand."""
    import numpy as np

    from bevelmod.gear.mesh import analyse_mesh
    from bevelmod.gear.misalignment import MisalignmentSpec
    from bevelmod.optimise.pipeline import load_system
    from bevelmod.report import study_dashboard
    from bevelmod.report.study import read_study_folder
    spec, study, out = robust_run
    html = study_dashboard(out).read_text()
    for name in ("spread", "worst-vh", "worst-flank", "history", "dte"):
        assert f'data-figure="{name}"' in html, name
    summary = html[html.index('id="summary"'):html.index("</section>", html.index('id="summary"'))]
    assert all(f">{label}</th>" in summary for label in ("baseline", "warm-start convex (trial 0)", "hand relief"))
    best = json.loads((out / "best.json").read_text())["best"]
    index = best["metrics"]["worst_scenario"]
    scenario = next(r for r in study.user_attrs["scenario_set"]["scenarios"] if r["scenario"] == index)
    named = f"scenario {index} (torque {scenario['torque_Nm']:g} N m; offset_mm = {scenario['misalignment.offset_mm']:.4g}"
    assert named in html
    _, result, _ = read_study_folder(out)
    robust = result.robust
    assert list(robust.designs) == ["baseline", "warm-start convex (trial 0)", "hand relief", f"best (trial {best['trial']})"]
    assert robust.bounds == {"contact_ratio_loaded": (1.1, None)}
    shifted = {k: min(max(v + scenario[f"manufacturing.{k}"], 0.0), 0.999 if k.endswith("start_u") else 100.0)
               for k, v in best["params"].items()}
    gear = load_system(spec).gear
    gear = gear.with_misalignment(MisalignmentSpec(offset=scenario["misalignment.offset_mm"] * 1e-3))
    from dataclasses import replace
    loaded = analyse_mesh(replace(gear, torque=scenario["torque_Nm"]).with_modifications(spec.modifications_for(shifted)),
                          slices=4, positions=16)
    peak = float(np.max(loaded.metrics.summary()["max_contact_pressure_MPa"]))
    assert robust.pressure_map["contact_pressure_MPa"].max() == pytest.approx(peak, rel=1e-9)
    # the V–H grid is centred on the scenario's mounting
    assert robust.vh["offset_mm"].mean() == pytest.approx(scenario["misalignment.offset_mm"], abs=1e-12)
    assert set(robust.vh["pinion_axial_mm"].round(9)) == {-0.1, -0.05, 0.0, 0.05, 0.1}


SYSTEM_MISALIGNED = """[misalignment]
offset_mm = 0.04
"""


def test_study_dashboard_mesh_figures_carry_the_system_misalignment(tmp_path):
    """The study dashboard redraws the mesh of the baseline with the system file's
    [misalignment], the loaded contact the study evaluated (same STE)."""
    import numpy as np

    from test_study_scenarios import SYSTEM

    from bevelmod.report.study import read_study_folder
    system = tmp_path / "system.toml"
    text = SYSTEM.read_text().replace('gear_file = "../gears/', f'gear_file = "{SYSTEM.parent.parent}/gears/')
    system.write_text(text + "\n" + SYSTEM_MISALIGNED)
    path = _physical(tmp_path, "mis", trials=1)
    path.write_text(path.read_text().replace(str(SYSTEM), str(system)).replace('name = "dte_peak_um"',
                                                                              'name = "ste_pp_um"'))
    study = run_study(load_study_file(path))
    designs, _, _ = read_study_folder(tmp_path / "mis")
    baseline = designs[0]
    assert "offset_mm = 0.04" in baseline.pressure_map.attrs["misalignment"]
    ste = float(np.ptp(baseline.mesh["ste_um"]))
    assert ste == pytest.approx(study.user_attrs["baseline"]["metrics"]["ste_pp_um"], rel=1e-9)


def test_pruned_share_line():
    from bevelmod.cli.study import pruned_share
    line = pruned_share({"complete": 3, "pruned": 1, "fail": 2})
    assert line.startswith("trials: 3 complete, 1 pruned, 2 fail; pruned share 25 % of the 4 finished")
    assert "pruned share 0 % of the 0 finished" in pruned_share({})


@pytest.mark.parametrize("robust", [False, True], ids=["nominal", "robust"])
def test_a_baseline_that_does_not_converge_is_recorded_and_the_study_goes_on(tmp_path, monkeypatch, robust):
    """An unmodified pair with no periodic steady state (e.g. misaligned at part load) has no
    value: best.json says why, ``study show`` prints it, and the trials still run."""
    import bevelmod.optimise.pipeline as pipeline
    import bevelmod.optimise.run as run
    from bevelmod.errors import ConvergenceError
    real = pipeline.evaluate_design

    def no_baseline(spec, modifications, **kwargs):
        if not tuple(modifications):
            raise ConvergenceError("steady", "the sweep did not converge at 5000 rpm (1 of 9 speeds)")
        return real(spec, modifications, **kwargs)

    monkeypatch.setattr(pipeline, "evaluate_design", no_baseline)
    monkeypatch.setattr(run, "evaluate_design", no_baseline)
    path = _physical(tmp_path, "unconverged", trials=2, scenarios=SPREAD if robust else "")
    study = run_study(load_study_file(path))
    assert sum(t.state == optuna.trial.TrialState.COMPLETE for t in study.trials) == 2
    best = json.loads((tmp_path / "unconverged" / "best.json").read_text())
    assert "did not converge at 5000 rpm" in best["baseline"]["error"]
    assert best["baseline"]["metrics"] == {} and best["baseline"]["feasible"] is False
    if robust:
        assert best["baseline"]["error"].startswith("steady did not converge: scenario ")
