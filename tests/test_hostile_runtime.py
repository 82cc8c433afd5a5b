"""Issue 12 item 4 at run time: chart code that fails (``x = 10 // n`` with ``n == 0``) is one clear
error naming the time and the code, and a violated contract under ``--contracts`` is the run's outcome
(``contract_violation``, with state, time and condition) — in ``run`` and in sweeps."""

from __future__ import annotations

from pathlib import Path

import pytest

from hillclimb.cli import main
from hillclimb.errors import SimulationError
from hillclimb.experiments.spec import Setting, WorldRef
from hillclimb.experiments.tasks import MissionTask, run_task
from runtime.sismic_controller import SismicController
from sim.mission import CONTRACT_VIOLATION, run_missions
from sim.world.builtin import load_world

HOSTILE = Path(__file__).resolve().parent / "fixtures" / "hostile"
VIOLATION = HOSTILE / "contract_violation.yaml"


def test_failing_chart_code_is_a_clear_error(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SimulationError, match=r"t = 0\.000 s.*division or modulo by zero.*x = 10 // n"):
        SismicController(1, chart=HOSTILE / "division_by_zero.yaml")
    assert main(["run", "--chart", str(HOSTILE / "division_by_zero.yaml"), "--max-time", "1"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "division_by_zero.yaml" in err


def test_a_violated_contract_is_the_outcome_of_the_run() -> None:
    ctl = SismicController(2, chart=VIOLATION, contracts=True)
    results = run_missions(load_world("nhc1"), ctl, seeds=[1, 2], max_time=20.0, record=True)
    for r in results:
        assert r.outcome == CONTRACT_VIOLATION
        # A entered at 0, B after 1 s (tick 67 at 15 ms), A again 0.5 s later: the second entry breaks it
        assert r.detail == "invariant 'n < 2' of state A violated at t = 1.515 s"
        # the chart clock runs one period ahead of the tick the inputs belong to (k-th step at k·15 ms)
        assert r.mission_time == pytest.approx(1.5) and r.trace is not None
        assert r.trace.metadata["outcome"] == CONTRACT_VIOLATION
    # without --contracts the same chart runs to its time cap
    plain = run_missions(load_world("nhc1"), SismicController(1, chart=VIOLATION), seeds=[1], max_time=5.0)
    assert plain[0].outcome == "timeout"


def test_a_sweep_records_the_contract_violation() -> None:
    task = MissionTask("h", "hostile", "sismic", str(VIOLATION), True, Setting(()), WorldRef("nhc1", "nhc1"),
                       (3,), "clean", 0.0, 0.0, 20.0)
    (row,) = run_task(task)
    assert row["outcome"] == CONTRACT_VIOLATION and "invariant 'n < 2' of state A" in row["detail"]


def test_run_cli_reports_the_violation(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "--chart", str(VIOLATION), "--contracts", "--max-time", "20"]) == 0
    out = capsys.readouterr().out
    assert "outcome: contract_violation" in out and "invariant 'n < 2' of state A violated" in out


def test_a_contract_violated_by_the_initial_step(tmp_path: Path) -> None:
    """Violated while the controller is built: raised by the first step (sismic's behaviour), or the
    outcome of the run at t = 0 when the mission runner records violations."""
    from sismic.exceptions import InvariantError

    chart = tmp_path / "initial.yaml"
    chart.write_text(VIOLATION.read_text().replace("on entry: n = n + 1", "on entry: n = n + 5"))
    with pytest.raises(InvariantError):
        SismicController(1, chart=chart, contracts=True).step(*_one_tick())
    (r,) = run_missions(load_world("nhc1"), SismicController(1, chart=chart, contracts=True), seeds=[1],
                        max_time=5.0)
    assert r.outcome == CONTRACT_VIOLATION and r.detail.endswith("violated at t = 0.000 s")


def _one_tick() -> tuple[object, object]:
    import numpy as np

    from sim.interface import empty_inputs

    return empty_inputs(1), np.ones(1, dtype=bool)
