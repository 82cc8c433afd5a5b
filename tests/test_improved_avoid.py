"""The third round's smaller detours on the hill (improved.yaml AVOID_TURN 30, GIVE_UP 30; docs/improved.md).

The worlds are fixed by geometry, not by outcome: every design world of ``design2-improved`` (seeds
2200-2599) whose hill leaves under 3 cm of clearance between the boxes on it
(:func:`sim.world.limits.ramp_clearance`), run as that spec runs them (thesis faults, 5 cm / 10 deg
jitter, 3 600 s, generated C). Measured with the fourth round's search: the committed chart succeeds in
40 of the 49; with the second round's 60 deg detours and GIVE_UP 20 (17 cm sideways per detour) in 28
(climb_failed 11: zig-zags in front of the gap until it gives up; timeout 9). With the third round's
search it was 44 vs 31 - the search decides how a robot arrives at the boxes, so which worlds fail
moves with it; the gap between the two detours stays.
"""

from __future__ import annotations

from hillclimb.experiments.spec import load_spec, make_setting
from hillclimb.experiments.tasks import MissionTask, load_task_world, run_batch_of
from sim.world.limits import ramp_clearance


def test_small_detours_pass_the_narrow_gaps_the_old_ones_did_not() -> None:
    spec = load_spec("design2-improved")
    tight = [w for w in spec.worlds if w.seed is not None and ramp_clearance(load_task_world(w)) < 0.03]
    assert len(tight) == 49
    outcomes: dict[str, list[str]] = {}
    second_round = make_setting({"AVOID_TURN": 60, "GIVE_UP": 20})
    for label, setting in (("third", spec.settings[0]), ("second", second_round)):
        tasks = tuple(MissionTask.of(spec, setting, w, (0,)) for w in tight)
        outcomes[label] = [r.outcome for r in run_batch_of(tasks)]
    third, second = outcomes["third"].count("success"), outcomes["second"].count("success")
    assert third >= second + 8, (third, second)
    assert outcomes["second"].count("climb_failed") > outcomes["third"].count("climb_failed")
