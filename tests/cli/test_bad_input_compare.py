"""Bad ``[[compare]]`` tables: exit 2, one line naming the file, the key, the value and what
is allowed, nothing written (not even the output folder)."""

from __future__ import annotations


import pytest
from _bad_input import Case, assert_bad_study, case_ids, study_file
from test_bad_input_study import STUDY_TEXT

COMPARE_TEXT = STUDY_TEXT.replace("""[[objectives]]""", """[[modifications]]
law = "lcr"
amount_um = { low = 0, high = 20 }
offset = { low = -0.3, high = 0.3 }
[[objectives]]""") + """[[compare]]
label = "min-dte-peak best"
note = "best of min-dte-peak, no crown"
params = { "tpm.amount_um" = 1.571, "tpm.start_u" = 0.4, "lcr.amount_um" = 0 }
"""

CASES = [
    Case("reserved-label", edits=(('label = "min-dte-peak best"', 'label = "baseline"'),),
         expect=("compare[0].label", "'baseline'", "warm-start ... or trial-N"), name="compare[0].label"),
    Case("warm-start-label", edits=(('label = "min-dte-peak best"', 'label = "warm-start static (trial 0)"'),),
         expect=("compare[0].label", "'warm-start static (trial 0)'", "warm-start ..."), name="compare[0].label"),
    Case("trial-label", edits=(('label = "min-dte-peak best"', 'label = "trial-12"'),),
         expect=("compare[0].label", "'trial-12'", "trial-N"), name="compare[0].label"),
    Case("empty-label", edits=(('label = "min-dte-peak best"', 'label = ""'),),
         expect=("compare[0].label", "printable characters"), name="compare[0].label"),
    Case("label-twice", edits=(("params = {", 'params = { "tpm.amount_um" = 1, "tpm.start_u" = 0.5 }\n'
                                "[[compare]]\nlabel = \"min-dte-peak best\"\nparams = {"),),
         expect=("compare[1].label", "used twice"), name="compare[1].label"),
    Case("missing-label", edits=(('label = "min-dte-peak best"', ""),), expect=("compare[0].label",),
         name="compare[0].label"),
    Case("missing-params", edits=(('params = { "tpm.amount_um" = 1.571, "tpm.start_u" = 0.4, "lcr.amount_um" = 0 }',
                                   ""),), expect=("compare[0].params",), name="compare[0].params"),
    Case("missing-free-parameter-without-default", edits=(('"tpm.start_u" = 0.4, ', ""),),
         expect=("compare[0].params.tpm.start_u", "(missing)", "[0.1, 0.9]", "no default"),
         name="compare[0].params.tpm.start_u"),
    Case("default-outside-bounds", edits=(("offset = { low = -0.3, high = 0.3 }", "offset = { low = 0.1, high = 0.3 }"),),
         expect=("compare[0].params.lcr.offset", "default 0 is outside"), name="compare[0].params.lcr.offset"),
    Case("value-above-bound", edits=(('"tpm.amount_um" = 1.571', '"tpm.amount_um" = 7'),),
         expect=("compare[0].params.tpm.amount_um", "7", "<= 6"), name="compare[0].params.tpm.amount_um"),
    Case("value-below-bound", edits=(('"tpm.start_u" = 0.4', '"tpm.start_u" = 0.05'),),
         expect=("compare[0].params.tpm.start_u", "0.05", ">= 0.1"), name="compare[0].params.tpm.start_u"),
    Case("value-as-string", edits=(('"tpm.start_u" = 0.4', '"tpm.start_u" = "mid"'),),
         expect=("compare[0].params.tpm.start_u", "'mid'", "must be a number"), name="compare[0].params.tpm.start_u"),
    Case("not-a-free-parameter", edits=(('"lcr.amount_um" = 0', '"lcr.amount" = 0'),),
         expect=("compare[0].params.lcr.amount", "not a free parameter", "did you mean 'lcr.amount_um'"),
         name="compare[0].params.lcr.amount"),
    Case("note-as-number", edits=(('note = "best of min-dte-peak, no crown"', "note = 3"),),
         expect=("compare[0].note", "3", "must be a string"), name="compare[0].note"),
    Case("misspelt-key", edits=(("note = ", "notes = "),), expect=("compare[0].notes", "did you mean 'note'"),
         name="compare[0].notes"),
    Case("params-not-a-table", edits=(('params = { "tpm.amount_um" = 1.571, "tpm.start_u" = 0.4, "lcr.amount_um" = 0 }',
                                       "params = [1.571, 0.4]"),),
         expect=("compare[0].params", "must be a table"), name="compare[0].params"),
]


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_bad_compare(case, tmp_path, capsys):
    assert_bad_study(tmp_path, COMPARE_TEXT, case, capsys)


def test_base_compare_file_is_valid(tmp_path):
    """The base file: the missing lcr.offset takes the lcr law's default 0."""
    from bevelmod.optimise import load_study_file

    (design,) = load_study_file(study_file(tmp_path, COMPARE_TEXT, Case("none"))).compare
    assert design.label == "min-dte-peak best" and design.note == "best of min-dte-peak, no crown"
    assert design.params == {"tpm.amount_um": 1.571, "tpm.start_u": 0.4, "lcr.amount_um": 0.0, "lcr.offset": 0.0}
