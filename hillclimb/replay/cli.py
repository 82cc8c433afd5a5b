"""The ``replay`` subcommand: a trace → one self-contained HTML page."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from hillclimb.errors import TraceError


def replay(
    trace: Annotated[Path, typer.Argument(help="Trace file (.npz) from `hillclimb run --trace`.")],
    output: Annotated[Path, typer.Option("--output", "-o", help="HTML page to write (.html).")],
    world: Annotated[
        str | None,
        typer.Option("--world", "-w", help="Built-in world name or world YAML (default: the trace's world, "
                     "if built in; generated worlds need their file)."),
    ] = None,
    chart: Annotated[
        Path | None,
        typer.Option("--chart", help="Statechart YAML the run used (default: the thesis controller)."),
    ] = None,
    param: Annotated[
        list[str] | None,
        typer.Option("--param", "-p", metavar="NAME=VALUE",
                     help="Parameter override for the drawn chart (default: the trace's parameters)."),
    ] = None,
) -> None:
    """Write a replay page: world, trajectory by phase, robot, statechart with the active state, signals
    and a timeline (play/pause, speed, scrubbing). One HTML file, no network needed."""
    from hillclimb.replay import write_trace_replay
    from sim.trace import Trace
    from statecharts.declarations import parse_param_assignments

    if output.suffix.lower() not in (".html", ".htm"):
        raise TraceError(f"cannot write {output.name}: expected an .html file", field="--output")
    params = parse_param_assignments(param or [])
    write_trace_replay(Trace.load(trace), output, world=world, chart=chart, params=params, source=str(trace))
    typer.echo(f"wrote {output} ({output.stat().st_size / 1e6:.1f} MB)")


def register(app: typer.Typer) -> None:
    app.command("replay")(replay)
