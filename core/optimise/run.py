"""Running a study with optuna: storage, resume, workers, pruning, constraints.

Storage is optuna's RDB storage (a SQLite file in the output folder by default, any
SQLAlchemy URL otherwise) with a heartbeat: a trial whose worker stops beating for three
intervals is marked ``FAIL`` by the next worker and retried once with the same parameters
(:class:`optuna.storages.RetryHeartbeatStaleTrialCallback`). A worker on this machine that was
killed is noticed at once: its ``RUNNING`` trials (user attribute ``worker`` =
``host:pid``) are marked ``FAIL`` with a ``fail_reason`` and retried when the study is run
again. Completed trials live in the storage, so nothing completed is ever lost.

``--workers N`` forks N processes that share the storage; they split the requested
trials between them, so the study ends with exactly the requested count. A trial that
raises a :class:`bevelmod.BevelmodError` (a plugin error, a solver that did not converge)
is marked ``FAIL`` with its reason, and the study goes on.
"""

from __future__ import annotations

import errno
import multiprocessing
import os
import socket
import sys
import time
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path

import optuna
from optuna.trial import TrialState

from ..limits import check_resolution
from .._io import check_integer, check_writable_dir, clear_leftovers, file_lock, output_error, pid_alive
from ..errors import BevelmodError, ConvergenceError, InputError
from .objectives import objective_registry
from .pipeline import MESH_METRICS, evaluate_design, objective_values
from .samplers import make_pruner, make_sampler, trial_seed, uses_coarse_sweep
from .spec import StudySpec

__all__ = ["FINISHED", "TrialObjective", "create_study", "open_storage", "recover_interrupted", "run_study"]

#: trial states that count towards a study's trial total
FINISHED = (TrialState.COMPLETE, TrialState.PRUNED)


def _worker_id() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"


#: PostgreSQL drivers SQLAlchemy knows, in order of preference: (module, URL dialect+driver)
POSTGRES_DRIVERS = (("psycopg", "postgresql+psycopg"), ("psycopg2", "postgresql+psycopg2"))


def with_installed_driver(url: str) -> str:
    """``url`` with the installed PostgreSQL driver named when it names none.

    SQLAlchemy 2.x reads a bare ``postgresql://user@host/db`` (the documented form) as
    psycopg 3 (2.1) or psycopg2 (2.0); this picks whichever of the two is installed, so the
    documented URL works with either. Other URLs are returned unchanged.
    """
    scheme, sep, rest = url.partition("://")
    if not sep or scheme not in ("postgresql", "postgres"):
        return url
    import importlib.util
    for module, dialect in POSTGRES_DRIVERS:
        if importlib.util.find_spec(module) is not None:
            return f"{dialect}://{rest}"
    raise InputError("--storage", url, "needs a PostgreSQL driver: pip install 'psycopg[binary]' "
                                       "(or psycopg2-binary, the test extra's)")


def open_storage(url: str, heartbeat: float = 10.0) -> optuna.storages.RDBStorage:
    """Optuna's RDB storage at ``url`` with heartbeat and retry of failed (stale) trials
    (a bare ``postgresql://`` URL uses the installed driver, :func:`with_installed_driver`)."""
    url = with_installed_driver(url)
    engine_kwargs = _sqlite_engine_kwargs(url) if url.startswith("sqlite") else {"pool_pre_ping": True}
    interval = max(1, int(round(heartbeat)))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            return optuna.storages.RDBStorage(
                url, engine_kwargs=engine_kwargs, heartbeat_interval=interval, grace_period=3 * interval,
                heartbeat_stale_trial_callback=optuna.storages.RetryHeartbeatStaleTrialCallback(max_retry=1))
    except Exception as exc:  # noqa: BLE001 - sqlalchemy/driver errors of a bad URL or server
        raise InputError("--storage", url, f"cannot open the storage ({type(exc).__name__}: "
                         f"{str(exc).splitlines()[0] if str(exc) else ''})") from None


def _sqlite_engine_kwargs(url: str) -> dict:
    """SQLite in WAL mode with ``synchronous=NORMAL``: readers never block the writer, and a
    commit survives a killed process (not a power cut) without an fsync per trial attribute."""
    import sqlite3
    path = url.split(":///", 1)[1] if ":///" in url else ""

    def connect():
        connection = sqlite3.connect(path, timeout=120, check_same_thread=False)
        connection.execute("PRAGMA journal_mode=WAL")
        connection.execute("PRAGMA synchronous=NORMAL")
        return connection

    return {"creator": connect} if path and path != ":memory:" else {"connect_args": {"timeout": 120}}


def _space(spec: StudySpec) -> dict:
    """What must not change between two runs on one storage (else the trials mix)."""
    return {"params": [[p.name, p.low, p.high, p.step, p.log] for p in spec.free],
            "objectives": [[o.name, o.direction] for o in spec.objectives]}


def create_study(spec: StudySpec, *, storage=None, out: Path | None = None,
                 seed: int | None = None) -> optuna.Study:
    """Create (or load, to resume) the optuna study of ``spec`` in its storage.

    Returns the native :class:`optuna.Study`: use it as any optuna study
    (``study.trials_dataframe()``, ``study.best_trial``, ``study.optimize(...)``).
    """
    url = storage if isinstance(storage, str) else spec.storage_url(out)
    rdb = storage if isinstance(storage, optuna.storages.BaseStorage) else open_storage(url, spec.heartbeat)
    seed = spec.search.seed if seed is None else seed
    try:
        study = optuna.create_study(
            study_name=spec.name, storage=rdb, directions=spec.directions, load_if_exists=True,
            sampler=make_sampler(spec, trial_seed(seed, 0)), pruner=make_pruner(spec))
    except InputError:
        raise
    except ValueError as exc:  # e.g. directions differ from the stored study
        raise InputError("study", spec.name, f"the storage {url} holds a different study of this "
                                             f"name ({exc}); use another --out or --storage") from None
    stored = study.user_attrs.get("search_space")
    if stored is None:
        study.set_user_attr("search_space", _space(spec))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            study.set_metric_names([o.name for o in spec.objectives])
    elif stored != _space(spec):
        raise InputError("study", spec.name, f"the storage {url} holds this study with other free "
                         f"parameters or objectives ({stored}); use another --out or --storage")
    return study


def recover_interrupted(study: optuna.Study) -> list[int]:
    """Mark ``FAIL`` the running trials of dead workers on this machine; retry each once.

    Returns the numbers of the trials marked. Workers on other machines are left to the
    storage heartbeat.
    """
    host = socket.gethostname()
    storage = study._storage
    marked = []
    for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        worker = str(t.user_attrs.get("worker", ""))
        whost, _, pid = worker.rpartition(":")
        if whost != host or not pid.isdigit() or pid_alive(int(pid)):
            continue
        try:
            storage.set_trial_user_attr(t._trial_id, "fail_reason", f"interrupted: worker {worker} stopped")
            if not storage.set_trial_state_values(t._trial_id, state=TrialState.FAIL):
                continue
        except optuna.exceptions.UpdateFinishedTrialError:
            continue  # another process got there first
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            optuna.storages.RetryHeartbeatStaleTrialCallback(max_retry=1)(study, storage.get_trial(t._trial_id))
        marked.append(t.number)
    return marked


class TrialObjective:
    """The function optuna calls per trial: suggest, evaluate, record, constrain.

    Every metric becomes a user attribute (``trial.user_attrs["dte_peak_um"]``), so
    ``study.trials_dataframe()`` holds the engineering results of each trial; each
    constraint is given to optuna with :meth:`optuna.trial.Trial.set_constraint` (feasible
    when <= 0) and recorded as ``violation_<metric>``.
    """

    def __init__(self, spec: StudySpec, scenarios=None):
        self.spec = spec
        self.coarse = uses_coarse_sweep(spec)
        self.registry = objective_registry()
        self.objectives = [self.registry.get(o.name) for o in spec.objectives]
        self.robust = None
        if spec.scenarios is not None:  # a robust study: the scenario set of the storage
            from .robust import RobustEvaluator
            self.robust = RobustEvaluator(spec, scenarios)

    def __call__(self, trial: optuna.Trial):
        spec = self.spec
        trial.set_user_attr("worker", _worker_id())
        if trial.user_attrs.get("fail_reason"):
            trial.set_user_attr("fail_reason", None)  # a retry inherits its original's attributes
        params = {p.name: trial.suggest_float(p.name, p.low, p.high, step=p.step, log=p.log)
                  for p in spec.free}
        from .memo import find_evaluated, replay
        evaluated = find_evaluated(trial.study, params, trial.number)
        if evaluated is not None:
            return replay(trial, evaluated, spec.multi_objective)
        try:
            evaluate = self._nominal if self.robust is None else self._robust
            recorded, values, constrained = evaluate(trial, params)
        except BevelmodError as exc:
            trial.set_user_attr("fail_reason", str(exc))
            raise
        except KeyboardInterrupt:
            trial.set_user_attr("fail_reason", "interrupted (Ctrl-C)")
            raise
        for key, value in recorded.items():
            trial.set_user_attr(key, value)
        feasible = True
        for bound in spec.constraints:
            violation = bound.violation(constrained[bound.metric])
            trial.set_constraint(bound.metric, violation)
            trial.set_user_attr(f"violation_{bound.metric}", violation)
            feasible &= violation <= 0.0
        trial.set_user_attr("feasible", feasible)
        return values if spec.multi_objective else values[0]

    def _nominal(self, trial: optuna.Trial, params: dict):
        """One design at the study's conditions: (metrics to record, objective values,
        constrained metrics); a coarse sweep first when pruning uses one."""
        spec = self.spec
        modifications = spec.modifications_for(params)
        previous = None
        if self.coarse:
            previous = evaluate_design(spec, modifications, fidelity="coarse")
            bound = self.objectives[0].value({**params, **previous.metrics}, spec)
            trial.set_user_attr(f"coarse_{self.objectives[0].name}", bound)
            trial.report(bound, step=0)
            if trial.should_prune():
                for key, value in previous.metrics.items():  # the mesh is final already
                    if key in MESH_METRICS:
                        trial.set_user_attr(key, value)
                raise optuna.TrialPruned(f"coarse {self.objectives[0].name} = {bound:.6g} cannot beat the best")
        result = evaluate_design(spec, modifications, fidelity="fine", previous=previous)
        from .compare import nominal_summary
        return nominal_summary(spec, params, result.metrics)

    def _robust(self, trial: optuna.Trial, params: dict):
        """A robust study's trial: the scenarios as a batch, pruned on the coarse sweeps of
        the worst scenarios first (:mod:`bevelmod.optimise.robust`)."""
        evaluator = self.robust
        order = None
        if self.coarse:
            try:
                reference = trial.study.best_trial.user_attrs.get("scenario_metrics")
            except ValueError:  # no complete, feasible trial yet: the baseline's order
                reference = trial.study.user_attrs.get("baseline", {}).get("scenarios")
            order = evaluator.order(reference)
        name = f"coarse_{self.objectives[0].name}"

        def on_bound(bound: float, step: int) -> bool:
            trial.set_user_attr(name, bound)
            trial.report(bound, step=step)
            if trial.should_prune():
                trial.set_user_attr("scenarios_swept", step + 1)
                raise optuna.TrialPruned(f"{name} = {bound:.6g} over the {step + 1} worst scenarios "
                                         "cannot beat the best")
            return False

        records = evaluator.evaluate(params, coarse_order=order, on_bound=on_bound)
        recorded, values, constrained = evaluator.summarise(records)
        recorded.update({"scenario_metrics": records, "scenarios_evaluated": evaluator.distinct})
        return recorded, values, constrained


def _counts(study: optuna.Study) -> int:
    return len(study.get_trials(deepcopy=False, states=FINISHED))


def _ensure_baseline(study: optuna.Study, spec: StudySpec) -> dict:
    """The unmodified design's metrics, computed once and kept as a study user attribute
    (over the scenario set for a robust study, its per-scenario records in ``scenarios``),
    and the ``[[compare]]`` designs beside it (:func:`bevelmod.optimise.compare.ensure_compare`)."""
    scenarios = None
    if spec.scenarios is not None:
        from .robust import scenario_set
        scenarios = scenario_set(study, spec)
    if "baseline" not in study.user_attrs and spec.scenarios is not None:
        from .robust import robust_baseline
        study.set_user_attr("baseline", robust_baseline(spec, scenarios))
    if spec.compare:
        from .compare import ensure_compare
        ensure_compare(study, spec, scenarios)
    if "baseline" not in study.user_attrs:
        try:
            result = evaluate_design(spec, (), fidelity="fine")
        except ConvergenceError as exc:  # the unmodified pair has no value (a trial would fail)
            study.set_user_attr("baseline", {"metrics": {}, "values": None, "error": str(exc)})
            return study.user_attrs["baseline"]
        try:
            values = objective_values(spec, dict(result.metrics))
        except (BevelmodError, KeyError):
            values = None
        study.set_user_attr("baseline", {"metrics": result.metrics, "values": values})
    return study.user_attrs["baseline"]


def _warm_start(study: optuna.Study, spec: StudySpec, folder: Path) -> None:
    """Enqueue the results of the design steps of ``[search] warm_start`` as the first trials,
    in order (new studies only): the convex step (:mod:`.convex`), the static step
    (:mod:`.static_start`, over the study's scenario set).

    Once per study: the check and the enqueue hold a lock in the output folder, so two
    processes started at once on the same new study do not both enqueue them.
    """
    if not spec.search.warm_start:
        return
    with file_lock(folder / ".warm-start.lock"):
        if study.get_trials(deepcopy=False):
            return
        for step in spec.search.warm_start:
            if step == "convex":
                from .convex import warm_start_params
                params = warm_start_params(spec)
            else:
                from .static_start import static_start_params
                scenarios = None
                if spec.scenarios is not None:
                    from .robust import scenario_set
                    scenarios = scenario_set(study, spec)
                params = static_start_params(spec, scenarios)
            if params:
                study.enqueue_trial(params, user_attrs={"warm_start": step})


def _grid_exhausted(study: optuna.Study) -> bool:
    sampler = study.sampler
    return isinstance(sampler, optuna.samplers.GridSampler) and sampler.is_exhausted(study)


def _work(spec: StudySpec, storage, count: int, worker: int, parallel: bool, on_trial=None) -> None:
    """One worker: run ``count`` trials of the study in ``storage`` (a URL or an open RDB
    storage), one freshly seeded sampler each."""
    if isinstance(storage, str):
        storage = open_storage(storage, spec.heartbeat)
    study = optuna.load_study(study_name=spec.name, storage=storage, pruner=make_pruner(spec))
    scenarios = None
    if spec.scenarios is not None:
        from .robust import scenario_set
        scenarios = scenario_set(study, spec)
    objective = TrialObjective(spec, scenarios)
    from ..rotor.dynamics.resolution import once_per_run
    with once_per_run():  # a resolution warning once per study (per forked worker), not per trial
        for _ in range(count):
            history = len(study.get_trials(deepcopy=False))
            study.sampler = make_sampler(spec, trial_seed(spec.search.seed, history, worker), parallel=parallel)
            if _grid_exhausted(study):
                break
            study.optimize(objective, n_trials=1, catch=(BevelmodError,), gc_after_trial=False)
            if on_trial is not None:
                on_trial(study)


def _worker_main(spec, url, count, worker, parallel) -> None:  # pragma: no cover - in a child process
    try:
        _work(spec, url, count, worker, parallel)
    except KeyboardInterrupt:
        sys.exit(130)


def run_study(spec: StudySpec, *, trials: int | None = None, workers: int = 1, storage: str | None = None,
              out: str | os.PathLike | None = None, seed: int | None = None, quiet: bool = True,
              outputs: bool = True) -> optuna.Study:
    """Run (or resume) a study and write its outputs; return the native :class:`optuna.Study`.

    A study without search (``[[cases]]``) evaluates its cases instead
    (:func:`bevelmod.optimise.cases.run_cases`) and returns None.

    Parameters
    ----------
    trials
        Trials to add (as optuna's ``n_trials``); None: run until the study holds
        ``spec.search.trials`` finished (complete or pruned) trials.
    workers
        Processes sharing the storage (forked on POSIX; each runs its share of the trials).
    storage
        Database URL overriding the study file's (default: ``study.db`` in the output folder).
    out
        Output folder overriding the study file's.
    seed
        Sampler seed overriding the study file's.
    quiet
        No progress bar (it is also off when stdout/stderr are not terminals).
    outputs
        Write trials.csv/parquet, best.json and the sweeps when done (see :mod:`.outputs`).
    """
    if out is not None:
        if not os.fspath(out).strip():
            raise InputError("--out", os.fspath(out), "is empty: name an output folder")
        spec = replace(spec, output=Path(out))
    if storage is not None:
        spec = replace(spec, storage=storage)
    if seed is not None:
        spec = replace(spec, search=replace(spec.search, seed=seed))
    if trials is not None:
        check_integer("trials", trials, 1)
    workers = check_resolution("workers", workers)
    if spec.cases:
        from .cases import run_cases
        run_cases(spec, spec.output, quiet=quiet)
        return None
    if spec.scenarios is not None:  # a scenario this build cannot evaluate: stop before writing
        from .robust import check_scenario_inputs
        check_scenario_inputs(spec)
    from ..rotor.dynamics.resolution import once_per_run
    with once_per_run():  # the trials and the outputs' re-evaluations warn once
        return _run_study(spec, workers, trials, quiet, outputs)


def _run_study(spec: StudySpec, workers: int, trials: int | None, quiet: bool, outputs: bool) -> optuna.Study:
    """:func:`run_study` after its overrides and the cases branch: the checked, writable
    output folder, its leftovers cleared, a full disk reported in one line."""
    from .outputs import OUTPUT_FILES
    folder = check_writable_dir(spec.output, "output", files=OUTPUT_FILES)
    clear_leftovers(folder)  # the half-written outputs of a run killed while writing them
    with _full_disk(folder):
        return _run(spec, folder, trials, workers, quiet, outputs)


#: errno of a write that failed for lack of room (or of a read-only folder)
_DISK_ERRNOS = (errno.ENOSPC, errno.EDQUOT, errno.EROFS)


@contextmanager
def _full_disk(folder: Path) -> Iterator[None]:
    """A full disk (the outputs or the SQLite storage) as one line naming ``folder``.

    Completed trials are committed to the storage one by one, so the study resumes once
    there is room again.
    """
    try:
        yield
    except OSError as exc:
        if exc.errno not in _DISK_ERRNOS:
            raise
        raise output_error(folder, exc) from None
    except (optuna.exceptions.StorageInternalError, _sqlalchemy_operational_error()) as exc:
        text = str(exc).lower()
        if "full" not in text and "no space" not in text:
            raise
        raise output_error(folder, OSError(errno.ENOSPC, "the storage's disk is full")) from None


def _sqlalchemy_operational_error() -> type:
    from sqlalchemy.exc import OperationalError
    return OperationalError


def _run(spec: StudySpec, folder: Path, trials: int | None, workers: int, quiet: bool,
         outputs: bool) -> optuna.Study:
    """:func:`run_study` in its checked, writable output ``folder``."""
    url = spec.storage_url(folder)
    rdb = open_storage(url, spec.heartbeat)
    study = create_study(spec, storage=rdb)
    recover_interrupted(study)
    _write_study_json(spec, url, folder)
    _ensure_baseline(study, spec)
    _warm_start(study, spec, folder)
    done = _counts(study)
    to_run = (max(0, spec.search.trials - done) if trials is None else trials)
    from .progress import TrialProgress
    bar = TrialProgress(to_run, spec, study, enabled=not quiet)
    try:
        if workers > 1:
            # enqueued trials (the warm start) run here first: popping a WAITING trial is
            # not atomic on SQLite (no SELECT ... FOR UPDATE), so two workers could both
            # take it and the second would find it finished
            waiting = min(to_run, len(study.get_trials(deepcopy=False, states=(TrialState.WAITING,))))
            _work(spec, rdb, waiting, 0, False, on_trial=bar.update)
            to_run -= waiting
        if workers == 1 or to_run <= 1:
            _work(spec, rdb, to_run, 0, False, on_trial=bar.update)
        else:
            rdb.engine.dispose()  # no open connection may cross the fork
            _run_parallel(spec, url, to_run, workers, bar)
    except KeyboardInterrupt:
        bar.close()
        if outputs:
            from .outputs import write_outputs
            write_outputs(optuna.load_study(study_name=spec.name, storage=rdb), spec, folder, sweeps=False)
        raise
    bar.close()
    study = optuna.load_study(study_name=spec.name, storage=rdb,
                              sampler=make_sampler(spec, trial_seed(spec.search.seed, 0)),
                              pruner=make_pruner(spec))
    if outputs:
        from .outputs import write_outputs
        write_outputs(study, spec, folder)
    _check_some_trial_finished(study, spec)
    return study


def _check_some_trial_finished(study: optuna.Study, spec: StudySpec) -> None:
    """:class:`InputError` when trials ran and every one failed (an objective that always
    raises or returns NaN, a plugin that always fails): there is no result, say why."""
    if study.get_trials(deepcopy=False, states=FINISHED):
        return
    failed = study.get_trials(deepcopy=False, states=(TrialState.FAIL,))
    if failed:
        reason = failed[-1].user_attrs.get("fail_reason") or "no reason recorded"
        raise InputError("study", spec.name, f"every one of its {len(failed)} trials failed and none completed, "
                         f"so there is no best design; the last failure: {reason} (trials.csv lists each)")


def _run_parallel(spec: StudySpec, url: str, to_run: int, workers: int, bar) -> None:
    """Fork ``workers`` processes on the storage; the parent only watches and draws the bar.

    Fork (not spawn) so that plugins registered in this process (tests, notebooks) are in
    the workers too.
    """
    shares = [to_run // workers + (i < to_run % workers) for i in range(workers)]
    if "fork" not in multiprocessing.get_all_start_methods():
        raise InputError("--workers", workers, "needs a POSIX system (fork); start one "
                         "`bevelmod study run` per worker on the same --storage instead")
    context = multiprocessing.get_context("fork")
    procs = [context.Process(target=_worker_main, args=(spec, url, n, i + 1, True), daemon=False)
             for i, n in enumerate(shares) if n > 0]
    for p in procs:
        p.start()
    watch = optuna.load_study(study_name=spec.name, storage=open_storage(url, spec.heartbeat))
    try:
        while any(p.is_alive() for p in procs):
            time.sleep(0.5)
            bar.update(watch)
    finally:
        for p in procs:
            p.join()
    bar.update(watch)
    bad = [p.exitcode for p in procs if p.exitcode not in (0,)]
    if bad:
        raise InputError("--workers", workers, f"{len(bad)} worker process(es) ended with exit codes {bad}; "
                         "the completed trials are kept: run the study again to continue")


def _write_study_json(spec: StudySpec, url: str, folder: Path) -> None:
    from .outputs import study_summary
    from .._io import write_json
    write_json(folder / "study.json", study_summary(spec, url))
