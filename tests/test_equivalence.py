"""Back-to-back equivalence of sismic and the generated C (SPEC §7), reduced: short time caps.

The full run is ``hillclimb equivalence --worlds nhc1,nhc3 --generated 20 --faults clean,thesis``.
"""

from __future__ import annotations

import pytest

from generator.equivalence import EquivalenceCase, Lockstep, load_case_world, run_case, run_cases
from hillclimb.errors import SimulationError
from runtime.sismic_controller import SismicController
from runtime.trace_properties import check_trace
from sim.config import SimConfig
from sim.controllers import create_controller
from sim.mission import run_missions
from sim.world.builtin import load_world

#: (case, time cap s): nhc1 runs past the pause at 60 s and the resume at 65 s (deep history)
REDUCED = [
    (EquivalenceCase("nhc1", "clean", 1), 80.0),
    (EquivalenceCase("nhc3", "thesis", 2), 40.0),
    (EquivalenceCase("generated:1", "clean", 1), 40.0),
    (EquivalenceCase("generated:2", "thesis", 3), 40.0),
]


def test_lockstep_of_identical_controllers_compares_every_tick() -> None:
    report = run_case(EquivalenceCase("nhc1", "thesis", 1), max_time=3.0,
                      candidate=lambda: SismicController(1))
    assert report.equivalent and report.outcome == "timeout"
    assert report.ticks == 200  # 3 s / 15 ms
    assert "identical" in report.summary()


def test_first_divergence_is_reported_with_both_sides() -> None:
    """DRIVE_SPEED 41 instead of 40: both enter Drive on the same tick (after the play press at 0.5 s is
    released), only the wheel speeds differ."""
    report = run_case(EquivalenceCase("generated:3", "clean", 1), max_time=5.0,
                      candidate=lambda: SismicController(1, params={"DRIVE_SPEED": "41"}))
    d = report.divergence
    assert d is not None and not report.equivalent
    assert d.what == "wheel speeds"
    assert d.before == ("Resuming", "Resuming") and d.after == ("Drive", "Drive")
    assert d.wheels == ((40, 40), (41, 41))
    assert 0.5 < d.time < 1.0 and d.tick == report.ticks + 1
    assert d.inputs["play"] == 0 and d.inputs["accelZ"] == 1.0
    text = report.divergence_text()
    assert "first divergence at tick" in text and "sismic (40, 40)   C (41, 41)" in text


def test_bad_case_names_are_clear_errors() -> None:
    with pytest.raises(SimulationError, match="generated:SEED"):
        load_case_world("generated:x")
    with pytest.raises(SimulationError, match="max_time"):
        run_cases([], max_time=0.0)
    with pytest.raises(SimulationError, match="robots"):
        Lockstep(SismicController(1), SismicController(2))


@pytest.mark.parametrize(("case", "max_time"), REDUCED, ids=[c.label() for c, _ in REDUCED])
def test_sismic_and_c_give_identical_traces(case: EquivalenceCase, max_time: float) -> None:
    report = run_case(case, max_time=max_time)
    assert report.equivalent, report.divergence_text()
    assert {"Paused Ready", "Resuming", "Drive"} <= report.visited
    if max_time > 65.0:  # paused at 60 s, resumed at 65 s: the deep history was compared too
        resumed = [tick for tick, label in report.changes if label == "Resuming"]
        assert len(resumed) == 2 and 60.0 < resumed[1] * 0.015 < 66.0
    # every tick of the mission was compared (a timeout runs to the cap: 15 ms ticks)
    assert abs(report.ticks - max_time / 0.015) <= 1 or report.outcome != "timeout"


def test_trace_properties_hold_on_c_traces() -> None:
    ctl = create_controller("c", n=2)
    results = run_missions(load_world("nhc1"), ctl, seeds=[1, 2], config=SimConfig(play_presses=(0.5,)),
                           faults="thesis", max_time=60.0, record=True)
    for result in results:
        assert result.trace is not None and len(result.trace) == 4000
        assert len(set(result.trace.states())) > 2  # it left the pause and drove
        assert check_trace(result.trace) == []
