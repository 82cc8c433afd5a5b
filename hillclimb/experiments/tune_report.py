"""The ``hillclimb tune`` studies of a results database as report blocks: the trials, Optuna's
optimisation history and parameter importances, and the best setting beside the default on the
validation worlds (pooled, Wilson 95 % intervals, log-rank p on mission time)."""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt

from hillclimb.experiments.report import Block, Image, Table, _quartiles, _save
from hillclimb.experiments.spec import make_setting, spec_from_json
from hillclimb.experiments.store import ResultStore
from hillclimb.experiments.tune import (
    STUDY_ATTR,
    _quiet_optuna,
    best_setting,
    storage_url,
    trial_rows,
    validation_summaries,
)


def has_studies(db: str | Path) -> bool:
    """Whether the file holds Optuna's tables (checked without creating them in a plain results file)."""
    if not Path(db).is_file():
        return False  # the results store reports the missing file
    try:
        with sqlite3.connect(f"file:{Path(db).resolve()}?mode=ro", uri=True) as con:
            query = "SELECT 1 FROM sqlite_master WHERE type='table' AND name='studies'"
            found = con.execute(query).fetchone()
    except sqlite3.DatabaseError:
        return False  # not SQLite: the results store says so
    return found is not None


def study_blocks(db: str | Path, out: Path) -> tuple[list[Block], set[str]]:
    """Blocks for every tune study in ``db`` and the names of their training specs (the study's blocks
    replace the per-setting tables of those specs, one row per trial and world)."""
    if not has_studies(db):
        return [], set()
    import optuna

    _quiet_optuna()
    storage = optuna.storages.RDBStorage(storage_url(db))
    blocks: list[Block] = []
    training: set[str] = set()
    with ResultStore(db, readonly=True) as store:
        # by name, with the hash the runs were stored under (oldest first: a re-run spec comes later)
        specs: dict[str, list[tuple[str, Any]]] = {}
        for spec_hash, name, text in store.specs():
            specs.setdefault(name, []).append((spec_hash, spec_from_json(text)))
    for i, summary in enumerate(optuna.get_all_study_summaries(storage)):
        attrs = summary.user_attrs.get(STUDY_ATTR)
        if attrs is None:
            continue
        training.add(attrs["training"])
        study = optuna.load_study(study_name=summary.study_name, storage=storage)
        blocks += _blocks(study, attrs, specs, db, out, f"t{i}")
    return blocks, training


def _blocks(study: Any, attrs: dict[str, Any], specs: dict[str, Any], db: str | Path, out: Path,
            tag: str) -> list[Block]:
    rows = trial_rows(study)
    blocks: list[Block] = [
        ("h2", f"Tune {study.study_name}" + (f" — {attrs['description']}" if attrs.get("description")
                                             else "")),
        ("p", f"{len(rows)} completed trials (Optuna TPE). Objective, minimised: "
              + ("mean mission time, a failure counted as the cap" if attrs.get("objective") == "mean-time"
                 else "failures + median successful mission time / cap")
              + f" ({attrs['max_time']:g} s) over the training runs "
              f"(`{attrs['training']}`); trial 0 is the chart's default."),
    ]
    if not rows:
        return blocks
    blocks.append(Table(["trial", "setting", "failures / runs", "median success (s)", "objective"], [
        [str(r["number"]), json.dumps(r["params"], sort_keys=True), f"{r.get('failures')} / {r.get('n')}",
         "—" if r.get("median_success") is None else f"{r['median_success']:.0f}", f"{r['value']:.4f}"]
        for r in rows]))
    import optuna
    from optuna.visualization.matplotlib import plot_optimization_history, plot_param_importances

    ax = plot_optimization_history(study)
    history = _save(ax.figure, out / f"{tag}-history.png")
    blocks += [("h3", "Optimisation history"), Image(history, "Objective per trial and the best so far")]
    try:
        # PED-ANOVA: deterministic (fANOVA's random forest is not); Optuna 5's default evaluator
        ax = plot_param_importances(study, evaluator=optuna.importance.PedAnovaImportanceEvaluator())
        importances = _save(ax.figure, out / f"{tag}-importances.png")
        blocks += [("h3", "Parameter importances"),
                   Image(importances, "Parameter importances for the objective (Optuna, PED-ANOVA)")]
    except (RuntimeError, ValueError) as exc:  # fewer than two distinct completed trials
        plt.close("all")
        blocks.append(("p", f"Parameter importances not available: {exc}"))
    best, default = best_setting(study), make_setting(attrs["default"])
    # the stored validation sweep that ran this study's best (the latest, if the spec ran more than once)
    found = [(h, v) for h, v in specs.get(attrs["validation"], []) if best.key in {s.key for s in v.settings}]
    if not found:
        blocks.append(("p", "The validation sweep has not run yet (the tune stopped before it)."))
        return blocks
    stored_hash, validation = found[-1]
    summaries = validation_summaries(db, validation, default, best, spec_hash=stored_hash)
    table = []
    for which, setting in (("default", default), ("best", best)):
        m = summaries[which]
        p = "baseline" if which == "default" else ("—" if m.logrank_p is None else f"{m.logrank_p:.3g}")
        table.append([which, setting.key, str(m.n), f"{m.success_rate:.0%} [{m.success_low:.0%}–"
                      f"{m.success_high:.0%}]", _quartiles(m.mission), p])
    title = f"Validation: {len(validation.worlds)} separate worlds × {len(validation.seeds)} seeds"
    blocks += [("h3", title),
               Table(["", "setting", "n", "success [95 % CI]", "mission median [IQR]", "log-rank p"], table)]
    return blocks
