"""The small Python API: load a chart, run a mission, draw a chart, replay a mission.

Four functions cover what the command line does most, for scripts and notebooks. In Jupyter a chart
shows its diagram and a trace its replay page by themselves (``_repr_svg_``, ``_repr_html_``).

>>> from hillclimb.api import load_chart, render, replay, run_mission
>>> chart = load_chart()                      # the thesis controller (statecharts/charts/controller.yaml)
>>> chart.name
'Hill climbing controller'
>>> chart.declarations["DRIVE_SPEED"].value   # mm/s, thesis 4.3
40
>>> load_chart(params={"DRIVE_SPEED": 80}).declarations["DRIVE_SPEED"].value
80

Run 30 simulated seconds in the thesis world NHC1 (seeded: the same call gives the same trace):

>>> result = run_mission("nhc1", seed=1, max_time=30)
>>> result.outcome
'timeout'
>>> len(result.trace)                         # one row per 15 ms control period
2000
>>> result.trace.states()[0], result.trace.states()[100]
('Resuming', 'Drive')

Draw the chart and write the replay page (one self-contained HTML file):

>>> import tempfile, pathlib
>>> out = pathlib.Path(tempfile.mkdtemp())
>>> render(chart, out / "controller.svg").read_text()[:4]
'<?xm'
>>> render("statecharts/charts/climb.yaml", out / "climb.puml").suffix
'.puml'
>>> page = replay(result, out / "replay.html")
>>> "<svg" in page.read_text() and page.stat().st_size < 1_000_000
True
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from sim.mission import MissionResult
    from sim.trace import Trace
    from sim.world.model import World
    from statecharts.model import ChartModel

__all__ = ["load_chart", "render", "replay", "run_mission"]


def load_chart(path: str | Path | None = None, *, params: Mapping[str, object] | None = None) -> ChartModel:
    """Parse, compose and check a statechart YAML (default: the thesis controller).

    :param params: parameter overrides, ``{"DRIVE_SPEED": 80}`` (as ``--param DRIVE_SPEED=80``).
    :raises ChartError: the chart is malformed or outside the C-translatable subset.
    :raises ParameterError: an unknown parameter or a bad value.
    """
    from hillclimb.replay.sources import DEFAULT_CHART
    from statecharts.loader import load_chart as load

    overrides = {str(k): str(v) for k, v in (params or {}).items()}
    return load(path if path is not None else DEFAULT_CHART, params=overrides)


def run_mission(world: str | Path | World = "nhc1", *, controller: str = "sismic",
                chart: str | Path | None = None, params: Mapping[str, object] | None = None, seed: int = 1,
                max_time: float = 3600.0, faults: str = "clean", record: bool = True) -> MissionResult:
    """Run one closed-loop mission, as ``hillclimb run`` does.

    :param world: a built-in world name (``nhc1``, ``nhc3``, …), a world YAML file or a ``World``.
    :param controller: ``sismic`` (the YAML interpreted), ``c`` (the generated C) or ``bounce``.
    :param record: keep the trace of every tick in ``result.trace``.
    :returns: outcome, search and mission time, collisions, distance, and the trace.
    """
    from sim.controllers import create_controller
    from sim.mission import run_missions
    from sim.world.builtin import load_world
    from sim.world.model import World

    the_world = world if isinstance(world, World) else load_world(world)
    overrides = {str(k): str(v) for k, v in (params or {}).items()}
    ctl = create_controller(controller, n=1, chart=Path(chart) if chart is not None else None,
                            params=overrides, seed=seed)
    return run_missions(the_world, ctl, seeds=[seed], faults=faults, max_time=max_time, record=record)[0]


def render(chart: ChartModel | str | Path, path: str | Path, *, machine: str | None = None,
           rankdir: str = "TB") -> Path:
    """Draw a chart (a model or a YAML file) to ``path``: ``.svg``, ``.png``, ``.pdf``, ``.dot`` or
    ``.puml``, as ``hillclimb render``; ``machine`` draws only that compound state."""
    from statecharts.loader import load_chart as load
    from statecharts.model import ChartModel
    from statecharts.render import render_chart

    model = chart if isinstance(chart, ChartModel) else load(chart, lenient=True)
    if machine is not None:
        model = model.machine(machine)
    return render_chart(model, path, rankdir=rankdir)


def replay(mission: MissionResult | Trace, path: str | Path, *, world: World | str | Path | None = None,
           chart: str | Path | None = None) -> Path:
    """Write the replay page of a mission (its result or its trace) to ``path``, as ``hillclimb
    replay``. The world and chart default to the ones the trace names (a generated world must be
    given)."""
    from hillclimb.errors import TraceError
    from hillclimb.replay import write_trace_replay
    from sim.trace import Trace

    trace = mission if isinstance(mission, Trace) else mission.trace
    if trace is None:
        raise TraceError("the mission was run without record=True, so it has no trace to replay")
    return write_trace_replay(trace, path, world=world, chart=chart)
