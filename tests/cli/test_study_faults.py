"""Faults while a study runs (issue 15, item 10): a kill while the outputs are written, two
processes starting the same new study at once, a full disk under the output folder."""

from __future__ import annotations

import errno
import json
import os
import sys
import threading
import time
from pathlib import Path

import optuna
import pandas as pd
import pytest

from bevelmod import InputError
from bevelmod.optimise import load_study_file, run_study

sys.path.insert(0, str(Path(__file__).parents[1] / "unit"))
import study_bowl  # noqa: E402
from _bad_input import assert_one_line_error, run_main  # noqa: E402
from study_bowl import bowl_plugin  # noqa: E402, F401 - the fixture, used by usefixtures

pytestmark = pytest.mark.usefixtures("bowl_plugin")


def _dead_pid() -> int:
    """The id of a process that has ended."""
    pid = os.fork()
    if pid == 0:
        os._exit(0)
    os.waitpid(pid, 0)
    return pid


def test_resume_clears_the_leftovers_of_a_kill_while_writing(tmp_path):
    spec = load_study_file(study_bowl.write_study(tmp_path, trials=3))
    run_study(spec)
    folder = tmp_path / "out"
    dead = folder / f".trials.parquet.{_dead_pid()}.k3x9q1.tmp"  # a writer killed mid-write
    legacy = folder / ".best.json.a1b2c3.tmp"  # the form before the writer's pid was in the name
    alive = folder / f".trials.csv.{os.getpid()}.z9z9z9.tmp"  # a live writer's: kept
    for path in (dead, legacy, alive):
        path.write_bytes(b"half")
    run_study(spec, trials=1)
    assert not dead.exists() and not legacy.exists() and alive.exists()
    assert len(pd.read_parquet(folder / "trials.parquet")) == 4


def test_convex_warm_start_is_enqueued_once_when_two_processes_start_together(tmp_path, monkeypatch):
    """Two starts of one new study at the same moment (threads holding separate storage
    connections and lock handles, as two processes would): one warm-start trial."""
    from bevelmod.optimise import convex, run

    def slow_params(spec):  # the convex step takes a while: the other start must wait
        time.sleep(0.5)
        return {"tpm.amount_um": 12.0, "tpm.start_u": 0.4}

    monkeypatch.setattr(convex, "warm_start_params", slow_params)
    spec = load_study_file(study_bowl.write_study(tmp_path, trials=2, extra='\n'))
    from dataclasses import replace
    spec = replace(spec, search=replace(spec.search, warm_start=("convex",)))
    folder = tmp_path / "out"
    folder.mkdir()
    url = spec.storage_url(folder)
    run.create_study(spec, storage=run.open_storage(url))

    def start():
        study = optuna.load_study(study_name=spec.name, storage=run.open_storage(url))
        run._warm_start(study, spec, folder)

    threads = [threading.Thread(target=start) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    trials = optuna.load_study(study_name=spec.name, storage=run.open_storage(url)).get_trials()
    assert [t.user_attrs.get("warm_start") for t in trials] == ["convex"]


def test_a_full_disk_ends_with_one_line_and_the_study_resumes(tmp_path, monkeypatch, capsys):
    path = study_bowl.write_study(tmp_path, trials=3)
    folder = tmp_path / "out"

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(pd.DataFrame, "to_parquet", full)
    code, out, err = run_main(["study", "run", path, "--no-report", "--quiet"], capsys)
    line = assert_one_line_error(code, err, (str(folder), "No space left on device", "run again"))
    assert "output folder" in line
    assert not list(folder.rglob("*.tmp")), "a half-written output was left behind"
    monkeypatch.undo()
    study_bowl.install()  # monkeypatch.undo() left the bowl plugin alone; keep it registered
    code, out, err = run_main(["study", "run", path, "--no-report", "--quiet"], capsys)
    assert code == 0, err
    frame = pd.read_parquet(folder / "trials.parquet")
    assert len(frame) == 3  # the three trials of the first run were kept: nothing re-ran
    assert json.loads((folder / "best.json").read_text())


def test_a_full_disk_in_the_api_is_an_input_error_naming_the_folder(tmp_path):
    from bevelmod._io import atomic_write_text

    def boom(tmp):
        raise OSError(errno.ENOSPC, "No space left on device")

    from bevelmod import _io
    with pytest.raises(InputError, match="No space left on device") as info:
        _io._atomic(tmp_path / "x.json", boom)
    assert info.value.value == str(tmp_path)
    assert not list(tmp_path.iterdir())
    assert atomic_write_text(tmp_path / "y.txt", "ok").read_text() == "ok"
