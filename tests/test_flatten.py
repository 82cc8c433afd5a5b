"""``hillclimb flatten``: the composed chart as plain sismic YAML (issue 10 item 6)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from sismic.interpreter import Interpreter
from sismic.io import import_from_yaml

from hillclimb.cli import main
from runtime.navigation import Navigation
from runtime.sismic_controller import MATH, SismicController
from sim.interface import INPUTS_DTYPE, empty_inputs
from statecharts.loader import load_chart

REPO = Path(__file__).resolve().parent.parent
CHARTS = REPO / "tests" / "fixtures" / "charts"
CONTROLLER = REPO / "statecharts" / "charts" / "controller.yaml"


def test_flatten_to_stdout_composes_includes_and_params(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["flatten", str(CHARTS / "include_outer.yaml"), "-o", "-", "-p", "DRIVE_SPEED=55"]) == 0
    text = capsys.readouterr().out
    assert "include:" not in text
    chart = import_from_yaml(text)
    entry = chart.state_for("Forward").on_entry.strip()  # type: ignore[attr-defined]
    assert entry == "leftWheelSpeed = DRIVE_SPEED\nrightWheelSpeed = DRIVE_SPEED"
    interp = Interpreter(chart)
    interp.execute_once()
    assert interp.context["DRIVE_SPEED"] == 55 and interp.context["legs"] == 0
    interp.queue("tick")
    interp.execute_once()
    assert interp.configuration == ["controller", "Search", "Back"] and interp.context["legs"] == 1


def test_flatten_refuses_what_it_could_not_write_faithfully(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["flatten", str(CHARTS / "bad_preamble.yaml"), "-o", str(tmp_path / "f.yaml")]) == 2
    assert "preamble: only declarations" in capsys.readouterr().err
    assert not (tmp_path / "f.yaml").exists()
    assert main(["flatten", str(CONTROLLER), "-o", str(tmp_path / "no" / "f.yaml")]) == 2
    assert "cannot write the flattened chart" in capsys.readouterr().err


def test_sismic_runs_the_flattened_thesis_controller_like_the_project(tmp_path: Path) -> None:
    flat = tmp_path / "flat.yaml"
    assert main(["flatten", str(CONTROLLER), "-o", str(flat), "-p", "DRIVE_SPEED=60"]) == 0
    model = load_chart(CONTROLLER, params={"DRIVE_SPEED": "60"})
    ours = SismicController(1, params={"DRIVE_SPEED": "60"})
    # plain sismic on the flattened file, set up as the file's header says (navigation in the context)
    theirs = Interpreter(import_from_yaml(flat.read_text()), initial_context={"math": MATH})
    ctx = theirs._evaluator._context
    ctx.update(Navigation.from_parameters(ctx, used=model.navigation_used).functions())
    ctx.update(dict.fromkeys(INPUTS_DTYPE.names or (), 0))
    theirs.execute_once()
    rng = np.random.default_rng(7)
    inputs = empty_inputs(1)
    fields = sorted(model.inputs_used)
    visited = set()
    for tick in range(1, 301):
        inputs["play"] = 1 if tick in (2, 150, 160) else 0
        inputs["bumpLeft"] = rng.random() < 0.05
        inputs["wallSignal"] = int(rng.integers(0, 1000))
        inputs["netDistance"] += 2
        inputs["netAngle"] = int(rng.integers(-180, 180))
        left, right = ours.step(inputs, np.ones(1, bool))
        ctx.update({f: inputs[f].item() for f in fields})
        theirs.clock._time = tick * ours.period_s
        theirs.execute_once()
        leaves = "+".join(sorted(theirs._statechart.leaf_for(list(theirs._configuration))))
        assert (leaves, ctx["leftWheelSpeed"], ctx["rightWheelSpeed"]) == (
            ours.states()[0],
            int(left[0]),
            int(right[0]),
        ), f"tick {tick}"
        visited.add(leaves)
    assert len(visited) >= 4  # the walk leaves Paused and moves through the search machine
