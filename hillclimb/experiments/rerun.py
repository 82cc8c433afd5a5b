"""One stored run again, with its trace (``hillclimb results list`` / ``hillclimb results rerun``).

A sweep stores outcomes, not traces. Before a result is explained it has to be read tick by tick, so a
stored row is re-run exactly as its sweep ran it: the spec stored beside the runs (with the fault
profile, jitter, cap and ``sim`` settings actually used, not the spec file's present text), the row's
setting, world and seed. Runs are deterministic from their seed, so the re-run gives the stored outcome
and mission time — unless the code or model changed since (the row keeps the hillclimb version it was
made with, and :attr:`Rerun.same` says whether they agree).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hillclimb.errors import ExperimentError
from hillclimb.experiments.spec import ExperimentSpec, make_setting, spec_from_json, world_from_label
from hillclimb.experiments.store import ResultStore
from hillclimb.experiments.tasks import MissionTask, load_task_world, run_missions_of

#: the cliff sensors, left to right
CLIFFS = ("cliffLeft", "cliffFrontLeft", "cliffFrontRight", "cliffRight")
#: columns ``results list`` prints
LIST_COLUMNS = ("id", "spec_name", "setting_key", "world", "seed", "outcome", "search_time", "mission_time")


@dataclass(frozen=True)
class Rerun:
    """A stored row, the spec and task it was run from, and the new result (with a trace)."""

    row: dict[str, Any]
    spec: ExperimentSpec
    task: MissionTask
    result: Any  # sim.mission.MissionResult

    @property
    def same(self) -> bool:
        """The re-run ended as stored: same outcome, same mission time (within a microsecond)."""
        stored = self.row["mission_time"]
        return self.result.outcome == self.row["outcome"] and stored is not None and math.isclose(
            float(self.result.mission_time), float(stored), rel_tol=0.0, abs_tol=1e-6)

    def world(self) -> Any:
        return load_task_world(self.task.world)


def list_runs(db: str | Path, *, outcome: str | None = None, spec: str | None = None,
              world: str | None = None, limit: int | None = None) -> list[dict[str, Any]]:
    """Stored rows (``LIST_COLUMNS``) in id order, filtered by outcome, spec name and world label
    (a substring: ``31043`` finds ``generated:31043{...}``)."""
    clauses, args = [], []
    for column, value in (("outcome", outcome), ("spec_name", spec)):
        if value is not None:
            clauses.append(f"{column} = ?")
            args.append(value)
    if world is not None:
        clauses.append("instr(world, ?) > 0")
        args.append(world)
    query = f"SELECT {', '.join(LIST_COLUMNS)} FROM runs"
    if clauses:
        query += " WHERE " + " AND ".join(clauses)
    query += " ORDER BY id"
    if limit is not None:
        query += f" LIMIT {int(limit)}"
    with ResultStore(db, readonly=True) as store:
        return store.query(query, tuple(args))


def stored_run(db: str | Path, run_id: int) -> tuple[dict[str, Any], ExperimentSpec]:
    """The row with primary key ``run_id`` and the spec it was run from."""
    with ResultStore(db, readonly=True) as store:
        rows = store.query("SELECT * FROM runs WHERE id = ?", (run_id,))
        if not rows:
            span = store.query("SELECT MIN(id) AS first, MAX(id) AS last FROM runs", ())[0]
            span_text = ("it holds no runs" if span["first"] is None
                         else f"its ids run from {span['first']} to {span['last']}")
            raise ExperimentError(f"no run with id {run_id} ({span_text}; `hillclimb results list` shows "
                                  "them)", file=db, field="RUN_ID")
        row = rows[0]
        specs = store.query("SELECT spec_json FROM specs WHERE spec_hash = ? AND name = ?",
                            (row["spec_hash"], row["spec_name"]))
    if not specs:
        raise ExperimentError(f"run {run_id}: the spec {row['spec_name']} ({row['spec_hash']}) it was run "
                              "from is not stored beside it", file=db, field="RUN_ID")
    return row, spec_from_json(specs[0]["spec_json"])


def rerun(db: str | Path, run_id: int) -> Rerun:
    """Run stored row ``run_id`` again, recording its trace. Its setting and world come from the row (the
    stored spec's text may list fewer: it is the latest sweep's, e.g. one with fewer worlds)."""
    row, spec = stored_run(db, run_id)
    setting = make_setting(json.loads(row["setting_json"]))
    if setting.key != row["setting_key"]:
        raise ExperimentError(f"run {run_id}: its setting {row['setting_json']} does not give its key "
                              f"{row['setting_key']!r}", file=db, field="RUN_ID")
    world = next((w for w in spec.worlds if w.label == row["world"]), None) or world_from_label(row["world"])
    task = MissionTask.of(spec, setting, world, (int(row["seed"]),))
    (result,) = run_missions_of(task, record=True)
    return Rerun(row, spec, task, result)


def timeline(trace: Any, *, start: float = 0.0, end: float | None = None,
             every: float | None = None) -> list[str]:
    """One line per state change of ``trace`` between ``start`` and ``end`` s (and every ``every`` s):
    time, active state, pose (x, y, z m, heading °, surface: 0 floor, k ramp k), wheel commands, the
    accelerometer and the contact sensors as the controller saw them."""
    inputs, pose, labels = trace.inputs, trace.pose, list(trace.state_labels)
    lines = [f"{'t s':>8}  {'state':<24} {'x':>6} {'y':>6} {'z':>6} {'head°':>6} sf {'L':>4} {'R':>4} "
             f"{'accX':>6} {'accY':>6} bump cliff drop wall"]
    previous, next_at, end = -1, start, math.inf if end is None else end
    for i in range(len(trace.time)):
        t = float(trace.time[i])
        if t < start or t > end:
            continue
        due = every is not None and t >= next_at
        if int(trace.state[i]) == previous and not due and i != len(trace.time) - 1:
            continue
        if due:
            next_at = t + float(every or 0.0)
        previous = int(trace.state[i])
        rec, (x, y, z, h, surface) = inputs[i], pose[i]
        bits = "".join(str(int(rec[k])) for k in ("bumpLeft", "bumpRight"))
        cliffs = "".join(str(int(rec[k])) for k in CLIFFS)
        drops = "".join(str(int(rec[k])) for k in ("wheeldropLeft", "wheeldropRight", "wheeldropCaster"))
        lines.append(f"{t:8.2f}  {labels[previous]:<24} {x:6.3f} {y:6.3f} {z:6.3f} {math.degrees(h):6.1f} "
                     f"{int(surface):2d} {int(trace.left[i]):4d} {int(trace.right[i]):4d} "
                     f"{float(rec['accelX']):+6.3f} {float(rec['accelY']):+6.3f}   {bits} {cliffs}  {drops} "
                     f"{int(rec['wallSignal']):4d}")
    return lines
