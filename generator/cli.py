"""Generator subcommands: ``generate`` (YAML → C folder), ``build`` (C folder → shared library / DLL) and
``equivalence`` (sismic vs C, back to back, SPEC §7)."""

from __future__ import annotations

import dataclasses
import json
import shutil
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from hillclimb.errors import BuildError, GenerationError, SimulationError

if TYPE_CHECKING:
    from generator.equivalence import EquivalenceReport

#: the lab's headers a --lab-headers folder must hold (SPEC §4)
LAB_HEADERS = ("irobotNavigationStatechart.h", "irobotSensorTypes.h", "irobotTypes.h")


class Target(StrEnum):
    linux = "linux"
    windows = "windows"
    windows32 = "windows32"


class Compiler(StrEnum):
    gcc = "gcc"
    clang = "clang"


def check_lab_headers(folder: Path) -> list[Path]:
    """The lab headers in ``folder``.

    :raises BuildError: the folder or one of :data:`LAB_HEADERS` is missing.
    """
    if not folder.is_dir():
        raise BuildError("expected a folder with the lab's irobot*.h headers", file=folder,
                         field="--lab-headers")
    missing = [name for name in LAB_HEADERS if not (folder / name).is_file()]
    if missing:
        raise BuildError(f"missing lab header(s) {', '.join(missing)}", file=folder, field="--lab-headers")
    return [folder / name for name in LAB_HEADERS]


ParamOption = Annotated[list[str] | None, typer.Option(
    "--param", "-p", metavar="NAME=VALUE", help="Override a chart parameter (repeatable).")]
LabHeaders = Annotated[Path | None, typer.Option("--lab-headers", help="The lab's own irobot*.h are here.")]


def generate_command(
    chart: Annotated[Path, typer.Argument(help="Statechart YAML (e.g. statecharts/charts/controller.yaml).")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Folder to write the C controller into.")],
    param: ParamOption = None,
    lab_headers: LabHeaders = None,
) -> None:
    """Generate the portable C controller (CyberSim libstatechart interface, SPEC §4) from a chart."""
    from statecharts.declarations import parse_param_assignments

    params = parse_param_assignments(param or [])
    if not chart.is_file():
        raise GenerationError("no such chart file", file=chart, field="CHART")
    headers = check_lab_headers(lab_headers) if lab_headers is not None else []
    if out.exists() and not out.is_dir():
        raise GenerationError("output exists and is not a folder", file=out, field="--out")
    try:
        from generator.generate import generate
    except ModuleNotFoundError as exc:
        raise GenerationError(f"the C generator core is not available ({exc})", field="generate") from None
    written = generate(chart, out, params=params)
    for header in headers:  # the lab's own headers replace the bundled copies (same declarations)
        (out / "lab").mkdir(parents=True, exist_ok=True)
        shutil.copyfile(header, out / "lab" / header.name)
    typer.echo(f"wrote {len(written)} files to {out}")
    typer.echo(f"build it with: hillclimb build {out}   (or: make -C {out} linux|windows)")


def build_command(
    folder: Annotated[Path, typer.Argument(help="Folder written by 'hillclimb generate'.")],
    target: Annotated[Target, typer.Option(
        "--target", help="linux .so / windows DLL / windows32 (32-bit DLL).")] = Target.linux,
    cc: Annotated[Compiler, typer.Option("--cc", help="Compiler for the linux target.")] = Compiler.gcc,
    lab_headers: LabHeaders = None,
) -> None:
    """Compile a generated controller with -std=c99 -Wall -Wextra -Werror -pedantic; check its exports."""
    from generator.build import FOLDER_NAMES, MINGW, build, exported_symbols

    if not folder.is_dir():
        raise BuildError("expected a folder written by 'hillclimb generate'", file=folder, field="DIR")
    if target is not Target.linux and cc is Compiler.clang:
        raise BuildError(f"the Windows DLL is built with {MINGW[target.value][0]}; drop --cc clang",
                         field="--cc")
    if lab_headers is not None:
        check_lab_headers(lab_headers)
    library = build(folder, target=target.value, cc=cc.value, lab_include=lab_headers)
    copy = folder / FOLDER_NAMES[target.value]
    shutil.copyfile(library, copy)
    exports = sorted(exported_symbols(copy, target=target.value))
    typer.echo(f"built {copy} ({copy.stat().st_size} bytes, {len(exports)} exported functions)")


def equivalence_command(
    worlds: Annotated[str, typer.Option(
        "--worlds", help="Worlds, comma-separated: built-in names (nhc1, nhc3, obstacle-front, "
        "south-ramp-left) or world YAML files.")] = "nhc1,nhc3",
    generated: Annotated[int, typer.Option("--generated", min=0, help="Generated worlds, seeds 1..N.")] = 20,
    faults: Annotated[str, typer.Option(
        "--faults", help="Fault profiles, comma-separated: clean, thesis.")] = "clean,thesis",
    max_time: Annotated[float, typer.Option("--max-time", min=0.1, help="Cap per mission, s.")] = 600.0,
    seed: Annotated[int, typer.Option("--seed", help="Mission seed (faults).")] = 1,
    chart: Annotated[Path | None, typer.Option("--chart", help="Statechart YAML (default: thesis).")] = None,
    param: ParamOption = None,
    random: Annotated[int | None, typer.Option(
        "--random", min=1, help="Any chart: N random scenarios (events, parameters, inputs, time) "
        "through sismic and the compiled C instead of missions.")] = None,
    replay: Annotated[Path | None, typer.Option(
        "--replay", help="Any chart: run one scenario file (the JSON a divergence prints).")] = None,
    as_json: Annotated[bool, typer.Option(
        "--json", help="Print one JSON document instead of text (missions: every mission and any "
        "divergence; --random/--replay: the scenario report).")] = False,
    cc: Annotated[Compiler, typer.Option("--cc", help="With --random/--replay: compiler.")] = Compiler.gcc,
) -> None:
    """Run sismic and C back to back on the same inputs; print a summary or the first divergence.

    Missions of the thesis controller in the simulator by default; with --random N (or --replay FILE),
    random event/time scenarios of any chart (--chart), compared after every step."""
    from generator.equivalence import EquivalenceCase, run_cases
    from statecharts.declarations import parse_param_assignments

    if random is not None or replay is not None:
        _chart_equivalence(chart, parse_param_assignments(param or []), random, replay, seed, as_json, cc)
        return
    profiles = [f.strip() for f in faults.split(",") if f.strip()]
    for name in profiles:
        if name not in ("clean", "thesis"):
            raise SimulationError(f"unknown fault profile {name!r}; expected clean or thesis",
                                  field="--faults")
    names = [w.strip() for w in worlds.split(",") if w.strip()]
    if not names and generated == 0:
        raise SimulationError("no worlds: give --worlds or --generated", field="--worlds")
    cases = [EquivalenceCase(world=w, faults=f, seed=seed) for w in names for f in profiles]
    cases += [EquivalenceCase(world=f"generated:{g}", faults=f, seed=seed)
              for g in range(1, generated + 1) for f in profiles]
    reports = run_cases(cases, chart=chart, params=parse_param_assignments(param or []), max_time=max_time,
                        progress=None if as_json else lambda r: typer.echo(r.summary()))
    bad = [r for r in reports if not r.equivalent]
    ticks = sum(r.ticks for r in reports)
    if as_json:
        typer.echo(json.dumps(_equivalence_json(reports, max_time=max_time), indent=1, default=_plain))
        if bad:
            raise typer.Exit(1)
        return
    typer.echo(f"{len(reports) - len(bad)}/{len(reports)} missions identical ({ticks} ticks compared)")
    if bad:
        typer.echo(bad[0].divergence_text())
        raise typer.Exit(1)


def _plain(value: Any) -> Any:
    """JSON form of the numpy scalars a divergence's inputs and variables hold."""
    if hasattr(value, "item"):
        return value.item()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def _equivalence_json(reports: list[EquivalenceReport], *, max_time: float) -> dict[str, Any]:
    missions = [
        {
            "world": r.case.world,
            "faults": r.case.faults,
            "seed": r.case.seed,
            "ticks": r.ticks,
            "configurations": len(r.visited),
            "outcome": r.outcome,
            "identical": r.equivalent,
            "divergence": dataclasses.asdict(r.divergence) if r.divergence is not None else None,
        }
        for r in reports
    ]
    return {
        "max_time": max_time,
        "missions": len(reports),
        "identical": sum(r.equivalent for r in reports),
        "ticks": sum(r.ticks for r in reports),
        "results": missions,
    }


def _chart_equivalence(chart: Path | None, params: dict[str, str], n: int | None, replay: Path | None,
                       seed: int, as_json: bool, cc: Compiler) -> None:
    """``equivalence --chart X --random N``: :mod:`generator.differential`; exit 1 on a divergence."""
    import json
    import sys

    from generator.differential import Scenario, compile_chart, run_random
    from statecharts.loader import load_chart

    if chart is None:
        raise SimulationError("--random/--replay compare one chart: give --chart CHART", field="--chart")
    if not chart.is_file():
        raise GenerationError("no such chart file", file=chart, field="--chart")
    if n is not None and replay is not None:
        raise SimulationError("give --random N or --replay FILE, not both", field="--replay")
    model = load_chart(chart, params=params)
    library = compile_chart(model, cc=cc.value)
    scenarios = None
    if replay is not None:
        try:
            text = replay.read_text()
        except OSError as exc:
            raise SimulationError(f"cannot read the scenario: {exc.strerror or exc}", file=replay,
                                  field="--replay") from None
        scenarios = iter([Scenario.from_json(text, source=str(replay))])
    total = n if n is not None else 1
    if as_json or not sys.stdout.isatty():
        report = run_random(model, library, n=total, seed=seed, scenarios=scenarios)
    else:
        from rich.progress import Progress

        with Progress(transient=True) as bar:
            task = bar.add_task(f"{chart.name}: scenarios", total=total)
            report = run_random(model, library, n=total, seed=seed, scenarios=scenarios,
                                progress=lambda k: bar.update(task, completed=k))
    if as_json:
        typer.echo(json.dumps(report.to_dict(), indent=2))
    else:
        counts = ", ".join(f"{v} {k}" for k, v in sorted(report.verdicts.items()))
        typer.echo(f"{chart}: {report.scenarios} scenarios, {report.steps} steps compared ({counts}; "
                   f"seed {seed}, {cc.value})")
        if report.first is not None:
            typer.echo(f"DIVERGED: {report.first.detail}")
            typer.echo("scenario (save as a file and re-run with --replay FILE):")
            typer.echo(report.first.scenario.to_json())
        else:
            typer.echo("sismic and C agree on every step (configuration, variables, sent events)")
    if not report.agrees:
        raise typer.Exit(1)


def register(app: typer.Typer) -> None:
    app.command("generate")(generate_command)
    app.command("build")(build_command)
    app.command("equivalence")(equivalence_command)
