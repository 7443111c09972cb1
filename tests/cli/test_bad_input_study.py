"""Bad study files: each case through the CLI (``bevelmod study run``) and the API.

Exit code 2 and one stderr line naming the file, the field, the value and what is allowed,
before any trial runs; :func:`bevelmod.optimise.load_study_file` raises
:class:`bevelmod.InputError` with the same text. The base file is the shipped
``studies/min-dte-peak.toml`` with its comments stripped (paths made absolute).
"""

from __future__ import annotations

from pathlib import Path

import pytest
from _bad_input import Case, assert_input_error, assert_one_line_error, case_ids, edited, run_main, write

ROOT = Path(__file__).resolve().parents[2]

STUDY_TEXT = """name = "min-dte-peak"
description = "TPM amount and start minimising the DTE peak over 1000-6000 rpm (paper pair 2 rotor)"
system = "{system}"
output = "{output}"
[search]
sampler = "tpe"
trials = 40
seed = 1
startup_trials = 10
[conditions]
speed_range_rpm = [1000, 6000]
speeds = 51
coarse_speeds = 11
[analysis]
slices = 10
positions = 32
[[modifications]]
law = "tpm"
member = "both"
amount_um = { low = 0, high = 6 }
start_u = { low = 0.1, high = 0.9 }
[[objectives]]
name = "dte_peak_um"
[constraints]
contact_ratio_loaded = { min = 1.2 }
"""

CASES = [
    Case("malformed-toml", edits=(("trials = 40", "trials = 40 40"),), expect=("is not valid TOML",)),
    Case("zero-trials", edits=(("trials = 40", "trials = 0"),), expect=("search.trials", "0", ">= 1"), name="search.trials"),
    Case("negative-trials", edits=(("trials = 40", "trials = -5"),), expect=("search.trials", "-5"), name="search.trials"),
    Case("trials-as-string", edits=(("trials = 40", 'trials = "many"'),), expect=("search.trials", "must be an integer"),
         name="search.trials"),
    Case("seed-as-float", edits=(("seed = 1", "seed = 1.5"),), expect=("search.seed", "must be an integer"), name="search.seed"),
    Case("unknown-sampler", edits=(('sampler = "tpe"', 'sampler = "tpee"'),), expect=("search.sampler", "'tpee'", "did you mean 'tpe'"),
         name="search.sampler"),
    Case("misspelt-table", edits=(("[search]", "[serach]"),), expect=("serach", "did you mean 'search'"), name="serach"),
    Case("misspelt-key", edits=(("startup_trials = 10", "startup_trails = 10"),),
         expect=("search.startup_trails", "did you mean 'startup_trials'"), name="search.startup_trails"),
    Case("bounds-low-above-high", edits=(("amount_um = { low = 0, high = 6 }", "amount_um = { low = 5, high = 1 }"),),
         expect=("modifications[0].amount_um", "[5.0, 1.0]", "low <= high"), name="modifications[0].amount_um"),
    Case("bounds-beyond-law", edits=(("amount_um = { low = 0, high = 6 }", "amount_um = { low = 0, high = 500 }"),),
         expect=("modifications[0].amount_um", "500", "declared bounds"), name="modifications[0].amount_um"),
    Case("negative-relief-bound", edits=(("amount_um = { low = 0, high = 6 }", "amount_um = { low = -3, high = 6 }"),),
         expect=("modifications[0].amount_um", "-3", "declared bounds"), name="modifications[0].amount_um"),
    Case("unknown-law", edits=(('law = "tpm"', 'law = "tpx"'),), expect=("tpx", "unknown modification law", "did you mean 'tpm'")),
    Case("unknown-law-parameter", edits=(("start_u = { low = 0.1, high = 0.9 }", "start_uu = { low = 0.1, high = 0.9 }"),),
         expect=("start_uu", "did you mean 'start_u'")),
    Case("unknown-objective", edits=(('name = "dte_peak_um"', 'name = "dte_peek_um"'),),
         expect=("objectives[0].name", "'dte_peek_um'", "did you mean 'dte_peak_um'"), name="objectives[0].name"),
    Case("bad-direction", edits=(('name = "dte_peak_um"', 'name = "dte_peak_um"\ndirection = "minimise"'),),
         expect=("objectives[0].direction", "'minimise'", "did you mean 'minimize'"), name="objectives[0].direction"),
    Case("reversed-speed-range", edits=(("speed_range_rpm = [1000, 6000]", "speed_range_rpm = [6000, 1000]"),),
         expect=("conditions.speed_range_rpm", "6000"), name="conditions.speed_range_rpm"),
    Case("empty-speed-range", edits=(("speed_range_rpm = [1000, 6000]", "speed_range_rpm = [1000, 1000]"),),
         expect=("conditions.speed_range_rpm", "1000"), name="conditions.speed_range_rpm"),
    Case("negative-speed", edits=(("speed_range_rpm = [1000, 6000]", "speed_range_rpm = [-1000, 6000]"),),
         expect=("conditions.speed_range_rpm", "-1000"), name="conditions.speed_range_rpm"),
    Case("zero-speeds", edits=(("speeds = 51", "speeds = 0"),), expect=("conditions.speeds", "0"), name="conditions.speeds"),
    Case("zero-slices", edits=(("slices = 10", "slices = 0"),), expect=("analysis.slices", "0", ">= 2"), name="analysis.slices"),
    Case("unknown-constraint-metric", edits=(("contact_ratio_loaded = { min = 1.2 }", "contact_ratio_loded = { min = 1.2 }"),),
         expect=("contact_ratio_loded", "did you mean 'contact_ratio_loaded'")),
    Case("constraint-min-above-max", edits=(("contact_ratio_loaded = { min = 1.2 }", "contact_ratio_loaded = { min = 1.5, max = 1.2 }"),),
         expect=("constraints.contact_ratio_loaded", "1.5")),
    Case("missing-system", edits=(('system = "{system}"\n', ""),), expect=("system", "is required"), name="system"),
    Case("system-file-does-not-exist", edits=(('system = "{system}"', 'system = "no-such-system.toml"'),),
         expect=("no-such-system.toml",)),
    Case("no-objectives", edits=(('[[objectives]]\nname = "dte_peak_um"\n', ""),), expect=("objectives",)),
    Case("name-with-spaces", edits=(('name = "min-dte-peak"', 'name = "min dte peak"'),), expect=("name", "'min dte peak'"),
         name="name"),
    # -- NaN and overflow inside arrays, values silently changed (issue 15) ----------------
    Case("nan-in-torques", edits=(("speeds = 51", "speeds = 51\ntorques_Nm = [10, nan]"),),
         expect=("conditions.torques_Nm[1]", "nan", "finite"), name="conditions.torques_Nm[1]"),
    Case("inf-in-speed-range", edits=(("speed_range_rpm = [1000, 6000]", "speed_range_rpm = [1000, inf]"),),
         expect=("conditions.speed_range_rpm[1]", "inf"), name="conditions.speed_range_rpm"),
    Case("huge-integer-torque", edits=(("speeds = 51", "speeds = 51\ntorques_Nm = [" + "9" * 400 + "]"),),
         expect=("conditions.torques_Nm[0]", "too large for a float"), name="conditions.torques_Nm[0]"),
    Case("step-beyond-range", edits=(("amount_um = { low = 0, high = 6 }", "amount_um = { low = 0, high = 6, step = 10 }"),),
         expect=("amount_um.step", "10", "at most high - low = 6"), name="amount_um.step"),
    Case("step-with-log", edits=(("amount_um = { low = 0, high = 6 }",
                                  "amount_um = { low = 0.1, high = 6, step = 1, log = true }"),),
         expect=("amount_um.step", "log"), name="amount_um.step"),
    Case("grid-that-never-starts", edits=(('sampler = "tpe"', 'sampler = "grid"\ngrid_points = 1000'),),
         expect=("search.grid_points", "1000", "1e+06 designs", "at most 100000"), name="search.grid_points"),
    Case("warm-start-unknown", edits=(("seed = 1", 'seed = 1\nwarm_start = "statik"'),),
         expect=("search.warm_start", "'statik'", "'convex', 'static'", "did you mean 'static'"),
         name="search.warm_start"),
    Case("warm-start-repeated", edits=(("seed = 1", 'seed = 1\nwarm_start = ["convex", "convex"]'),),
         expect=("search.warm_start", "['convex', 'convex']", "array of distinct steps"), name="search.warm_start"),
    Case("warm-start-empty-array", edits=(("seed = 1", "seed = 1\nwarm_start = []"),),
         expect=("search.warm_start", "[]", "array of distinct steps"), name="search.warm_start"),
    Case("warm-start-none-in-array", edits=(("seed = 1", 'seed = 1\nwarm_start = ["none", "static"]'),),
         expect=("search.warm_start", "['none', 'static']", "array of distinct steps"), name="search.warm_start"),
    Case("warm-start-number-in-array", edits=(("seed = 1", 'seed = 1\nwarm_start = ["static", 1]'),),
         expect=("search.warm_start", "['static', 1]", "array of distinct steps"), name="search.warm_start"),
    Case("warm-start-none-alone-in-array", edits=(("seed = 1", 'seed = 1\nwarm_start = ["none"]'),),
         expect=("search.warm_start", "['none']", "array of distinct steps"), name="search.warm_start"),
    Case("warm-start-misspelt-in-array", edits=(("seed = 1", 'seed = 1\nwarm_start = ["convex", "statc"]'),),
         expect=("search.warm_start", "did you mean 'static'"), name="search.warm_start"),
    Case("warm-start-a-number", edits=(("seed = 1", "seed = 1\nwarm_start = 3"),),
         expect=("search.warm_start", "3", "'none', 'convex', 'static' or an array"), name="search.warm_start"),
    Case("static-trials-too-few", edits=(("seed = 1", "seed = 1\nstatic_trials = 3"),),
         expect=("search.static_trials", "3", ">= 4"), name="search.static_trials"),
    Case("static-trials-too-many", edits=(("seed = 1", "seed = 1\nstatic_trials = 1001"),),
         expect=("search.static_trials", "1001", "<= 1000"), name="search.static_trials"),
    Case("seed-beyond-range", edits=(("seed = 1", "seed = 4294967296"),),
         expect=("search.seed", "4294967296", "<= 4294967295"), name="search.seed"),
    Case("empty-output", edits=(('output = "{output}"', 'output = ""'),), expect=("output", "is empty"),
         name="output"),
]


def _study_file(tmp_path: Path, case: Case) -> Path:
    text = edited(STUDY_TEXT, case).replace("{system}", str(ROOT / "studies" / "systems" / "paper-rotor.toml"))
    return write(tmp_path, "study.toml", text.replace("{output}", str(tmp_path / "out")))


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_bad_study_file_cli(case, tmp_path, capsys):
    path = _study_file(tmp_path, case)
    code, out, err = run_main(["study", "run", path, "--quiet", "--no-report"], capsys)
    line = assert_one_line_error(code, err, case.expect)
    assert str(tmp_path) in line, "the message names the file"
    assert not (tmp_path / "out" / "trials.csv").exists(), "no trial ran"


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_bad_study_file_api(case, tmp_path):
    from bevelmod.optimise import load_study_file

    path = _study_file(tmp_path, case)
    assert_input_error(lambda: load_study_file(path), case.expect, case.name)


def test_base_study_file_is_valid(tmp_path):
    from bevelmod.optimise import load_study_file

    spec = load_study_file(_study_file(tmp_path, Case("none")))
    assert spec.search.trials == 40 and [p.name for p in spec.free] == ["tpm.amount_um", "tpm.start_u"]
