"""to_sismic: the composed model runs in sismic as written, with parameter values applied."""

from __future__ import annotations

from pathlib import Path

from sismic.interpreter import Interpreter

from statecharts.loader import load_chart
from statecharts.to_sismic import to_sismic

CHARTS = Path(__file__).parent / "fixtures" / "charts"


def test_composed_chart_runs_in_sismic() -> None:
    interpreter = Interpreter(
        to_sismic(load_chart(CHARTS / "include_outer.yaml", params={"DRIVE_SPEED": "60"}))
    )
    interpreter.execute_once()
    assert interpreter.configuration == ["controller", "Search", "Forward"]
    assert interpreter.context["leftWheelSpeed"] == 60
    fired = []
    for event in ("tick", "tick", "tick"):
        step = interpreter.queue(event).execute_once()
        fired += [f"{t.source}->{t.target}" for t in step.transitions]
    assert fired == ["Forward->Back", "Back->Search", "Forward->Back"]
    assert interpreter.configuration == ["controller", "Search", "Back"]
    assert (interpreter.context["legs"], interpreter.context["rightWheelSpeed"]) == (3, -60)
    step = interpreter.queue("stop").execute_once()
    assert [f"{t.source}->{t.target}" for t in step.transitions] == ["Search->Done"]
    assert interpreter.context["leftWheelSpeed"] == 0


def test_declarations_reach_the_sismic_context() -> None:
    interpreter = Interpreter(
        to_sismic(load_chart(CHARTS / "declarations.yaml", params={"DRIVE_SPEED": "80"}))
    )
    interpreter.execute_once()
    context = dict(interpreter.context)
    assert context == {
        "DRIVE_SPEED": 80,
        "HILL_THRESHOLD": 0.02,
        "USE_GRID": True,
        "turns": 0,
        "leftWheelSpeed": 80,
        "rightWheelSpeed": 80,
    }
    interpreter.context.update(accelX=0.1, accelY=0.1)  # 0.02 >= 0.02: the hill threshold (thesis 3.2.3)
    step = interpreter.execute_once()
    assert [t.target for t in step.transitions] == ["Turn"]
    assert (interpreter.context["turns"], interpreter.context["leftWheelSpeed"]) == (1, -40)
