"""Results store: unique runs, resume keys, export to CSV and Parquet."""

from __future__ import annotations

import csv
import sqlite3
from pathlib import Path

import pytest

from hillclimb.errors import ExperimentError
from hillclimb.experiments.store import ResultStore, export_runs


def row(seed: int, outcome: str = "success") -> dict[str, object]:
    return {
        "spec_hash": "h",
        "spec_name": "n",
        "setting_key": "A=1",
        "setting_json": '{"A": 1}',
        "world": "w",
        "seed": seed,
        "outcome": outcome,
        "search_time": 10.0 + seed,
        "mission_time": 20.0,
        "collisions": 1,
        "distance": 2.5,
        "ticks": 100,
        "run_time": 0.1,
        "controller": "bounce",
    }


def test_runs_are_unique_and_resume_keys_listed(tmp_path: Path) -> None:
    db = tmp_path / "r.db"
    with ResultStore(db) as store:
        store.add_spec("h", "n", "{}")
        assert store.add_runs([row(0), row(1)]) == 2
        # a rerun of a stored seed is ignored, a new one stored
        assert store.add_runs([row(1, "timeout"), row(2)]) == 1
        assert store.done_keys("h") == {("A=1", "w", 0), ("A=1", "w", 1), ("A=1", "w", 2)}
        assert [r["outcome"] for r in store.runs("h")] == ["success"] * 3
    assert sqlite3.connect(db).execute("PRAGMA journal_mode").fetchone()[0] == "wal"


def test_export_csv_and_parquet(tmp_path: Path) -> None:
    db = tmp_path / "r.db"
    with ResultStore(db) as store:
        store.add_runs([row(0), row(1)])
    assert export_runs(db, tmp_path / "runs.csv") == 2
    with (tmp_path / "runs.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert [r["seed"] for r in rows] == ["0", "1"] and rows[1]["search_time"] == "11.0"
    import pyarrow.parquet as pq

    assert export_runs(db, tmp_path / "runs.parquet") == 2
    table = pq.read_table(tmp_path / "runs.parquet")
    assert table.column("search_time").to_pylist() == [10.0, 11.0]
    with pytest.raises(ExperimentError, match=r"\.csv or \.parquet"):
        export_runs(db, tmp_path / "runs.xlsx")


def test_bad_database_files(tmp_path: Path) -> None:
    with pytest.raises(ExperimentError, match="no such results database"):
        ResultStore(tmp_path / "missing.db", readonly=True)
    junk = tmp_path / "junk.db"
    junk.write_text("this is not sqlite" * 100)
    with pytest.raises(ExperimentError, match="not a results database"):
        ResultStore(junk, readonly=True)
