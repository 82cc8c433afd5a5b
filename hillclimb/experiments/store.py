"""SQLite results store (stdlib ``sqlite3``, WAL mode): one row per finished run (issue 6).

Rows are committed as each task finishes, so a sweep stopped at any moment (Ctrl-C, ``kill -9``) loses
at most the tasks still running; the unique key (spec hash, setting, world, seed) plus
``INSERT OR IGNORE`` means a resumed sweep never stores a run twice.
"""

from __future__ import annotations

import sqlite3
from collections.abc import Iterable, Iterator
from contextlib import closing
from pathlib import Path
from typing import Any

from hillclimb.errors import ExperimentError

#: columns of ``runs`` in order (besides the integer primary key).
RUN_COLUMNS: tuple[str, ...] = (
    "spec_hash",
    "spec_name",
    "setting_key",
    "setting_json",
    "world",
    "seed",
    "outcome",
    "search_time",
    "mission_time",
    "collisions",
    "distance",
    "ticks",
    "run_time",
    "controller",
    "hillclimb_version",
    "sismic_version",
    "numpy_version",
    "detail",
)

_SCHEMA = """
CREATE TABLE IF NOT EXISTS specs (
    spec_hash TEXT NOT NULL, name TEXT NOT NULL, spec_json TEXT NOT NULL, created TEXT NOT NULL,
    PRIMARY KEY (spec_hash, name)
);
CREATE TABLE IF NOT EXISTS runs (
    id INTEGER PRIMARY KEY,
    spec_hash TEXT NOT NULL, spec_name TEXT NOT NULL, setting_key TEXT NOT NULL, setting_json TEXT NOT NULL,
    world TEXT NOT NULL, seed INTEGER NOT NULL, outcome TEXT NOT NULL, search_time REAL, mission_time REAL,
    collisions INTEGER, distance REAL, ticks INTEGER, run_time REAL, controller TEXT NOT NULL,
    hillclimb_version TEXT, sismic_version TEXT, numpy_version TEXT, detail TEXT,
    finished TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    UNIQUE (spec_hash, setting_key, world, seed)
);
"""


class ResultStore:
    """A results database. Use as a context manager; every write is its own transaction.

    :param path: the SQLite file; created with its tables when missing.
    :param readonly: open an existing file for reading only (``results export``, ``report``).
    """

    def __init__(self, path: str | Path, *, readonly: bool = False) -> None:
        self.path = Path(path)
        if readonly and not self.path.is_file():
            raise ExperimentError("no such results database", file=self.path)
        try:
            self._db = sqlite3.connect(self.path, timeout=30.0, isolation_level=None)
            self._db.execute("PRAGMA journal_mode=WAL")
            self._db.execute("PRAGMA synchronous=NORMAL")
            if not readonly:
                self._db.executescript(_SCHEMA)
            tables = {r[0] for r in self._db.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        except sqlite3.DatabaseError as exc:
            raise ExperimentError(f"not a results database ({exc})", file=self.path) from None
        if not {"runs", "specs"} <= tables:
            raise ExperimentError("not a results database (tables runs/specs missing)", file=self.path)

    def __enter__(self) -> ResultStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        self._db.close()

    def add_spec(self, spec_hash: str, name: str, spec_json: str) -> None:
        with self._db:
            # the latest spec text wins (e.g. a larger --seeds), the first creation time stays
            self._db.execute(
                "INSERT INTO specs VALUES (?, ?, ?, strftime('%Y-%m-%dT%H:%M:%SZ','now'))"
                " ON CONFLICT (spec_hash, name) DO UPDATE SET spec_json = excluded.spec_json",
                (spec_hash, name, spec_json),
            )

    def specs(self) -> list[tuple[str, str, str]]:
        """``(spec_hash, name, spec_json)`` of every spec with runs, oldest first."""
        return list(
            self._db.execute(
                "SELECT spec_hash, name, spec_json FROM specs"
                " WHERE spec_hash IN (SELECT DISTINCT spec_hash FROM runs) ORDER BY created, name"
            )
        )

    def done_keys(self, spec_hash: str) -> set[tuple[str, str, int]]:
        """``(setting_key, world, seed)`` of the runs already stored for a spec."""
        cur = self._db.execute("SELECT setting_key, world, seed FROM runs WHERE spec_hash = ?", (spec_hash,))
        return {(k, w, int(s)) for k, w, s in cur}

    def add_runs(self, rows: Iterable[dict[str, Any]]) -> int:
        """Insert the rows of one finished task in one transaction; returns how many were new."""
        values = [tuple(row.get(c) for c in RUN_COLUMNS) for row in rows]
        placeholders = ", ".join("?" * len(RUN_COLUMNS))
        with self._db:
            before = self._db.total_changes
            self._db.executemany(
                f"INSERT OR IGNORE INTO runs ({', '.join(RUN_COLUMNS)}) VALUES ({placeholders})", values
            )
            return self._db.total_changes - before

    def runs(self, spec_hash: str | None = None) -> list[dict[str, Any]]:
        """All stored runs (of one spec, if given) as dicts, in a stable order."""
        query = f"SELECT {', '.join(RUN_COLUMNS)}, finished FROM runs"
        args: tuple[Any, ...] = ()
        if spec_hash is not None:
            query += " WHERE spec_hash = ?"
            args = (spec_hash,)
        query += " ORDER BY spec_hash, setting_key, world, seed"
        return self.query(query, args)

    def query(self, sql: str, args: tuple[Any, ...] = ()) -> list[dict[str, Any]]:
        """Rows of a read query as dicts (column name → value)."""
        cur = self._db.execute(sql, args)
        names = [d[0] for d in cur.description]
        return [dict(zip(names, r, strict=True)) for r in cur]

    def count(self) -> int:
        return int(self._db.execute("SELECT COUNT(*) FROM runs").fetchone()[0])


def iter_export_rows(path: str | Path) -> Iterator[dict[str, Any]]:
    with closing(ResultStore(path, readonly=True)) as store:
        yield from store.runs()


def export_runs(db: str | Path, out: str | Path) -> int:
    """Write every run of ``db`` to ``out`` (``.csv``, or ``.parquet`` through pyarrow).

    :returns: the number of rows written.
    """
    out = Path(out)
    rows = list(iter_export_rows(db))
    columns = [*RUN_COLUMNS, "finished"]
    if out.suffix == ".csv":
        import csv

        with out.open("w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=columns)
            writer.writeheader()
            writer.writerows(rows)
    elif out.suffix == ".parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq

        table = (
            pa.Table.from_pylist(rows, schema=_arrow_schema(pa)) if rows else _arrow_schema(pa).empty_table()
        )
        pq.write_table(table, out)
    else:
        raise ExperimentError("expected an output file ending in .csv or .parquet", file=out, field="-o")
    return len(rows)


def _arrow_schema(pa: Any) -> Any:
    kinds = {
        "seed": pa.int64(),
        "collisions": pa.int64(),
        "ticks": pa.int64(),
        "search_time": pa.float64(),
        "mission_time": pa.float64(),
        "distance": pa.float64(),
        "run_time": pa.float64(),
    }
    return pa.schema([(c, kinds.get(c, pa.string())) for c in (*RUN_COLUMNS, "finished")])
