"""Simulator subcommands: ``run``, ``show``, ``import-cybersim``, ``worlds``, ``trace``."""

from __future__ import annotations

import json
import math
import os
import signal
import sys
import threading
from collections.abc import Callable
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from hillclimb.errors import SimulationError

if TYPE_CHECKING:
    from sim.interface import Controller
    from sim.mission import MissionResult
    from sim.world.model import World


class ControllerKind(StrEnum):
    sismic = "sismic"
    c = "c"
    bounce = "bounce"


class FaultName(StrEnum):
    clean = "clean"
    thesis = "thesis"


class Odometry(StrEnum):
    thesis = "thesis"
    lab = "lab"


#: the built-in world names for help texts (the files of sim/worlds/, as sim.world.builtin lists them;
#: globbed here so that `--help` does not import the world format and its schema validator; the imported
#: world is sim.world.builtin.IMPORTED's, kept in step by tests/test_cli_json.py)
_WORLDS_DIR = Path(__file__).resolve().parent / "worlds"
BUILTIN_WORLDS = (", ".join(sorted(p.stem for p in _WORLDS_DIR.glob("*.yaml")))
                  + "; ramps-and-hills, imported from the CyberSim folder when first used")


def _check_output_suffix(path: Path, allowed: tuple[str, ...], option: str) -> None:
    if path.suffix.lower() not in allowed:
        raise SimulationError(f"cannot write {path.name}: expected one of {', '.join(allowed)}", field=option)


#: longest mission ``--max-time`` accepted, s (~11.6 days simulated; 1e308 overflowed the tick count)
MAX_MISSION_TIME = 1e6


def _output_folder(path: Path, option: str) -> None:
    """Create the folder of an output file before the mission runs, so an uncreatable or read-only
    folder is one clear error at once instead of a traceback after the simulation (issue 12 item 6)."""
    folder = path.parent
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SimulationError(f"cannot create folder {folder}: {exc.strerror or exc}", field=option) from None
    if not folder.is_dir() or not os.access(folder, os.W_OK):
        raise SimulationError(f"cannot write into folder {folder}", field=option)


def _write_output(option: str, path: Path, write: Callable[[], object]) -> None:
    try:
        write()
    except OSError as exc:
        raise SimulationError(f"cannot write {path}: {exc.strerror or exc}", field=option) from None


def check_mission_files(*, trace: Path | None, plot: Path | None, replay: Path | None) -> None:
    """The ``--trace`` / ``--plot`` / ``--replay`` files of a mission: right suffix, writable folder (checked
    before the mission runs)."""
    for path, suffixes, option in ((trace, (".npz",), "--trace"), (plot, (".png", ".svg", ".pdf"), "--plot"),
                                   (replay, (".html", ".htm"), "--replay")):
        if path is not None:
            _check_output_suffix(path, suffixes, option)
            _output_folder(path, option)


def write_mission_files(recorded: Any, the_world: Any, *, title: str, trace: Path | None, plot: Path | None,
                        replay: Path | None, chart: Path | None, params: Any) -> None:
    """Write a recorded mission's trace, trajectory picture (phases and events drawn) and replay page,
    those of them asked for."""
    if trace is not None:
        _write_output("--trace", trace, lambda: recorded.save(trace))
    if plot is not None:
        from runtime.trace_phases import trace_events, trace_phases
        from sim.world.picture import save_world_picture

        _write_output("--plot", plot, lambda: save_world_picture(
            the_world, plot, trajectory=recorded.xy(), title=title, phases=trace_phases(recorded),
            events=trace_events(recorded)))
    if replay is not None:
        from hillclimb.replay import write_trace_replay

        _write_output("--replay", replay, lambda: write_trace_replay(
            recorded, replay, world=the_world, chart=chart, params=params))


class _Interrupt:
    """SIGINT during a mission: remember it, so the mission stops at a tick boundary and what was
    simulated is still written (issue 12 item 8); a second SIGINT interrupts at once."""

    def __init__(self) -> None:
        self.received = False
        self._previous: Any = None

    def __enter__(self) -> _Interrupt:
        if threading.current_thread() is threading.main_thread():
            self._previous = signal.signal(signal.SIGINT, self._handle)
        return self

    def __exit__(self, *exc: object) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)

    def _handle(self, signum: int, frame: object) -> None:
        if self.received:
            raise KeyboardInterrupt
        self.received = True

    def __call__(self) -> bool:
        return self.received


def run(
    controller: Annotated[
        ControllerKind, typer.Option("--controller", "-c", help="Which controller drives the robot.")
    ] = ControllerKind.sismic,
    world: Annotated[
        str,
        typer.Option(
            "--world",
            "-w",
            help=f"Built-in world ({BUILTIN_WORLDS}) or a world YAML file.",
        ),
    ] = "nhc1",
    seed: Annotated[
        int, typer.Option("--seed", "-s", help="Seed of the run (faults, jitter, bounce turns).")
    ] = 1,
    chart: Annotated[
        Path | None, typer.Option("--chart", help="Statechart YAML (default: the thesis controller).")
    ] = None,
    param: Annotated[
        list[str] | None,
        typer.Option(
            "--param",
            "-p",
            metavar="NAME=VALUE",
            help="Override a chart parameter, e.g. DRIVE_SPEED=80 (repeatable).",
        ),
    ] = None,
    faults: Annotated[FaultName, typer.Option("--faults", help="Sensor fault profile.")] = FaultName.clean,
    odometry: Annotated[
        Odometry, typer.Option("--odometry", help="netDistance/netAngle convention (SPEC §3).")
    ] = Odometry.thesis,
    max_time: Annotated[
        float, typer.Option("--max-time", min=0.1, help="Time cap in simulated seconds.")
    ] = 3600.0,
    contracts: Annotated[
        bool, typer.Option("--contracts/--no-contracts", help="Check sismic contracts.")
    ] = False,
    trace: Annotated[
        Path | None, typer.Option("--trace", help="Write the trace of every tick here (.npz).")
    ] = None,
    plot: Annotated[
        Path | None, typer.Option("--plot", help="Draw the trajectory over the world (.png/.svg).")
    ] = None,
    replay: Annotated[
        Path | None,
        typer.Option("--replay", help="Write the mission replay page (.html; see `hillclimb replay`)."),
    ] = None,
    jitter: Annotated[
        bool,
        typer.Option(
            "--jitter/--no-jitter",
            help="Perturb the start pose slightly (2 cm, 2°), seeded by --seed, as the sweeps do.",
        ),
    ] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print the result as one JSON object.")] = False,
    sim: Annotated[
        list[str] | None,
        typer.Option(
            "--sim",
            metavar="KEY=VALUE",
            help="Change a simulator setting, e.g. wheel_accel=1.0, contact_decel_time=0.06, "
            "faults.accel_noise_sd=0.01 (repeatable; README, The simulator).",
        ),
    ] = None,
) -> None:
    """Run one mission and print its outcome, search time and mission time."""
    from sim.config import SimConfig, apply_settings, parse_assignments
    from sim.controllers import create_controller
    from sim.faults import FaultProfile
    from sim.mission import run_missions
    from sim.world.builtin import load_world
    from statecharts.declarations import parse_param_assignments

    params = parse_param_assignments(param or [])
    if not (math.isfinite(max_time) and max_time <= MAX_MISSION_TIME):
        raise SimulationError(
            f"must be a finite number of seconds up to {MAX_MISSION_TIME:g}, got {max_time!r}",
            field="--max-time",
        )
    check_mission_files(trace=trace, plot=plot, replay=replay)
    the_world = load_world(world)
    ctl = create_controller(controller.value, n=1, chart=chart, params=params, contracts=contracts, seed=seed)
    config, profile = apply_settings(parse_assignments(sim or []), SimConfig(odometry=odometry.value),
                                     FaultProfile.named(faults.value))
    start_poses = None
    if jitter:
        from sim.mission import start_jitter

        start_poses = [
            start_jitter(the_world, seed=seed, position_sd=0.02, heading_sd=math.radians(2.0), config=config)
        ]
    record = trace is not None or plot is not None or replay is not None
    with _Interrupt() as interrupt:
        results = _run_with_progress(
            run_missions,
            the_world,
            ctl,
            seeds=[seed],
            config=config,
            faults=profile,
            max_time=max_time,
            record=record,
            start_poses=start_poses,
            quiet=as_json,
            stop=interrupt,
        )
    result = results[0]
    if result.trace is not None:
        title = (
            f"{the_world.name} · {controller.value} · seed {seed}: {result.outcome}"
            f" after {result.mission_time:.0f} s"
        )
        write_mission_files(result.trace, the_world, title=title, trace=trace, plot=plot, replay=replay,
                            chart=chart, params=params)
    if interrupt.received:
        typer.echo(
            f"interrupted at {result.mission_time:.1f} s simulated"
            + (f"; trace written to {trace} (marked interrupted)" if trace is not None else ""),
            err=True,
        )
        raise typer.Exit(130)
    summary = {
        "world": the_world.name,
        "controller": controller.value,
        "seed": seed,
        "params": params,
        "faults": faults.value,
        **({"sim": parse_assignments(sim)} if sim else {}),
        **result.to_dict(),
    }
    summary.pop("trace", None)
    if as_json:
        typer.echo(json.dumps(summary, sort_keys=True))
        return
    search = "—" if result.search_time is None else f"{result.search_time:.1f} s"
    typer.echo(f"outcome: {result.outcome}")
    typer.echo(f"search time: {search}   mission time: {result.mission_time:.1f} s")
    typer.echo(f"collisions: {result.collisions}   distance driven: {result.distance:.2f} m")
    if result.detail:
        typer.echo(f"detail: {result.detail}")
    if trace is not None:
        typer.echo(f"trace: {trace}")
    if plot is not None:
        typer.echo(f"picture: {plot}")
    if replay is not None:
        typer.echo(f"replay: {replay}")


def _run_with_progress(
    run_missions: Callable[..., list[MissionResult]],
    world: World,
    ctl: Controller,
    *,
    quiet: bool,
    max_time: float,
    **kwargs: Any,
) -> list[MissionResult]:
    """One mission with a progress bar over simulated time (hidden for --json or when not a terminal)."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    if quiet or not sys.stderr.isatty():
        return run_missions(world, ctl, max_time=max_time, **kwargs)
    with Progress(
        TextColumn("[bold]simulating"),
        BarColumn(),
        TextColumn("{task.completed:.0f}/{task.total:.0f} s"),
        TimeElapsedColumn(),
        transient=True,
    ) as bar:
        task = bar.add_task("mission", total=max_time)
        return run_missions(
            world, ctl, max_time=max_time, progress=lambda t: bar.update(task, completed=t), **kwargs
        )


def show(
    world: Annotated[str, typer.Argument(help=f"Built-in world ({BUILTIN_WORLDS}) or world YAML file.")],
    output: Annotated[Path, typer.Option("--output", "-o", help="Picture to write (.png, .svg or .pdf).")],
) -> None:
    """Draw a world from above: heights shaded, ramp slope direction, start pose."""
    from sim.world.builtin import load_world
    from sim.world.picture import save_world_picture

    _check_output_suffix(output, (".png", ".svg", ".pdf"), "--output")
    the_world = load_world(world)
    _output_folder(output, "--output")
    _write_output("--output", output, lambda: save_world_picture(the_world, output, title=the_world.name))
    typer.echo(f"wrote {output}")


def import_cybersim(
    xml: Annotated[Path, typer.Argument(help="CyberSim environment file (LabVIEW LVData XML).")],
    output: Annotated[Path, typer.Option("--output", "-o", help="World YAML to write.")],
) -> None:
    """Convert a CyberSim environment (XML plus the STL scene it names) into a world file."""
    from sim.world.cybersim import import_cybersim as do_import
    from sim.world.format import save_world

    the_world, warnings = do_import(xml)
    for warning in warnings:
        typer.echo(f"warning: {warning}", err=True)
    _output_folder(output, "--output")
    save_world(the_world, output)
    ramps = the_world.ramps()
    typer.echo(
        f"wrote {output}: {len(the_world.solids)} solids, {len(the_world.boxes)} boxes, {len(ramps)} ramp(s)"
    )


worlds_app = typer.Typer(help="Built-in and generated worlds.", no_args_is_help=True)


@worlds_app.command("list")
def worlds_list(
    as_json: Annotated[bool, typer.Option("--json", help="Print the worlds as one JSON array.")] = False,
) -> None:
    """List the built-in worlds."""
    from sim.world.builtin import builtin_world_names, load_world

    rows = []
    for name in builtin_world_names():
        w = load_world(name)
        rows.append(
            {
                "name": name,
                "arena": list(w.arena),
                "width": w.arena[2] - w.arena[0],
                "depth": w.arena[3] - w.arena[1],
                "solids": len(w.solids),
                "boxes": len(w.boxes),
                "ramps": len(w.ramps()),
            }
        )
    if as_json:
        typer.echo(json.dumps(rows, indent=1))
        return
    for row in rows:
        typer.echo(
            f"{row['name']:18s} {row['width']:.1f} × {row['depth']:.1f} m, "
            f"{row['solids']} solids, {row['boxes']} boxes, {row['ramps']} ramp(s)"
        )


@worlds_app.command("generate")
def worlds_generate(
    seed: Annotated[int, typer.Option("--seed", help="Seed: the same seed gives the same world.")],
    output: Annotated[Path, typer.Option("--output", "-o", help="World YAML to write.")],
    width: Annotated[float, typer.Option("--width", min=2.0, max=50.0, help="Room width (m).")] = 6.4,
    depth: Annotated[float, typer.Option("--depth", min=2.0, max=50.0, help="Room depth (m).")] = 6.4,
    blocks: Annotated[int, typer.Option("--blocks", min=0, max=40, help="Number of random blocks.")] = 4,
    box_on_ramp: Annotated[
        bool | None,
        typer.Option(
            "--box-on-ramp/--no-box-on-ramp", help="Force a box on the ramp on or off (default: random)."
        ),
    ] = None,
    picture: Annotated[
        Path | None, typer.Option("--picture", help="Also draw the world (.png/.svg).")
    ] = None,
    family: Annotated[
        str | None,
        typer.Option(
            "--family",
            help="A kind of the world family: classic, large (8–15 m rooms, many larger blocks), passages "
            "(interior walls with narrow doorways), cluttered-ramp (1–3 boxes on the ramp), decoys (the hill "
            "and 1–2 dead-end ramps), or mixed (the kind drawn from the seed). Overrides "
            "--width/--depth/--blocks/--box-on-ramp.",
        ),
    ] = None,
) -> None:
    """Generate a random solvable world (the start can reach the ramp's foot)."""
    from sim.world.format import save_world
    from sim.world.generate import generate_world

    the_world = generate_world(
        seed=seed, room=(width, depth), n_blocks=blocks, box_on_ramp=box_on_ramp, family=family
    )
    output.parent.mkdir(parents=True, exist_ok=True)
    save_world(the_world, output)
    typer.echo(f"wrote {output}")
    if picture is not None:
        from sim.world.picture import save_world_picture

        _check_output_suffix(picture, (".png", ".svg", ".pdf"), "--picture")
        save_world_picture(the_world, picture, title=the_world.name)
        typer.echo(f"wrote {picture}")


@worlds_app.command("limit")
def worlds_limit(
    worlds: Annotated[list[str], typer.Argument(help="Built-in world names or world files.")],
    as_json: Annotated[bool, typer.Option("--json", help="Print the limits as JSON.")] = False,
) -> None:
    """The physical limit of each world's mission: shortest floor path to the ramp's foot, up the fall
    line to the top edge and back down, at 500 mm/s (a lower bound for any controller's mission time);
    and the ramp's clearance: how much wider than the robot the narrowest way up between the boxes on
    it is (margin on the disc's radius, up to 20 cm)."""
    from sim.world.builtin import load_world
    from sim.world.limits import physical_limit, ramp_clearance

    rows: list[dict[str, Any]] = []
    for name in worlds:
        world = load_world(name)
        limit = physical_limit(world)
        rows.append({"world": name, **limit.to_dict(), "ramp_clearance_m": ramp_clearance(world)})
    if as_json:
        typer.echo(json.dumps(rows, indent=1))
        return
    typer.echo(f"{'world':32s} {'floor path':>11s} {'ramp up+down':>13s} {'limit':>8s} {'clearance':>10s}")
    for row in rows:
        typer.echo(
            f"{row['world']:32s} {row['floor_path_m']:9.2f} m {row['ramp_run_m']:11.2f} m "
            f"{row['seconds']:6.1f} s {100 * row['ramp_clearance_m']:7.0f} cm"
        )


trace_app = typer.Typer(help="Recorded traces: check properties, summarise.", no_args_is_help=True)


@trace_app.command("check")
def trace_check(
    traces: Annotated[list[Path], typer.Argument(help="Trace files (.npz) from `hillclimb run --trace`.")],
    as_json: Annotated[bool, typer.Option("--json", help="Print violations as JSON.")] = False,
) -> None:
    """Check the thesis controller's trace properties; exit 1 when any is violated."""
    from runtime.trace_properties import Violation, check_trace
    from sim.trace import Trace

    all_violations: list[tuple[Path, Violation]] = []
    for path in traces:
        tr = Trace.load(path)
        violations = check_trace(tr)
        all_violations.extend((path, v) for v in violations)
        if not as_json:
            status = "ok" if not violations else f"{len(violations)} violation(s)"
            typer.echo(f"{path}: {len(tr)} ticks, {status}")
            for v in violations:
                typer.echo(f"  {v}")
    if as_json:
        typer.echo(json.dumps([{"trace": str(p), **v.to_dict()} for p, v in all_violations], indent=1))
    if all_violations:
        raise typer.Exit(1)


@trace_app.command("show")
def trace_show(
    trace: Annotated[Path, typer.Argument(help="Trace file (.npz).")],
    as_json: Annotated[
        bool, typer.Option("--json", help="Print metadata, ticks and ticks per state as one JSON object.")
    ] = False,
) -> None:
    """Summarise a trace: metadata, duration, states visited."""
    from collections import Counter

    from sim.trace import Trace

    tr = Trace.load(trace)
    counts = Counter(tr.states())
    if as_json:
        summary = {
            "trace": str(trace),
            "metadata": tr.metadata,
            "ticks": len(tr),
            "states": dict(counts.most_common()),
        }
        typer.echo(json.dumps(summary, indent=1, default=str))
        return
    for key, value in sorted(tr.metadata.items()):
        typer.echo(f"{key}: {value}")
    typer.echo(f"ticks: {len(tr)}")
    for state, ticks in counts.most_common():
        typer.echo(f"  {state:40s} {ticks:8d} ticks")


def register(app: typer.Typer) -> None:
    app.command("run")(run)
    app.command("show")(show)
    app.command("import-cybersim")(import_cybersim)
    app.add_typer(worlds_app, name="worlds")
    app.add_typer(trace_app, name="trace")
