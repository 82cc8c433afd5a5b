"""``hillclimb tune SPEC.yaml``: search a chart's declared parameters within their declared ranges for
the setting with the highest success rate, then the shortest median mission, over training worlds and
seeds; re-evaluate the best on separate validation worlds beside the default (issue 11 item 2; the
thesis's future work, chapter 6.2, asks for experiments on more parameters and their combinations).

Each trial is a sweep of one setting through :func:`hillclimb.experiments.executor.run_sweep` (local pool
or Dask, runs stored in the results database, so an interrupted tune loses at most the runs in flight).
The search is Optuna's TPE sampler; its study lives in the same SQLite file (Optuna's own tables beside
``runs`` and ``specs``). Determinism: the sampler of trial ``k`` is ``TPESampler(seed=seed + k)`` and sees
the ``k`` completed trials before it, so the same spec gives the same trials whether the tune ran in one
go or was killed and restarted (a trial killed mid-way is marked failed and asked again).

Objective (minimised), chosen by the spec's ``objective:``:

- ``failures`` (default): ``failures + median successful mission time / cap`` over the training runs —
  ``failures`` is an integer and the time term is below 1, so fewer failures always win and the median
  mission time breaks ties; a setting without any success scores ``failures + 1``;
- ``mean-time``: the mean mission time over the training runs, a failure counting as the cap (the
  restricted mean time to success): a failure costs ``cap / runs`` seconds, so a setting that shortens
  most missions can win against one with a failure fewer. For a controller that already succeeds
  nearly always and whose time is the open question (issue 11's median), the ``failures`` objective
  spends its trials on the noise of a few failures.
"""

from __future__ import annotations

import hashlib
import json
import statistics
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from hillclimb.errors import ExperimentError
from hillclimb.experiments.spec import (
    SCHEMA,
    ExperimentSpec,
    Setting,
    _build,
    _line_of,
    make_setting,
    read_spec_document,
)
from hillclimb.experiments.statistics import RunRecord, SettingSummary, summarise
from hillclimb.experiments.store import ResultStore

TUNES_DIR = Path(__file__).resolve().parent / "tunes"
#: key of the study's user attribute that marks it as a ``hillclimb tune`` study (and holds its spec)
STUDY_ATTR = "hillclimb_tune"

#: the objectives a tune spec can ask for (module docstring)
OBJECTIVES = ("failures", "mean-time")
_SAMPLE = {"type": "object", "additionalProperties": False, "required": ["worlds"],
           "properties": {"worlds": SCHEMA["properties"]["worlds"], "seeds": SCHEMA["properties"]["seeds"]}}
_RANGE = {"type": "array", "minItems": 2, "maxItems": 2, "items": {"type": "number"}}
#: JSON schema of a tune spec: the run conditions of an experiment spec, the parameters to search,
#: the trials, and separate training and validation samples
TUNE_SCHEMA: dict[str, Any] = {
    "type": "object",
    "additionalProperties": False,
    "required": ["controller", "parameters", "trials", "training", "validation"],
    "properties": {
        "name": {"type": "string"},
        "description": {"type": "string"},
        "controller": SCHEMA["properties"]["controller"],
        "parameters": {"type": "object", "minProperties": 1,
                       "propertyNames": {"pattern": "^[A-Z][A-Z0-9_]*$"},
                       "additionalProperties": {"oneOf": [_RANGE, {"const": "declared"}]}},
        "trials": {"type": "integer", "minimum": 1},
        "objective": {"enum": list(OBJECTIVES)},
        "sampler": {"type": "object", "additionalProperties": False,
                    "properties": {"seed": {"type": "integer", "minimum": 0},
                                   "startup_trials": {"type": "integer", "minimum": 1}}},
        "training": _SAMPLE,
        "validation": _SAMPLE,
        **{k: SCHEMA["properties"][k] for k in ("faults", "start_jitter", "max_time", "batch")},
    },
}


@dataclass(frozen=True)
class Dimension:
    """One searched parameter: its declared type and the closed range searched (within the declared)."""

    name: str
    type: str
    low: float
    high: float
    default: Any

    def distribution(self) -> Any:
        import optuna

        if self.type == "int":
            return optuna.distributions.IntDistribution(int(self.low), int(self.high))
        return optuna.distributions.FloatDistribution(float(self.low), float(self.high))


@dataclass(frozen=True)
class TuneSpec:
    """A validated tune spec; ``training``/``validation`` are experiment specs of the same run conditions
    (one conditions hash) on disjoint worlds, their settings filled in as the tune goes."""

    name: str
    description: str
    space: tuple[Dimension, ...]
    trials: int
    seed: int
    startup_trials: int
    training: ExperimentSpec
    validation: ExperimentSpec
    objective: str = "failures"

    @property
    def default(self) -> Setting:
        """The searched parameters at the values the chart declares."""
        return make_setting({d.name: d.default for d in self.space})

    @property
    def study_name(self) -> str:
        """Name plus a hash of everything that decides the trials, so a changed spec is a new study."""
        ident = {"conditions": self.training.hash, "space": [list(map(str, (d.name, d.type, d.low, d.high)))
                                                             for d in self.space],
                 "seed": self.seed, "startup": self.startup_trials,
                 # a default objective leaves the name as before (studies stored by older versions resume)
                 **({"objective": self.objective} if self.objective != "failures" else {}),
                 "worlds": [w.label for w in self.training.worlds], "seeds": list(self.training.seeds)}
        digest = hashlib.sha256(json.dumps(ident, sort_keys=True).encode()).hexdigest()[:10]
        return f"{self.name}-{digest}"


def builtin_tunes() -> list[str]:
    return sorted(p.stem for p in TUNES_DIR.glob("*.yaml"))


def load_tune_spec(name_or_path: str | Path) -> TuneSpec:
    """Load and validate a tune spec file, or a built-in one by name (``tune-thesis-small``).

    :raises ExperimentError: naming file, line and field of the first problem.
    """
    path, marks = read_spec_document(name_or_path, folder=TUNES_DIR, schema=TUNE_SCHEMA, what="tune spec")
    data: dict[str, Any] = json.loads(json.dumps(marks))
    name = str(data.get("name", path.stem))
    keys = ("controller", "faults", "start_jitter", "max_time", "batch")
    common: dict[str, Any] = {k: data[k] for k in keys if k in data}
    samples = {}
    for part in ("training", "validation"):
        sample = dict(data[part])
        samples[part] = _build({**common, "name": f"{name}-{part}", **sample}, marks[part], path)
    training, validation = samples["training"], samples["validation"]
    shared = sorted({w.label for w in training.worlds} & {w.label for w in validation.worlds})
    if shared:
        raise ExperimentError(f"validation worlds must be separate from the training worlds; both have "
                              f"{', '.join(shared[:5])}", file=path, line=_line_of(marks, ["validation"]),
                              field="validation.worlds")
    space = _space(training, data["parameters"], marks, path)
    default = make_setting({d.name: d.default for d in space})
    sampler = data.get("sampler", {})
    return TuneSpec(
        name=name, description=str(data.get("description", "")), space=space, trials=int(data["trials"]),
        seed=int(sampler.get("seed", 0)), startup_trials=int(sampler.get("startup_trials", 5)),
        objective=str(data.get("objective", "failures")),
        training=replace(training, settings=(default,), baseline=default),
        validation=replace(validation, settings=(default,), baseline=default),
    )


def _space(spec: ExperimentSpec, wanted: dict[str, Any], marks: Any, path: Path) -> tuple[Dimension, ...]:
    """The searched dimensions, checked against the chart's declarations."""
    if spec.controller == "bounce":
        raise ExperimentError("the bounce controller has no chart parameters to tune", file=path,
                              line=_line_of(marks, ["controller", "kind"]), field="controller.kind")
    from runtime.sismic_controller import DEFAULT_CHART
    from statecharts.loader import load_chart

    chart = Path(spec.chart) if spec.chart is not None else DEFAULT_CHART
    declared = {n: d for n, d in load_chart(chart).declarations.items() if d.kind == "parameter"}
    dims = []
    for name, given in wanted.items():
        line, field = _line_of(marks, ["parameters", name]), f"parameters.{name}"
        decl = declared.get(name)
        if decl is None:
            raise ExperimentError(f"{name} is not a parameter of {chart.name} (declared: "
                                  f"{', '.join(sorted(declared))})", file=path, line=line, field=field)
        if decl.type not in ("int", "float"):
            raise ExperimentError(f"{name} is {decl.type}; only int and float parameters are searched",
                                  file=path, line=line, field=field)
        if decl.range is None:
            raise ExperimentError(f"{name} declares no range [lo, hi] in {chart.name}:{decl.line}; the tuner "
                                  "searches only within declared ranges", file=path, line=line, field=field)
        lo, hi = (decl.range if given == "declared" else given)
        if decl.type == "int" and not (float(lo).is_integer() and float(hi).is_integer()):
            raise ExperimentError(f"{name} is an int parameter; got range [{lo}, {hi}]", file=path, line=line,
                                  field=field)
        if not decl.range[0] <= lo < hi <= decl.range[1]:
            raise ExperimentError(f"range [{lo}, {hi}] of {name} must be non-empty and inside its declared "
                                  f"range [{decl.range[0]}, {decl.range[1]}] ({chart.name}:{decl.line})",
                                  file=path, line=line, field=field)
        dims.append(Dimension(name, decl.type, lo, hi, decl.default))
    return tuple(dims)


@dataclass(frozen=True)
class Evaluation:
    """A setting's training result: the objective and what it is made of."""

    value: float
    n: int
    failures: int
    median_success: float | None


def evaluate(store: ResultStore, spec: ExperimentSpec, setting: Setting,
             objective: str = "failures") -> Evaluation:
    """The objective of ``setting`` from its stored runs on ``spec``'s worlds and seeds (module docstring)."""
    worlds, seeds = {w.label for w in spec.worlds}, set(spec.seeds)
    runs = [r for r in store.runs(spec.hash) if r["setting_key"] == setting.key and r["world"] in worlds
            and int(r["seed"]) in seeds]
    if len(runs) != len(worlds) * len(seeds):
        raise ExperimentError(f"expected {len(worlds) * len(seeds)} runs of {setting.key}, found {len(runs)}",
                              file=store.path)
    times = [float(r["mission_time"]) for r in runs if r["outcome"] == "success"]
    failures = len(runs) - len(times)
    median = statistics.median(times) if times else None
    if objective == "mean-time":
        value = (sum(times) + failures * spec.max_time) / len(runs)
    else:
        value = failures + (median / spec.max_time if median is not None else 1.0)
    return Evaluation(value, len(runs), failures, median)


def storage_url(db: str | Path) -> str:
    return f"sqlite:///{Path(db).resolve()}"


def _quiet_optuna() -> None:
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)


@dataclass(frozen=True)
class TuneResult:
    study_name: str
    trials: list[dict[str, Any]]
    best: Setting
    validation: dict[str, SettingSummary]  # "default" / "best" -> pooled over the validation worlds


def run_tune(tune: TuneSpec, *, db: str | Path, workers: int | None = None, scheduler: str | None = None,
             dask_local: bool = False, progress: bool = True) -> TuneResult:
    """Run (or resume) the study to ``tune.trials`` completed trials, then the validation sweep."""
    import optuna

    from hillclimb.experiments.executor import open_executor, preflight, run_sweep

    _quiet_optuna()
    with ResultStore(db):
        pass  # create the results tables before Optuna adds its own to the file
    storage = optuna.storages.RDBStorage(storage_url(db))
    study = optuna.create_study(study_name=tune.study_name, storage=storage, direction="minimize",
                                load_if_exists=True)
    study.set_user_attr(STUDY_ATTR, {"training": tune.training.name, "validation": tune.validation.name,
                                     "default": tune.default.as_dict(), "max_time": tune.training.max_time,
                                     "description": tune.description, "objective": tune.objective})
    # a trial left RUNNING by a killed tune is asked again (same sampler seed, same history)
    for stale in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.RUNNING,)):
        study.tell(stale.number, state=optuna.trial.TrialState.FAIL)
    preflight(replace(tune.training, settings=(tune.default,)))
    distributions = {d.name: d.distribution() for d in tune.space}
    with (open_executor(workers=workers, scheduler=scheduler, dask_local=dask_local) as pool,
          _trial_bar(progress, tune) as advance):
        settings = [tune.default, *(make_setting(t.params) for t in _complete(study))]
        while (done := len(_complete(study))) < tune.trials:
            advance(done)
            sampler = optuna.samplers.TPESampler(seed=tune.seed + done, n_startup_trials=tune.startup_trials)
            study = optuna.load_study(study_name=tune.study_name, storage=storage, sampler=sampler)
            waiting = study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.WAITING,))
            if done == 0 and not waiting and _inside(tune, tune.default):  # the chart's default is trial 0
                study.enqueue_trial(tune.default.as_dict())
            trial = study.ask(distributions)
            setting = make_setting(trial.params)
            settings = list(dict.fromkeys([*settings, setting]))
            spec = replace(tune.training, settings=tuple(settings))
            if spec.hash != tune.training.hash:  # the hash reads the chart: its digest is part of it
                raise ExperimentError(
                    f"the chart {spec.chart or 'controller.yaml'} changed while the tune ran (its runs "
                    f"would no longer compare with the {done} trials before); {done} trials are stored - "
                    "restore the chart to resume this study, or start a new one with the changed chart",
                    file=spec.chart, field="controller.chart")
            run_sweep(spec, db=db, progress=False, pool=pool)
            with ResultStore(db, readonly=True) as store:
                result = evaluate(store, spec, setting, tune.objective)
            for key, value in (("failures", result.failures), ("n", result.n),
                               ("median_success", result.median_success)):
                trial.set_user_attr(key, value)
            study.tell(trial, result.value)
        advance(tune.trials)
        best = best_setting(study)
        validation = replace(tune.validation, settings=tuple(dict.fromkeys([tune.default, best])))
        run_sweep(validation, db=db, progress=False, pool=pool)
    return TuneResult(tune.study_name, trial_rows(study), best,
                      validation_summaries(db, validation, tune.default, best))


def result_lines(result: TuneResult) -> list[str]:
    """The trials, the best setting and the validation comparison as ``hillclimb tune`` prints them."""
    out = []
    for row in result.trials:
        median = "—" if row.get("median_success") is None else f"{row['median_success']:.0f} s"
        out.append(f"trial {row['number']:3d}  {row['value']:8.4f}  failures {row.get('failures')}/"
                   f"{row.get('n')}  median {median}  {json.dumps(row['params'], sort_keys=True)}")
    out.append(f"best: {result.best.key or 'default'}")
    for which, m in result.validation.items():
        median = "> cap" if m.mission.median is None else f"{m.mission.median:.0f} s"
        p = "" if m.logrank_p is None else f", log-rank p {m.logrank_p:.3g}"
        out.append(f"validation {which:7s}: {m.successes}/{m.n} success {m.success_rate:.0%} "
                   f"[{m.success_low:.0%}–{m.success_high:.0%}] (Wilson 95 %), mission median {median}{p}")
    return out


def best_setting(study: Any) -> Setting:
    """The completed trial with the lowest objective (the earliest of equal ones)."""
    trial = min(_complete(study), key=lambda t: (t.value, t.number))  # number grows with k
    return make_setting(trial.params)


def _complete(study: Any) -> list[Any]:
    import optuna

    return list(study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,)))


def _inside(tune: TuneSpec, setting: Setting) -> bool:
    values = setting.as_dict()
    return all(d.low <= values[d.name] <= d.high for d in tune.space)


def trial_rows(study: Any) -> list[dict[str, Any]]:
    """Completed trials in order: ``number`` k (the k-th completed trial, sampled with seed + k; Optuna's
    own numbering also counts trials a killed tune left failed), parameters, objective and its parts."""
    return [{"number": k, "params": dict(t.params), "value": t.value, **t.user_attrs}
            for k, t in enumerate(_complete(study))]


def validation_summaries(db: str | Path, spec: ExperimentSpec, default: Setting,
                         best: Setting, *, spec_hash: str | None = None) -> dict[str, SettingSummary]:
    """Default and best pooled over the validation worlds (Wilson interval, log-rank p against default).

    :param spec_hash: the hash the runs were stored under (a report passes the stored one: ``spec.hash``
        reads the chart as it is now, which may have changed since the tune ran).
    """
    worlds, seeds = {w.label for w in spec.worlds}, set(spec.seeds)
    with ResultStore(db, readonly=True) as store:
        runs = store.runs(spec_hash or spec.hash)

    def records(setting: Setting) -> list[RunRecord]:
        return [RunRecord(r["outcome"], float(r["mission_time"] or 0.0), r["search_time"]) for r in runs
                if r["setting_key"] == setting.key and r["world"] in worlds and int(r["seed"]) in seeds]

    base = records(default)
    return {"default": summarise(base, cap=spec.max_time),
            "best": summarise(records(best), cap=spec.max_time, baseline=None if best == default else base)}


@contextmanager
def _trial_bar(enabled: bool, tune: TuneSpec) -> Iterator[Any]:
    if not enabled:
        yield lambda _done: None
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    runs = len(tune.training.worlds) * len(tune.training.seeds)
    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TextColumn("trials"),
                  TimeElapsedColumn(), console=Console(stderr=True)) as bar:
        task = bar.add_task(f"{tune.name} ({runs} runs per trial)", total=tune.trials)
        yield lambda done: bar.update(task, completed=done)
