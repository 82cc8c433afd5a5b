"""``hillclimb tune``: spec checks against the chart's declarations, the same trials from the same seed
whether the tune runs in one go or is killed and restarted, and the study in ``hillclimb report``."""

from __future__ import annotations

import contextlib
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from hillclimb.errors import ExperimentError
from hillclimb.experiments.report import write_report
from hillclimb.experiments.tune import TuneResult, load_tune_spec, run_tune

HILLCLIMB = Path(sys.executable).with_name("hillclimb")
#: small on purpose: 3 trials of 2 missions of the C controller on NHC1, validated on NHC3
SPEC = """\
name: tune-test
controller: {kind: c}
parameters:
  DRIVE_SPEED: [20, 100]
  N_DIRECTIONS: [8, 36]
trials: 3
sampler: {seed: 3, startup_trials: 2}
training:
  worlds: [nhc1]
  seeds: 2
validation:
  worlds: [nhc3]
  seeds: 2
faults: thesis
max_time: 900
batch: 2
"""


def spec_file(folder: Path, text: str = SPEC) -> Path:
    path = folder / "tune.yaml"
    path.write_text(text)
    return path


def trials(result: TuneResult) -> list[tuple[int, dict[str, object], float]]:
    return [(r["number"], r["params"], r["value"]) for r in result.trials]


def trial_states(db: Path) -> list[str]:
    """Optuna's trial states in the file, in trial order."""
    try:
        with sqlite3.connect(db, timeout=5) as con:
            return [r[0] for r in con.execute("SELECT state FROM trials ORDER BY number")]
    except sqlite3.DatabaseError:  # not created yet
        return []


@pytest.fixture(scope="module")
def straight(tmp_path_factory: pytest.TempPathFactory) -> tuple[TuneResult, Path]:
    """The tune run in one go."""
    folder = tmp_path_factory.mktemp("tune")
    db = folder / "straight.db"
    return run_tune(load_tune_spec(spec_file(folder)), db=db, workers=2, progress=False), db


def test_a_tune_searches_within_the_ranges_and_validates_beside_the_default(
        straight: tuple[TuneResult, Path]) -> None:
    result, _db = straight
    assert [n for n, _p, _v in trials(result)] == [0, 1, 2]
    assert result.trials[0]["params"] == {"DRIVE_SPEED": 40, "N_DIRECTIONS": 18}  # the chart's default
    for row in result.trials:
        assert 20 <= row["params"]["DRIVE_SPEED"] <= 100 and 8 <= row["params"]["N_DIRECTIONS"] <= 36
        # the objective is failures + median successful time / cap
        median = row["median_success"]
        assert row["value"] == pytest.approx(row["failures"] + (1.0 if median is None else median / 900.0))
        assert row["n"] == 2
    assert len({tuple(sorted(r["params"].items())) for r in result.trials}) > 1
    best = min(result.trials, key=lambda r: (r["value"], r["number"]))
    assert result.best.as_dict() == best["params"]
    assert set(result.validation) == {"default", "best"} and result.validation["default"].n == 2


def test_killed_and_restarted_tune_gives_the_same_trials(tmp_path: Path,
                                                         straight: tuple[TuneResult, Path]) -> None:
    spec = spec_file(tmp_path)
    db = tmp_path / "killed.db"
    cmd = [str(HILLCLIMB), "tune", str(spec), "-o", str(db), "--workers", "2", "-q"]
    proc = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 180
        # kill it in the middle of a trial's sweep, after one trial completed
        while trial_states(db)[:2] != ["COMPLETE", "RUNNING"] and proc.poll() is None \
                and time.monotonic() < deadline:
            time.sleep(0.05)
        assert proc.poll() is None, proc.stderr.read().decode() if proc.stderr else ""
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    finally:
        with contextlib.suppress(ProcessLookupError):  # the pool's workers are in the tune's session
            os.killpg(proc.pid, signal.SIGKILL)
    assert trial_states(db) == ["COMPLETE", "RUNNING"]
    resumed = run_tune(load_tune_spec(spec), db=db, workers=2, progress=False)
    # the interrupted trial was marked failed and asked again with the same sampler seed
    assert trial_states(db) == ["COMPLETE", "FAIL", "COMPLETE", "COMPLETE"]
    result, _ = straight
    assert trials(resumed) == trials(result)
    assert resumed.best == result.best
    assert {k: (m.n, m.successes) for k, m in resumed.validation.items()} == \
        {k: (m.n, m.successes) for k, m in result.validation.items()}


def test_report_shows_the_study(tmp_path: Path, straight: tuple[TuneResult, Path]) -> None:
    _result, db = straight
    md, html = write_report(db, tmp_path / "report", trajectories=False)
    text = md.read_text()
    assert "## Tune tune-test-" in text and "### Optimisation history" in text
    assert "### Parameter importances" in text and "### Validation: 1 separate worlds × 2 seeds" in text
    assert (tmp_path / "report" / "t0-history.png").stat().st_size > 1000
    assert (tmp_path / "report" / "t0-importances.png").stat().st_size > 1000
    assert "tune-test-training" not in text.split("## tune-test-validation")[-1]  # folded into the study
    assert "## tune-test-validation" in text and "<h2>Tune tune-test-" in html.read_text()


@pytest.mark.parametrize(("change", "message", "field"), [
    (("DRIVE_SPEED: [20, 100]", "SPEED: [20, 100]"), "SPEED is not a parameter of controller.yaml",
     "parameters.SPEED"),
    (("DRIVE_SPEED: [20, 100]", "DRIVE_SPEED: [0, 100]"), r"inside its declared range \[1, 500\]",
     "parameters.DRIVE_SPEED"),
    (("N_DIRECTIONS: [8, 36]", "N_DIRECTIONS: [8.5, 36]"), "int parameter", "parameters.N_DIRECTIONS"),
    (("worlds: [nhc3]", "worlds: [nhc1]"), "separate from the training worlds", "validation.worlds"),
    (("trials: 3", "trials: 0"), "0 is less than the minimum of 1", "trials"),
    (("kind: c", "kind: bounce"), "no chart parameters", "controller.kind"),
    (("trials: 3", "trials: 3\nobjective: median"), "'median' is not one of", "objective"),
])
def test_bad_tune_specs_name_file_line_and_field(tmp_path: Path, change: tuple[str, str], message: str,
                                                 field: str) -> None:
    path = spec_file(tmp_path, SPEC.replace(*change))
    with pytest.raises(ExperimentError, match=message) as info:
        load_tune_spec(path)
    assert info.value.location.field == field and info.value.location.line is not None
    assert str(info.value.location.file) == str(path)


def test_the_mean_time_objective_counts_a_failure_as_the_cap(tmp_path: Path,
                                                             straight: tuple[TuneResult, Path]) -> None:
    """``objective: mean-time`` scores the same stored runs as their mean mission time with each failure
    at the cap, and is a study of its own (a changed objective must not resume the other's trials)."""
    from hillclimb.experiments.spec import make_setting
    from hillclimb.experiments.store import ResultStore
    from hillclimb.experiments.tune import evaluate

    result, db = straight
    tune = load_tune_spec(spec_file(tmp_path, SPEC.replace("trials: 3", "trials: 3\nobjective: mean-time")))
    assert tune.objective == "mean-time"
    assert tune.study_name != load_tune_spec(spec_file(tmp_path / "..", SPEC)).study_name
    with ResultStore(db, readonly=True) as store:
        worlds = {w.label for w in tune.training.worlds}
        rows = [r for r in store.runs(tune.training.hash) if r["world"] in worlds]  # not the validation's
        for row in result.trials:
            setting = make_setting(row["params"])
            mine = [r for r in rows if r["setting_key"] == setting.key]
            assert len(mine) == 2
            expected = sum(float(r["mission_time"]) if r["outcome"] == "success" else 900.0 for r in mine) / 2
            assert evaluate(store, tune.training, setting, tune.objective).value == pytest.approx(expected)


def copied_charts(folder: Path) -> Path:
    """The thesis charts copied into ``folder``; returns the copied controller.yaml."""
    import shutil

    charts = Path(__file__).resolve().parent.parent / "statecharts" / "charts"
    for name in ("controller.yaml", "search.yaml", "climb.yaml"):
        shutil.copy(charts / name, folder / name)
    return folder / "controller.yaml"


def test_the_report_finds_the_validation_runs_after_the_chart_changed(tmp_path: Path) -> None:
    """A chart edited after its tune (e.g. the tuned values committed as its defaults) gets a new hash;
    the report still shows the validation runs stored under the old one, not an empty table."""
    chart = copied_charts(tmp_path)
    text = SPEC.replace("controller: {kind: c}", f"controller: {{kind: c, chart: {chart}}}")
    spec = spec_file(tmp_path, text)
    db = tmp_path / "t.db"
    run_tune(load_tune_spec(spec), db=db, workers=2, progress=False)
    search = tmp_path / "search.yaml"
    search.write_text(search.read_text().replace("CELL_SIZE: int = 350", "CELL_SIZE: int = 351"))
    md, _html = write_report(db, tmp_path / "report", trajectories=False)
    table = md.read_text().split("### Validation: 1 separate worlds × 2 seeds")[1].split("\n\n")[1]
    rows = [line.split("|") for line in table.splitlines()[2:]]
    assert [(r[1].strip(), r[3].strip()) for r in rows] == [("default", "2"), ("best", "2")]


def test_a_chart_changed_while_the_tune_runs_stops_it(tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    """Runs are keyed by the chart's content: a chart edited between two trials would silently mix two
    charts' objectives in one study (and re-run every earlier setting). The tune stops with one message."""
    from hillclimb.experiments import executor

    chart = copied_charts(tmp_path)
    text = SPEC.replace("controller: {kind: c}", f"controller: {{kind: c, chart: {chart}}}")
    spec = spec_file(tmp_path, text)
    real = executor.run_sweep

    def sweep_then_edit(*args: object, **kwargs: object) -> object:
        out = real(*args, **kwargs)  # type: ignore[arg-type]
        search = tmp_path / "search.yaml"
        search.write_text(search.read_text().replace("CELL_SIZE: int = 350", "CELL_SIZE: int = 351"))
        return out

    monkeypatch.setattr(executor, "run_sweep", sweep_then_edit)
    with pytest.raises(ExperimentError, match="changed while the tune ran") as info:
        run_tune(load_tune_spec(spec), db=tmp_path / "t.db", workers=1, progress=False)
    assert "1 trials are stored" in str(info.value)
    assert info.value.location.field == "controller.chart"


def test_the_builtin_spec_searches_the_thesis_parameters_on_separate_worlds() -> None:
    tune = load_tune_spec("tune-thesis-small")
    assert [d.name for d in tune.space] == ["N_DIRECTIONS", "CELL_SIZE", "DRIVE_SPEED"]
    assert tune.default.as_dict() == {"N_DIRECTIONS": 18, "CELL_SIZE": 350, "DRIVE_SPEED": 40}
    assert not {w.label for w in tune.training.worlds} & {w.label for w in tune.validation.worlds}
    assert tune.training.hash == tune.validation.hash  # the same run conditions
