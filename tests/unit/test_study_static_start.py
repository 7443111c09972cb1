"""The static design step (``[search] warm_start = "static"``): the lowest loaded STE under
the study's mesh constraints over its scenarios, enqueued as a trial.

Checked: only the constraints that need no sweep take part (the loaded contact's and the
modes'); the design it returns
satisfies them in every scenario where the uncrowned designs (the unmodified pair and the
convex step's relief) do not; the same seed gives the same design; an impossible constraint
enqueues nothing; ``warm_start = ["convex", "static"]`` enqueues both, in order, and
best.json, ``study show`` and the dashboard name each.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import optuna
import pytest

from bevelmod.optimise import load_study_file, run_study, warm_start_params
from bevelmod.optimise.robust import RobustEvaluator
from bevelmod.optimise.scenarios import draw_scenarios
from bevelmod.optimise.static_start import WarmStartWarning, proxy_spec, static_constraints, static_start_params

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from _scenario_text import load_cases  # noqa: E402

optuna.logging.set_verbosity(optuna.logging.WARNING)
ROOT = Path(__file__).resolve().parents[2]

#: pair 2 in the paper rotor at a coarse resolution, TPM + LCR free, the mounting errors of
#: studies/robust-crowning.toml over two loads (2 Sobol points each)
STUDY = """\
name = "static"
system = "{system}"
output = "{output}"
[search]
sampler = "random"
trials = {trials}
seed = 3
static_trials = 16
warm_start = {warm}
[conditions]
speed_range_rpm = [2000, 6000]
operating_speeds_rpm = [2800]
speeds = 5
[analysis]
slices = 6
positions = 16
[[modifications]]
law = "tpm"
member = "both"
amount_um = {{ low = 0, high = 6 }}
start_u = {{ low = 0.1, high = 0.9 }}
[[modifications]]
law = "lcr"
member = "both"
amount_um = {{ low = 0, high = 30 }}
offset = {{ low = -0.5, high = 0.5 }}
[[objectives]]
name = "dte_peak_um"
[constraints]
pattern_centre_xi = {{ min = -0.5, max = 0.5 }}
edge_load_fraction = {{ max = {edge} }}
resonance_margin_pct = {{ min = 1 }}
dynamic_factor_max = {{ max = 10 }}
"""
#: its scenarios
SCENARIOS = load_cases((5, 0.4), (20, 0.6)) + """\
[scenarios.misalignment]
offset_mm = { low = -0.025, high = 0.025 }
pinion_axial_mm = { low = -0.075, high = 0.075 }
gear_axial_mm = { low = -0.038, high = 0.038 }
samples = 2
"""


def study(tmp_path: Path, *, warm: str = '"static"', edge: float = 0.05, trials: int = 2):
    path = tmp_path / "static.toml"
    path.write_text(STUDY.format(system=ROOT / "studies" / "systems" / "paper-rotor.toml",
                                 output=tmp_path / "out", trials=trials, warm=warm, edge=edge) + SCENARIOS)
    return load_study_file(path)


def _proxy_records(spec, params):
    proxy = proxy_spec(spec)
    return proxy, RobustEvaluator(proxy, draw_scenarios(spec.scenarios)).evaluate(params)


def _feasible_everywhere(spec, params) -> bool:
    proxy, records = _proxy_records(spec, params)
    return all(b.violation(r[b.metric]) <= 0.0 for b in proxy.constraints for r in records)


@pytest.fixture(scope="module")
def spec(tmp_path_factory):
    return study(tmp_path_factory.mktemp("static"))


def test_only_the_constraints_without_a_sweep_take_part(spec):
    assert [b.metric for b in spec.constraints] == ["pattern_centre_xi", "edge_load_fraction", "resonance_margin_pct",
                                                    "dynamic_factor_max"]
    assert [b.metric for b in static_constraints(spec)] == ["pattern_centre_xi", "edge_load_fraction",
                                                            "resonance_margin_pct"]
    proxy = proxy_spec(spec)
    assert [(o.name, o.aggregate) for o in proxy.objectives] == [("ste_pp_um", "mean")]
    assert proxy.needs() == "modal" and proxy.free == spec.free


def test_the_static_design_is_feasible_where_the_uncrowned_ones_are_not(spec):
    params = static_start_params(spec, draw_scenarios(spec.scenarios))
    assert set(params) == {p.name for p in spec.free}
    assert all(p.low <= params[p.name] <= p.high for p in spec.free)
    assert _feasible_everywhere(spec, params)
    assert params["lcr.amount_um"] > 0.0
    unmodified = {p.name: 0.0 for p in spec.free}
    convex = {**unmodified, **warm_start_params(spec)}
    assert not _feasible_everywhere(spec, unmodified)
    assert not _feasible_everywhere(spec, convex)
    # the same seed, the same design
    assert static_start_params(spec, draw_scenarios(spec.scenarios)) == params


def test_an_impossible_constraint_enqueues_nothing(tmp_path):
    spec = study(tmp_path, edge=-0.5, trials=1)  # no design puts a negative share on the ends
    with pytest.warns(WarmStartWarning, match="no design meeting the constraints .*edge_load_fraction"):
        assert static_start_params(spec, draw_scenarios(spec.scenarios)) == {}
    with pytest.warns(WarmStartWarning):
        found = run_study(spec, outputs=False, quiet=True)
    assert "warm_start" not in found.trials[0].user_attrs


def test_both_steps_are_enqueued_in_order_and_reported(tmp_path, capsys):
    from bevelmod.cli import main
    spec = study(tmp_path, warm='["convex", "static"]', trials=3)
    found = run_study(spec, quiet=True)
    first, second = found.trials[:2]
    assert first.user_attrs["warm_start"] == "convex" and second.user_attrs["warm_start"] == "static"
    assert first.params == pytest.approx(warm_start_params(spec))
    assert second.params == pytest.approx(static_start_params(spec, draw_scenarios(spec.scenarios)))
    assert second.user_attrs["feasible"] == all(v <= 0.0 for v in second.constraints.values())
    best = json.loads((tmp_path / "out" / "best.json").read_text())
    assert [(d["step"], d["trial"], d["label"]) for d in best["warm_starts"]] == \
        [("convex", 0, "warm-start"), ("static", 1, "warm-start")]
    assert best["warm_start"]["trial"] == 0
    resolved = json.loads((tmp_path / "out" / "study.json").read_text())
    assert resolved["warm_start"] == ["convex", "static"] and resolved["static_trials"] == 16
    assert best["warm_starts"][1]["metrics"]["dte_peak_um"] == pytest.approx(second.value, rel=1e-12)
    assert main(["study", "show", str(tmp_path / "out")]) == 0
    shown = capsys.readouterr().out
    assert "warm-start convex (trial 0)" in shown and "warm-start static (trial 1)" in shown
    from bevelmod.report.study import read_study_folder
    _, result, _ = read_study_folder(tmp_path / "out", mesh=False)
    assert [d.label for d in result.references][:2] == ["warm-start convex (trial 0)", "warm-start static (trial 1)"]
