"""Simulator settings a user can change (issue 9 item 6): ``--sim KEY=VALUE`` on run/sweep, a spec's
``sim:`` block and ``sim.*`` keys in its settings, validated with one clear error each."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from hillclimb.errors import ExperimentError, SimulationError
from hillclimb.experiments.spec import load_spec
from hillclimb.experiments.tasks import MissionTask, controller_params, sim_of
from sim.config import SimConfig, apply_settings, parse_assignments
from sim.faults import FaultProfile
from sim.mission import run_missions
from sim.world.builtin import load_world

SPEC = """\
name: small
controller:
  kind: c
sim:
  contact_decel_time: 0.06
settings:
  - {DRIVE_SPEED: 40}
  - {DRIVE_SPEED: 40, sim.wheel_accel: 2.0, sim.faults.accel_noise_sd: 0.02}
worlds: [nhc1]
seeds: 2
faults: thesis
max_time: 30
"""


def test_settings_reach_the_simulator_config_and_the_fault_profile() -> None:
    config, faults = apply_settings(
        {"wheel_accel": "1.5", "sim.contact_decel_time": 0.015, "faults.accel_noise_sd": "0.01"},
        SimConfig(), FaultProfile.named("thesis"))
    assert (config.wheel_accel, config.contact_decel_time, faults.accel_noise_sd) == (1.5, 0.015, 0.01)
    assert faults.wall_range_sd == FaultProfile.named("thesis").wall_range_sd  # the rest is kept


@pytest.mark.parametrize(
    ("values", "field", "words"),
    [
        ({"wheel_acceleration": 1}, "wheel_acceleration", "unknown simulator setting"),
        ({"wheel_accel": "fast"}, "wheel_accel", "expected a number"),
        ({"wheel_accel": -1.0}, "wheel_accel", "positive"),
        ({"substeps": "1.5"}, "substeps", "integer"),
        ({"end_on_false_hill": "maybe"}, "end_on_false_hill", "true or false"),
        ({"faults.accel_noise": 0.01}, "faults.accel_noise", "unknown fault-profile field"),
        ({"faults.accel_noise_sd": -0.01}, "faults.accel_noise_sd", "non-negative"),
    ],
)
def test_bad_settings_name_the_field(values: dict, field: str, words: str) -> None:
    with pytest.raises(SimulationError) as info:
        apply_settings(values, SimConfig(), FaultProfile())
    assert info.value.location.field == field and words in info.value.message


def test_assignments_need_key_and_value() -> None:
    pairs = parse_assignments(["wheel_accel=1.0", " top_zone = 0.1 "])
    assert pairs == {"wheel_accel": "1.0", "top_zone": "0.1"}
    with pytest.raises(SimulationError, match="expected KEY=VALUE"):
        parse_assignments(["wheel_accel"])


def test_spec_sim_block_and_setting_keys_apply_per_run(tmp_path: Path) -> None:
    path = tmp_path / "spec.yaml"
    path.write_text(SPEC)
    spec = load_spec(path)
    assert spec.sim == (("contact_decel_time", 0.06),)
    plain, varied = (MissionTask.of(spec, s, spec.worlds[0], (0, 1)) for s in spec.settings)
    assert controller_params(varied.setting) == {"DRIVE_SPEED": "40"}  # sim keys are not chart params
    config, faults = sim_of(varied)
    assert (config.contact_decel_time, config.wheel_accel, faults.accel_noise_sd) == (0.06, 2.0, 0.02)
    config, faults = sim_of(plain)
    assert (config.wheel_accel, faults.accel_noise_sd) == (0.5, 0.003)
    # the block is part of the run conditions; a spec without one keeps its old hash
    other = SPEC.replace("  contact_decel_time: 0.06\n", "  top_zone: 0.2\n")
    assert spec.hash != load_spec(_write(tmp_path, other)).hash
    assert "sim" not in load_spec("thesis-4.3").identity()


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "other.yaml"
    path.write_text(text)
    return path


def test_spec_errors_name_file_line_and_field(tmp_path: Path) -> None:
    with pytest.raises(ExperimentError) as info:
        load_spec(_write(tmp_path, SPEC.replace("contact_decel_time: 0.06", "contact_decel_time: -1")))
    assert info.value.location.field == "sim" and info.value.location.line == 4
    assert "contact_decel_time" in info.value.message
    with pytest.raises(ExperimentError) as info:
        load_spec(_write(tmp_path, SPEC.replace("sim.wheel_accel", "sim.wheel_speed")))
    assert info.value.location.field == "settings" and "wheel_speed" in info.value.message


def test_wheel_acceleration_changes_the_mission() -> None:
    world = load_world("nhc1")
    faster = apply_settings({"wheel_accel": 2.0}, SimConfig(), FaultProfile())[0]
    runs = [run_missions(world, _bounce(), seeds=[1], max_time=20.0, config=config)[0]
            for config in (SimConfig(), faster)]
    assert runs[0].distance != runs[1].distance


def _bounce():  # type: ignore[no-untyped-def]
    from sim.controllers import create_controller

    return create_controller("bounce", n=1, seed=1)


def test_cli_run_rejects_a_bad_setting_with_one_line() -> None:
    entry = "import sys; from hillclimb.cli import main; sys.exit(main())"
    args = ["run", "-c", "bounce", "--max-time", "1", "--sim", "wheel_accel=fast"]
    out = subprocess.run([sys.executable, "-c", entry, *args], capture_output=True, text=True)
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert out.stderr.strip().splitlines()[-1] == "error: wheel_accel: expected a number, got 'fast'"


def test_a_stored_mission_is_found_by_world_seed_and_setting_key() -> None:
    """MissionTask.find: the task the sweep ran for one (world, setting) row, or one clear error."""
    spec = load_spec("improved-ablation-round8")
    task = MissionTask.find(spec, 2134, "RAY_MIN_FREE=3")
    assert (task.world.seed, task.setting.key, task.seeds) == (2134, "RAY_MIN_FREE=3", (0,))
    assert task.spec_hash == spec.hash and MissionTask.find(spec, 2134).setting.key == ""
    with pytest.raises(ExperimentError, match="no generated world with seed 1"):
        MissionTask.find(spec, 1)
    with pytest.raises(ExperimentError, match="no setting 'RAY_MIN_FREE=4'"):
        MissionTask.find(spec, 2134, "RAY_MIN_FREE=4")
