"""The third round's smaller detours on the hill (improved.yaml AVOID_TURN 30, GIVE_UP 30; docs/improved.md).

The worlds are fixed by geometry, not by outcome: every design world of ``design2-improved`` among
seeds 2200-2299 whose hill leaves under 3 cm of clearance between the boxes on it
(:func:`sim.world.limits.ramp_clearance`), run as that spec runs them (thesis faults, 5 cm / 10 deg
jitter, 3 600 s, generated C). Measured: the committed chart climbs all 11; with the second round's
60 deg detours and GIVE_UP 20 (17 cm sideways per detour) it fails 2 of them (climb_failed: zig-zags in
front of the gap until it gives up).
"""

from __future__ import annotations

from hillclimb.experiments.spec import load_spec, make_setting
from hillclimb.experiments.tasks import MissionTask, load_task_world, run_batch_of
from sim.world.limits import ramp_clearance


def test_small_detours_pass_the_narrow_gaps_the_old_ones_did_not() -> None:
    spec = load_spec("design2-improved")
    tight = [w for w in spec.worlds if w.seed is not None and w.seed < 2300
             and ramp_clearance(load_task_world(w)) < 0.03]
    assert len(tight) == 11
    outcomes: dict[str, list[str]] = {}
    second_round = make_setting({"AVOID_TURN": 60, "GIVE_UP": 20})
    for label, setting in (("third", spec.settings[0]), ("second", second_round)):
        tasks = tuple(MissionTask.of(spec, setting, w, (0,)) for w in tight)
        outcomes[label] = [r.outcome for r in run_batch_of(tasks)]
    assert outcomes["third"] == ["success"] * len(tight), outcomes["third"]
    assert outcomes["second"].count("success") < len(tight), outcomes["second"]
    assert set(outcomes["second"]) <= {"success", "climb_failed"}
