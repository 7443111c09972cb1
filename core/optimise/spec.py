"""The study file (``studies/*.toml``): validated, frozen, nothing in it is executed.

A study names a gear-rotor system, the modification laws and which of their parameters
the optimiser may change, the objectives and constraints, the operating conditions, the
optuna sampler and the storage. The full key reference is ``docs/study-files.md``; the
shipped studies in ``studies/`` are commented examples.

Paths: ``system`` and ``gear`` are relative to the study file; ``output`` (default
``runs/<name>``) is relative to the working directory ``bevelmod study run`` starts in.
"""

from __future__ import annotations

import importlib.util
import math
import os
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

from .._io import Table, check_file_kind, load_toml
from ..errors import InputError, did_you_mean
from ..modifications import MEMBERS, ModificationSpec
from .aggregate import check_aggregate
from .scenarios import ScenarioSpec, scenarios_from_table

__all__ = [
    "PRUNING",
    "SAMPLERS",
    "AnalysisOptions",
    "Bound",
    "Case",
    "CompareDesign",
    "Conditions",
    "FreeParameter",
    "ObjectiveChoice",
    "SearchOptions",
    "StudySpec",
    "load_study_file",
    "study_from_table",
]

#: samplers of ``[search].sampler``, mapped to optuna's by :mod:`bevelmod.optimise.samplers`
SAMPLERS = ("tpe", "cmaes", "gp", "nsga2", "random", "grid")
#: multi-fidelity pruning rules of ``[search].pruning``
PRUNING = ("bound", "percentile", "none")
DIRECTIONS = ("minimize", "maximize")
WARM_STARTS = ("none", "convex", "static")
#: sampler seeds accepted (file key search.seed and --seed): numpy's 32-bit range
SEED_RANGE = (0, 2**32 - 1)
#: search.grid_points at most; the grid sampler's whole grid at most MAX_GRID designs
MAX_GRID_POINTS = 1000
MAX_GRID = 100_000
#: search.static_trials at most (each a mesh-only evaluation of every scenario)
MAX_STATIC_TRIALS = 1000
_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


@dataclass(frozen=True)
class FreeParameter:
    """One law parameter the optimiser may change: an optuna float distribution."""

    name: str  #: trial parameter name, ``<modification label>.<law parameter>`` (e.g. ``tpm.amount_um``)
    modification: int  #: index of its modification in :attr:`StudySpec.modifications`
    key: str  #: the law parameter's key, in the law's declared unit
    low: float  #: lower bound, in the law parameter's unit
    high: float  #: upper bound, in the law parameter's unit
    step: float | None = None  #: discretisation step (None: continuous), in the law parameter's unit
    log: bool = False  #: sample on a log scale


@dataclass(frozen=True)
class ObjectiveChoice:
    """One objective of the study: a registered objective name and a direction."""

    name: str  #: registered objective name with its unit suffix (``dte_peak_um``)
    direction: str  #: ``minimize`` or ``maximize``
    aggregate: str = "mean"  #: over the scenarios (:mod:`bevelmod.optimise.aggregate`)


@dataclass(frozen=True)
class Bound:
    """A constraint: a metric must stay within [low, high] (either end may be open)."""

    metric: str  #: metric or objective name with its unit suffix (``contact_ratio_loaded``)
    low: float | None = None  #: smallest allowed value, in the metric's unit
    high: float | None = None  #: largest allowed value, in the metric's unit
    aggregate: str = "worst"  #: over the scenarios (:mod:`bevelmod.optimise.aggregate`)

    def violation(self, value: float) -> float:
        """Optuna's constraint value: <= 0 when satisfied, else the relative excess [-]."""
        if value is None or not math.isfinite(value):
            return 1.0
        excess = 0.0
        if self.low is not None:
            excess = max(excess, (self.low - value) / max(abs(self.low), 1e-300))
        if self.high is not None:
            excess = max(excess, (value - self.high) / max(abs(self.high), 1e-300))
        if excess > 0.0:
            return excess
        # feasible: report the (negative) relative slack to the nearest active bound
        slack = [((value - self.low) / max(abs(self.low), 1e-300)) if self.low is not None else math.inf,
                 ((self.high - value) / max(abs(self.high), 1e-300)) if self.high is not None else math.inf]
        return -min(min(slack), 1.0)


@dataclass(frozen=True)
class Conditions:
    """Where the design must perform: speed band, torques, operating speeds."""

    speed_range_rpm: tuple[float, float] = (1000.0, 6000.0)  #: pinion speed band of the sweep [rpm]
    speeds: int = 41  #: speeds of the fine sweep, uniform over the band [-]
    coarse_speeds: int = 0  #: speeds of the coarse (first-fidelity) sweep, a subset of the fine one; 0: off [-]
    torques: tuple[float, ...] | None = None  #: pinion torques [N m]; None: the gear file's torque
    operating_speeds_rpm: tuple[float, ...] = ()  #: operating pinion speeds for the resonance margin [rpm]
    mesh_orders: tuple[int, ...] = (1, 2)  #: mesh-frequency harmonics checked against natural frequencies [-]
    energy_fraction_min: float = 0.05  #: mesh strain-energy fraction above which a mode is significant [-]

    def fine_speeds(self):
        """The fine sweep's pinion speeds [rpm]."""
        import numpy as np
        lo, hi = self.speed_range_rpm
        return np.linspace(lo, hi, self.speeds)

    def coarse_indices(self):
        """Indices of the coarse sweep's speeds into :meth:`fine_speeds` (empty when off).

        The coarse speeds are a subset of the fine ones, so the coarse peak is a lower bound
        of the fine peak: the ``bound`` pruner relies on it.
        """
        import numpy as np
        if self.coarse_speeds <= 0:
            return np.zeros(0, dtype=int)
        return np.unique(np.round(np.linspace(0, self.speeds - 1, self.coarse_speeds)).astype(int))


@dataclass(frozen=True)
class AnalysisOptions:
    """Resolution of the pipeline behind each trial."""

    slices: int = 10  #: slices across the face width [-]
    positions: int = 32  #: mesh positions over one mesh period [-]
    modes: int = 12  #: natural frequencies computed [-]
    method: str = "steady"  #: dynamics method of the sweep (``bevelmod.rotor.dynamics.sweep``)


@dataclass(frozen=True)
class SearchOptions:
    """How optuna searches."""

    sampler: str = "tpe"  #: one of :data:`SAMPLERS`
    trials: int = 30  #: trials the study holds when finished (COMPLETE + PRUNED) [-]
    seed: int = 0  #: sampler seed [-]
    startup_trials: int = 8  #: random trials before a model-based sampler takes over [-]
    grid_points: int = 5  #: grid sampler: points per free parameter [-]
    pruning: str = "bound"  #: one of :data:`PRUNING`
    prune_percentile: float = 50.0  #: ``percentile`` pruning keeps trials in this best percentile [%]
    #: design steps whose results are enqueued first, in order (``convex``, ``static``; empty: none)
    warm_start: tuple[str, ...] = ()
    static_trials: int = 48  #: evaluations of the ``static`` step's mesh-only search [-]
    population: int = 16  #: NSGA-II population size [-]


@dataclass(frozen=True)
class StudySpec:
    """A validated study file. Paths are absolute."""

    name: str  #: study name (also the optuna study name in the storage)
    source: Path  #: the study file
    system_file: Path  #: the gear-rotor system file
    gear_file: Path | None  #: a gear file replacing the system's own (None: the system's)
    output: Path  #: output folder
    modifications: tuple[ModificationSpec, ...]  #: the design's modification set, free values at their low bound
    labels: tuple[str, ...]  #: label of each modification (prefix of its parameters' names)
    free: tuple[FreeParameter, ...]  #: parameters the optimiser changes
    objectives: tuple[ObjectiveChoice, ...]  #: one, or several for a Pareto study
    constraints: tuple[Bound, ...] = ()  #: metric bounds (optuna constraints)
    conditions: Conditions = field(default_factory=Conditions)  #: speeds, torques, orders
    analysis: AnalysisOptions = field(default_factory=AnalysisOptions)  #: pipeline resolution
    search: SearchOptions = field(default_factory=SearchOptions)  #: sampler, trials, seed
    storage: str | None = None  #: database URL; None: SQLite file ``study.db`` in the output folder
    heartbeat: float = 10.0  #: RDB heartbeat interval; a trial silent 3x longer is failed [s]
    description: str = ""  #: free text
    cases: tuple[Case, ...] = ()  #: fixed designs evaluated side by side (no search)
    scenarios: ScenarioSpec | None = None  #: ``[scenarios]`` of a robust study (None: one nominal point)
    compare: tuple[CompareDesign, ...] = ()  #: ``[[compare]]``: reference designs evaluated beside the best
    #: one scenario's misalignment of the loaded contact (``bevelmod.gear.misalignment.MisalignmentSpec``,
    #: set by :func:`bevelmod.optimise.scenarios.scenario_input`); None: the system's own
    misalignment: object = None

    @property
    def multi_objective(self) -> bool:
        return len(self.objectives) > 1

    @property
    def directions(self) -> list[str]:
        return [o.direction for o in self.objectives]

    def storage_url(self, output: Path | None = None) -> str:
        """The optuna storage URL (the default SQLite file lives in the output folder)."""
        if self.storage is not None:
            return self.storage
        return f"sqlite:///{Path(output or self.output).resolve() / 'study.db'}"

    def modifications_for(self, params: dict) -> tuple[ModificationSpec, ...]:
        """The modification set of a trial: the free values of ``params`` put in place."""
        per_mod: dict[int, dict] = {}
        for p in self.free:
            if p.name not in params:
                raise InputError("params", sorted(params), f"missing free parameter {p.name!r}")
            per_mod.setdefault(p.modification, {})[p.key] = float(params[p.name])
        out = []
        for i, mod in enumerate(self.modifications):
            if i in per_mod:
                mod = replace(mod, params={**mod.params, **per_mod[i]})
            out.append(mod)
        return tuple(out)

    def needs(self) -> str:
        """The deepest pipeline stage the objectives and constraints read (all for cases)."""
        if self.cases:
            return "sweep"
        from .objectives import deepest_need
        return deepest_need([o.name for o in self.objectives] + [b.metric for b in self.constraints])


# -- reading ------------------------------------------------------------------------------
def _law_bounds(law: str, key: str, table: Table) -> tuple[float, float]:
    """The law's declared bounds of ``key`` (from the plugin registry)."""
    from ..laws import get_registry
    try:
        declared = get_registry().get(law).law
    except InputError as exc:
        raise InputError(table.prefix, exc.value, exc.allowed, table.source) from None
    names = [p.name for p in declared.parameters]
    if key not in names:
        raise InputError(table.prefix, key, f"{law} has no parameter {key!r}" + did_you_mean(key, names)
                         + f"; it takes {', '.join(names)}", table.source)
    parameter = declared.parameter(key)
    if parameter.kind != "number":
        raise InputError(table.prefix, key, "is a string parameter; only numbers can be free",
                         table.source)
    return float(parameter.low), float(parameter.high)


def _free_from_value(table: Table, key: str, value, law: str, label: str, index: int) -> FreeParameter:
    name = f"{label}.{key}"
    if value == "free":
        value = {}
    sub = Table(value, table.name(key), table.source)
    declared = _law_bounds(law, key, sub)
    low = sub.number("low", None)
    high = sub.number("high", None)
    step = sub.number("step", None, low=0.0, low_open=True)
    log = sub.boolean("log", False)
    sub.finish()
    if step is not None and log:
        raise sub.error("step", step, "cannot be combined with log = true (optuna samples a stepped "
                                      "parameter uniformly)")
    dlo, dhi = declared
    low = dlo if low is None else low
    high = dhi if high is None else high
    if low < dlo or high > dhi:
        raise InputError(table.name(key), [low, high],
                         f"bounds must lie within the law's declared bounds [{dlo:g}, {dhi:g}]",
                         table.source)
    if not (math.isfinite(low) and math.isfinite(high)) or low > high:
        raise InputError(table.name(key), [low, high], "needs finite bounds with low <= high",
                         table.source)
    if log and low <= 0:
        raise InputError(table.name(key), [low, high], "a log-scale parameter needs low > 0",
                         table.source)
    if step is not None and high > low and step > high - low:
        raise sub.error("step", step, f"must be at most high - low = {high - low:g} (the range [{low:g}, "
                                      f"{high:g}]); a larger step leaves only low")
    return FreeParameter(name, index, key, float(low), float(high), step, log)


def _modifications(table: Table, key: str = "modifications", free_allowed: bool = True):
    """The ``[[modifications]]`` of ``table``: (modification set, labels, free parameters)."""
    from ..laws import check_modifications, get_registry
    mods, labels, free = [], [], []
    # relative files named by a law (the curve law's ``file``) are found beside the study file
    base_dir = os.path.dirname(os.path.abspath(table.source)) if table.source else None
    entries = table.tables(key)
    laws = [t.data.get("law") for t in entries]
    for index, t in enumerate(entries):
        law = t.string("law")
        try:
            get_registry().get(law)
        except InputError as exc:
            raise t.error("law", law, exc.allowed) from None
        member = t.string("member", "both", choices=MEMBERS)
        default_label = law if laws.count(law) == 1 else f"{law}-{member}"
        label = t.string("label", default_label)
        if not _NAME.match(label):
            raise t.error("label", label, "must be letters, digits, '_', '-' or '.'")
        if label in labels:
            raise t.error("label", label, "is used twice; give each modification a distinct label")
        fixed = {}
        for pkey, value in t.rest().items():
            if isinstance(value, dict) or value == "free":
                if not free_allowed:
                    raise t.error(pkey, value, "must be a fixed value here (no search)")
                free.append(_free_from_value(t, pkey, value, law, label, index))
            elif isinstance(value, bool) or not isinstance(value, int | float | str):
                raise t.error(pkey, value, "must be a number, a string, \"free\" or a table "
                                           "{ low = .., high = .. }")
            else:
                fixed[pkey] = value
        labels.append(label)
        # free values start at their low bound; each trial puts its own in place
        start = {p.key: p.low for p in free if p.modification == index}
        mods.append(ModificationSpec(law, member, {**fixed, **start}, base_dir=base_dir))
    try:
        check_modifications(mods)
    except InputError as exc:
        raise InputError(f"{table.name(key)}.{exc.field}", exc.value, exc.allowed, table.source) from None
    return tuple(mods), tuple(labels), tuple(free)


def _speed_pair(table: Table, key: str, default):
    lo, hi = table.numbers(key, list(default), count=2, low=0.0, low_open=True, shape="[low, high] in rpm")
    if not lo < hi:
        raise table.error(key, [lo, hi], "must be [low, high] with 0 < low < high")
    return lo, hi


def _numbers(table: Table, key: str, default, *, integer=False):
    """A non-empty array of numbers > 0 (``integer``: of integers)."""
    return table.numbers(key, None if default is None else list(default), integer=integer, low=0.0,
                         low_open=True)


def _conditions(t: Table) -> Conditions:
    d = Conditions()
    speeds = t.integer("speeds", d.speeds, low=2, high=2000)
    c = Conditions(
        speed_range_rpm=_speed_pair(t, "speed_range_rpm", d.speed_range_rpm),
        speeds=speeds,
        coarse_speeds=t.integer("coarse_speeds", d.coarse_speeds, low=0, high=speeds),
        torques=_numbers(t, "torques_Nm", None),
        operating_speeds_rpm=_numbers(t, "operating_speeds_rpm", ()) if "operating_speeds_rpm" in t else (),
        mesh_orders=_numbers(t, "mesh_orders", d.mesh_orders, integer=True),
        energy_fraction_min=t.number("energy_fraction_min", d.energy_fraction_min, low=0.0, high=1.0),
    )
    if c.coarse_speeds == 1:
        raise t.error("coarse_speeds", 1, "must be 0 (off) or at least 2")
    t.finish()
    return c


def _analysis(t: Table) -> AnalysisOptions:
    d = AnalysisOptions()
    a = AnalysisOptions(
        slices=t.integer("slices", d.slices, low=2, high=200),
        positions=t.integer("positions", d.positions, low=8, high=2000),
        modes=t.integer("modes", d.modes, low=1, high=200),
        method=t.string("method", d.method, choices=("steady", "newmark")),
    )
    t.finish()
    return a


def _search(t: Table, seed_default: int = 0) -> SearchOptions:
    d = SearchOptions()
    s = SearchOptions(
        sampler=t.string("sampler", d.sampler, choices=SAMPLERS),
        trials=t.integer("trials", d.trials, low=1),
        seed=t.integer("seed", seed_default, low=SEED_RANGE[0], high=SEED_RANGE[1]),
        startup_trials=t.integer("startup_trials", d.startup_trials, low=0),
        grid_points=t.integer("grid_points", d.grid_points, low=2, high=MAX_GRID_POINTS),
        pruning=t.string("pruning", d.pruning, choices=PRUNING),
        prune_percentile=t.number("prune_percentile", d.prune_percentile, low=0.0, high=100.0,
                                  low_open=True),
        warm_start=_warm_starts(t),
        static_trials=t.integer("static_trials", d.static_trials, low=4, high=MAX_STATIC_TRIALS),
        population=t.integer("population", d.population, low=2),
    )
    t.finish()
    return s


def _warm_starts(t: Table) -> tuple[str, ...]:
    """``warm_start``: ``"none"``, one step, or an array of distinct steps (:data:`WARM_STARTS`
    but ``none``), run in order."""
    steps = tuple(w for w in WARM_STARTS if w != "none")
    allowed = ("must be " + ", ".join(map(repr, WARM_STARTS)) + " or an array of distinct steps from "
               + ", ".join(map(repr, steps)))
    value = t.data.get("warm_start", "none")
    if isinstance(value, list):
        t.array("warm_start", [])
    elif isinstance(value, str):
        t.string("warm_start", "none")
    else:
        raise t.error("warm_start", value, allowed)
    items = value if isinstance(value, list) else [value]
    for item in items:
        if not isinstance(item, str) or item not in (WARM_STARTS if isinstance(value, str) else steps):
            hint = did_you_mean(item, steps) if isinstance(item, str) else ""
            raise t.error("warm_start", value, allowed + hint)
    if isinstance(value, list) and (not value or len(set(value)) != len(value)):
        raise t.error("warm_start", value, allowed)
    return tuple(v for v in items if v != "none")


def _objectives(table: Table) -> tuple[ObjectiveChoice, ...]:
    from .objectives import objective_registry
    registry = objective_registry()
    out = []
    entries = table.tables("objectives")
    if not entries:
        raise table.error("objectives", "(missing)", "at least one [[objectives]] table with a name")
    for t in entries:
        name = t.string("name")
        objective = registry.resolve(name, t, "name")
        direction = t.string("direction", objective.direction, choices=DIRECTIONS)
        aggregate = check_aggregate(t.string("aggregate", "mean"), t.name("aggregate"), t.source)
        t.finish()
        if any(o.name == objective.name for o in out):
            raise t.error("name", name, "objective listed twice")
        out.append(ObjectiveChoice(objective.name, direction, aggregate))
    return tuple(out)


def _constraints(t: Table) -> tuple[Bound, ...]:
    from .objectives import objective_registry
    registry = objective_registry()
    bounds = []
    for key, value in t.rest().items():
        sub = Table(value, t.name(key), t.source)
        metric = registry.resolve(key, t, key).name
        low = sub.number("min", None)
        high = sub.number("max", None)
        aggregate = check_aggregate(sub.string("aggregate", "worst"), sub.name("aggregate"), sub.source,
                                    constraint=True)
        sub.finish()
        if low is None and high is None:
            raise sub.error("min", value, "give min, max or both")
        if low is not None and high is not None and low > high:
            raise sub.error("min", [low, high], "min must be <= max")
        bounds.append(Bound(metric, low, high, aggregate))
    return tuple(bounds)


def _path(table: Table, key: str, base: Path, required: bool) -> Path | None:
    value = table.string(key) if required else table.string(key, None)
    if value is None:
        return None
    path = (base / value).resolve()
    if not path.is_file():
        raise table.error(key, value, f"no such file ({path})")
    return path


def study_from_table(table: Table, source: Path) -> StudySpec:
    """Build a :class:`StudySpec` from the top-level table of a study file."""
    base = source.parent
    name = table.string("name", source.stem)
    if not _NAME.match(name):
        raise table.error("name", name, "must be letters, digits, '_', '-' or '.'")
    description = table.string("description", "")
    system_file = _path(table, "system", base, required=True)
    gear_file = _path(table, "gear", base, required=False)
    output_text = table.string("output", f"runs/{name}")
    if not output_text.strip():
        raise table.error("output", output_text, "is empty: name an output folder (default runs/<name>)")
    output = Path(output_text).expanduser()
    storage_t = table.table("storage")
    storage = storage_t.string("url", "sqlite")
    if storage != "sqlite" and "://" not in storage:
        raise storage_t.error("url", storage, "must be \"sqlite\" (a file in the output folder) "
                                              "or a database URL such as postgresql://user@host/db")
    heartbeat = storage_t.number("heartbeat_s", 10.0, low=1.0, high=3600.0)
    storage_t.finish()
    search = _search(table.table("search"))
    conditions = _conditions(table.table("conditions"))
    analysis = _analysis(table.table("analysis"))
    modifications, labels, free = _modifications(table)
    cases = tuple(_case(t) for t in table.tables("cases"))
    if len({c.name for c in cases}) != len(cases):
        raise table.error("cases", [c.name for c in cases], "case names must be distinct")
    if cases:
        objectives = _objectives(table) if "objectives" in table else ()
    else:
        objectives = _objectives(table)
    constraints = _constraints(table.table("constraints"))
    scenarios = None
    if "scenarios" in table:
        if cases:
            raise table.error("scenarios", "(a table)", "applies to a study with search, not to [[cases]]")
        scenarios = scenarios_from_table(table.table("scenarios"), [p.name for p in free], search.seed)
        if conditions.torques is not None and scenarios.loads[0].torque is not None:
            raise InputError("conditions.torques_Nm", list(conditions.torques),
                             "give the torques either here or in [[scenarios.load]], not both", str(source))
    compare = _compares(table, free, modifications)
    if compare and cases:
        raise table.error("compare", [c.label for c in compare], "applies to a study with search, not to [[cases]]")
    table.finish()
    if not cases and not free:
        raise table.error("modifications", "(no free parameter)",
                          "at least one law parameter must be free, e.g. amount_um = { low = 0, high = 20 }"
                          " (or list [[cases]] for a study without search)")
    if len(objectives) > 1 and search.sampler in ("cmaes", "gp"):
        raise InputError("search.sampler", search.sampler,
                         "handles one objective; use nsga2, tpe or random for several", str(source))
    if len(objectives) > 1 and search.pruning == "percentile":
        raise InputError("search.pruning", "percentile", "optuna prunes single-objective studies only; "
                         "use \"none\" or \"bound\"", str(source))
    if search.sampler == "gp" and importlib.util.find_spec("torch") is None:
        raise InputError("search.sampler", "gp", "optuna's GPSampler needs PyTorch (pip install 'bevelmod[gp]'); "
                         "use tpe or cmaes otherwise", str(source))
    if search.warm_start and len(objectives) > 1:
        raise InputError("search.warm_start", table.data.get("search", {}).get("warm_start"),
                         "applies to single-objective studies; remove it (or set \"none\") for several objectives",
                         str(source))
    if search.sampler == "grid":
        check_grid(free, search, str(source))
    if "resonance_margin_pct" in [o.name for o in objectives] + [b.metric for b in constraints] \
            and not conditions.operating_speeds_rpm:
        raise InputError("conditions.operating_speeds_rpm", "(missing)",
                         "resonance_margin needs at least one operating speed", str(source))
    return StudySpec(
        name=name, source=source, system_file=system_file, gear_file=gear_file, output=output,
        modifications=modifications, labels=labels, free=free, objectives=objectives,
        constraints=constraints, conditions=conditions, analysis=analysis, search=search,
        storage=None if storage == "sqlite" else storage, heartbeat=heartbeat,
        description=description, cases=cases, scenarios=scenarios, compare=compare,
    )


def check_grid(free, search: SearchOptions, source: str | None = None) -> int:
    """The number of designs of the ``grid`` sampler's grid (``grid_points`` per free
    parameter, or its step's count); more than :data:`MAX_GRID` is an :class:`InputError`
    (optuna enumerates the grid before the first trial, so it would never start)."""
    total = 1
    for p in free:
        total *= int(math.floor((p.high - p.low) / p.step + 0.5)) + 1 if p.step is not None else search.grid_points
    if total > MAX_GRID:
        raise InputError("search.grid_points", search.grid_points,
                         f"gives a grid of {total:.3g} designs over {len(free)} free parameters (steps "
                         f"included); at most {MAX_GRID} are allowed: use fewer points, larger steps or "
                         "another sampler", source)
    return total


@dataclass(frozen=True)
class Case:
    """A fixed design of a study without search (``[[cases]]``)."""

    name: str  #: label (``tpm``), also the file names of its sweep/modes/mesh tables
    modifications: tuple[ModificationSpec, ...]  #: its modification set (fixed values)
    #: published values to compare with: metric name -> {paper column ("" for one value) -> number or list}
    reference: dict = field(default_factory=dict)
    source: str = ""  #: where the reference values come from (free text)


def _case(t: Table) -> Case:
    """One ``[[cases]]`` table: ``name``, its ``[[cases.modifications]]`` and a ``[cases.paper]``
    table of published values, metric names as keys: a number or an array of numbers, or a
    table of the paper's columns (``{ fem = 545.0e6, tam = 581.0e6 }``) each a number or array."""
    name = t.string("name")
    if not _NAME.match(name):
        raise t.error("name", name, "must be letters, digits, '_', '-' or '.'")
    mods, _, _ = _modifications(t, free_allowed=False)
    paper = t.table("paper")
    source = paper.string("source", "")
    reference = {}
    for key, value in paper.rest().items():
        columns = value if isinstance(value, dict) else {"": value}
        if not columns or not all(_NAME.match(c) for c in columns if c):
            raise paper.error(key, value, "a table of the paper's columns needs names of letters, digits, '_'")
        reference[key] = {}
        for column, entry in columns.items():
            values = entry if isinstance(entry, list) else [entry]
            if not values or any(isinstance(v, bool) or not isinstance(v, int | float) for v in values):
                raise paper.error(f"{key}.{column}" if column else key, entry,
                                  "must be a number or an array of numbers (or a table of them)")
            reference[key][column] = [float(v) for v in values] if isinstance(entry, list) else float(entry)
    t.finish()
    return Case(name, mods, reference, source)


@dataclass(frozen=True)
class CompareDesign:
    """A reference design of ``[[compare]]``: evaluated once per study on the objective and
    the scenarios of the study, and shown beside the baseline, the warm start and the best."""

    label: str  #: its name in best.json, scenarios.csv (``design``) and ``study show``
    params: dict  #: every free parameter's value by its trial name (``tpm.amount_um``), in its unit
    note: str = ""  #: where the design comes from (free text)


#: labels a ``[[compare]]`` design may not take: the names of the study's own designs
RESERVED_LABELS = ("baseline", "best", "warm-start")
_TRIAL_LABEL = re.compile(r"^trial-\d+$")
#: a ``[[compare]]`` label at most this long (it heads a column of ``study show``)
MAX_LABEL = 40


def _compares(table: Table, free: tuple[FreeParameter, ...], modifications) -> tuple[CompareDesign, ...]:
    """The ``[[compare]]`` tables: ``label``, ``params`` (every free parameter by its trial name,
    within its bounds; one left out takes its law's default, if the law declares one) and
    ``note``."""
    out = []
    for t in table.tables("compare"):
        label = t.string("label")
        if not label.strip() or len(label) > MAX_LABEL or not label.isprintable() or "/" in label \
                or label != label.strip():
            raise t.error("label", label, f"must be 1 to {MAX_LABEL} printable characters without '/' or "
                                          "leading/trailing blanks")
        if label in RESERVED_LABELS or _TRIAL_LABEL.match(label) or label.startswith("warm-start"):
            raise t.error("label", label, "names one of the study's own designs; use another than "
                                          + ", ".join(RESERVED_LABELS) + ", warm-start ... or trial-N")
        if label in [c.label for c in out]:
            raise t.error("label", label, "is used twice; give each [[compare]] design a distinct label")
        note = t.string("note", "")
        values = t.table("params", required=True)
        names = [p.name for p in free]
        for key in values.data:
            if key not in names:
                raise values.error(key, values.data[key], "is not a free parameter of the study"
                                   + did_you_mean(key, names) + "; the free ones: " + ", ".join(names))
        params = {}
        for p in free:
            if p.name in values:
                value = values.number(p.name, low=p.low, high=p.high)
            else:
                value = _law_default(p, modifications[p.modification].law)
                if value is None:
                    raise values.error(p.name, "(missing)", f"give a value in [{p.low:g}, {p.high:g}] (the law "
                                                            "declares no default for it)")
                if not p.low <= value <= p.high:
                    raise values.error(p.name, "(missing)", f"give a value in [{p.low:g}, {p.high:g}]: the "
                                                            f"law's default {value:g} is outside the bounds")
            params[p.name] = float(value)
        values.finish()
        t.finish()
        out.append(CompareDesign(label, params, note))
    return tuple(out)


def _law_default(p: FreeParameter, law: str) -> float | None:
    from ..laws import get_registry
    default = get_registry().get(law).law.parameter(p.key).default
    return None if default is None else float(default)


def load_study_file(path: str | os.PathLike) -> StudySpec:
    """Read and validate a study file; any mistake is an :class:`InputError` naming it."""
    source = Path(path).resolve() if Path(path).exists() else Path(path)
    data = load_toml(path)
    check_file_kind(data, path, "study")
    try:
        return study_from_table(Table(data, source=os.fspath(path)), Path(source))
    except InputError as exc:
        raise exc.with_source(os.fspath(path)) from None
