"""``hillclimb results list`` / ``results rerun``: a stored sweep row re-run exactly as its sweep ran it —
from the spec stored beside the runs (its command-line fault profile and simulator override included,
the spec file's later edits not), with its trace."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import numpy as np
import pytest

from hillclimb.cli import main
from hillclimb.experiments.rerun import list_runs, rerun, timeline
from hillclimb.experiments.spec import load_spec, world_from_label
from sim.trace import Trace

CHART = Path(__file__).resolve().parents[1] / "statecharts" / "charts" / "improved.yaml"
SPEC = """\
name: rerun-small
controller: {{kind: c, chart: {chart}}}
worlds: [nhc1, {{generate: {{seeds: [7001, 7003], family: mixed}}}}]
seeds: 2
faults: clean
start_jitter: {{position_sd: 0.05, heading_sd_deg: 10.0}}
max_time: {cap}
"""


@pytest.fixture(scope="module")
def swept(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("rerun")
    spec, db = folder / "spec.yaml", folder / "runs.db"
    spec.write_text(SPEC.format(chart=CHART, cap=150.0))
    assert main(["sweep", str(spec), "-o", str(db), "--workers", "1", "-q", "--faults", "thesis",
                 "--sim", "fall_depth=0.03"]) == 0
    # the file changes after the sweep: a re-run must not read it
    spec.write_text(SPEC.format(chart=CHART, cap=5.0).replace("faults: clean", "faults: thesis"))
    return db


def test_every_stored_row_reruns_to_its_outcome_time_and_ticks(swept: Path) -> None:
    rows = list_runs(swept)
    assert len(rows) == 3 * 2
    with sqlite3.connect(swept) as con:
        ticks = dict(con.execute("SELECT id, ticks FROM runs"))
    for row in rows:
        again = rerun(swept, int(row["id"]))
        assert again.same, (row, again.result.outcome, again.result.mission_time)
        assert again.task.faults == "thesis" and dict(again.task.sim) == {"fall_depth": "0.03"}
        assert again.task.max_time == 150.0
        trace = again.result.trace
        assert trace is not None and ticks[row["id"]] <= len(trace) <= ticks[row["id"]] + 1
        assert abs(float(trace.time[-1]) - float(row["mission_time"])) <= 0.015 + 1e-9


def test_a_row_reruns_when_a_later_sweep_stored_a_narrower_spec(swept: Path, tmp_path: Path) -> None:
    # the same run conditions (hash) with fewer worlds: the stored spec text is now the narrow one's
    narrow = tmp_path / "narrow.yaml"
    narrow.write_text(SPEC.format(chart=CHART, cap=150.0).replace(
        "worlds: [nhc1, {generate: {seeds: [7001, 7003], family: mixed}}]", "worlds: [nhc1]"))
    assert main(["sweep", str(narrow), "-o", str(swept), "--workers", "1", "-q", "--faults", "thesis",
                 "--sim", "fall_depth=0.03"]) == 0
    with sqlite3.connect(swept) as con:
        assert con.execute("SELECT COUNT(DISTINCT spec_hash) FROM runs").fetchone()[0] == 1
        assert "7001" not in con.execute("SELECT spec_json FROM specs").fetchone()[0]
    generated = list_runs(swept, world="7001")
    assert generated and all(rerun(swept, int(r["id"])).same for r in generated)


@pytest.mark.parametrize("spec", ["holdout31-improved", "thesis-4.3", "decoys-improved", "cybersim-improved"])
def test_every_world_label_names_its_world(spec: str) -> None:
    for world in load_spec(spec).worlds:
        assert world_from_label(world.label) == world


def test_list_filters_by_outcome_spec_and_world(swept: Path) -> None:
    everything = list_runs(swept)
    outcomes = {r["outcome"] for r in everything}
    for outcome in outcomes:
        assert {r["outcome"] for r in list_runs(swept, outcome=outcome)} == {outcome}
    assert {r["world"] for r in list_runs(swept, world="7002")} == {'generated:7002{"family": "mixed"}'}
    assert list_runs(swept, spec="no-such-spec") == []
    assert len(list_runs(swept, limit=2)) == 2


def test_the_timeline_has_a_line_per_state_change(swept: Path) -> None:
    trace = rerun(swept, 1).result.trace
    assert trace is not None
    changes = int(np.count_nonzero(np.diff(trace.state))) + 1
    lines = timeline(trace)
    assert lines[0].split()[:2] == ["t", "s"]
    # one per change, plus the last tick when it is no change
    assert changes <= len(lines) - 1 <= changes + 1
    window = timeline(trace, start=10.0, end=20.0)
    assert all(10.0 <= float(line.split()[0]) <= 20.0 for line in window[1:])
    assert len(timeline(trace, start=10.0, end=20.0, every=1.0)) - 1 >= 10


def test_the_command_writes_trace_picture_and_replay(swept: Path, tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    files = ["--trace", str(out / "t.npz"), "--plot", str(out / "p.png"), "--replay", str(out / "r.html")]
    code = main(["results", "rerun", str(swept), "2", "--timeline", "--to", "30", *files])
    assert code == 0
    printed = capsys.readouterr()
    assert "run 2: rerun-small" in printed.out and "re-run:" in printed.out and "warning" not in printed.err
    with sqlite3.connect(swept) as con:
        (ticks, outcome), = con.execute("SELECT ticks, outcome FROM runs WHERE id = 2")
    loaded = Trace.load(out / "t.npz")
    assert ticks <= len(loaded) <= ticks + 1 and loaded.metadata["outcome"] == outcome
    assert (out / "p.png").stat().st_size > 10_000
    assert "<html" in (out / "r.html").read_text(encoding="utf-8")[:2000].lower()


@pytest.mark.parametrize(("args", "message"), [
    (["99"], "no run with id 99 (its ids run from 1 to 6"),
    (["1", "--trace", "t.csv"], "expected one of .npz"),
    (["1", "--plot", "p.txt"], "expected one of .png"),
])
def test_bad_arguments_are_one_clear_error(swept: Path, args: list[str], message: str,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["results", "rerun", str(swept), *args]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_a_missing_database_is_one_clear_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["results", "rerun", str(tmp_path / "none.db"), "1"]) == 2
    assert "no such results database" in capsys.readouterr().err
