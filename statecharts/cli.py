"""Statechart subcommands: ``render``, ``check``, ``coverage`` (issue 4)."""

from __future__ import annotations

import json
import sys
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from hillclimb.errors import ChartError, ParameterError
from statecharts.model import ChartModel, Finding

if TYPE_CHECKING:
    from statecharts.coverage import ChartCoverage

#: chart the coverage command uses when neither ``--chart`` nor the trace metadata names one.
DEFAULT_CHART = Path(__file__).resolve().parent / "charts" / "controller.yaml"


def _params(items: list[str]) -> dict[str, str]:
    from statecharts.declarations import parse_param_assignments

    return parse_param_assignments(items)


class DiagramFormat(StrEnum):
    svg = "svg"
    png = "png"
    pdf = "pdf"
    dot = "dot"
    puml = "puml"


class RankDir(StrEnum):
    TB = "TB"
    LR = "LR"
    BT = "BT"
    RL = "RL"


def render(
    chart: Annotated[Path, typer.Argument(help="Statechart YAML (sismic format).")],
    output: Annotated[
        Path,
        typer.Option(
            "--output", "-o", help="Diagram file: .svg, .png, .pdf, .dot or .puml; - writes to stdout."
        ),
    ],
    fmt: Annotated[
        DiagramFormat | None,
        typer.Option("--format", "-f", help="svg, png, pdf, dot or puml (default: the suffix of --output)."),
    ] = None,
    machine: Annotated[
        str | None, typer.Option("--machine", "-m", help="Draw only this compound state.")
    ] = None,
    rankdir: Annotated[
        RankDir, typer.Option("--rankdir", help="Graphviz layout direction: TB, LR, BT or RL.")
    ] = RankDir.TB,
    param: Annotated[
        list[str] | None, typer.Option("--param", "-p", metavar="NAME=VALUE", help="Override a parameter.")
    ] = None,
) -> None:
    """Draw a statechart (Graphviz through pydot, or PlantUML through sismic); `-o -` prints it."""
    from statecharts.loader import load_chart
    from statecharts.render import chart_bytes, render_chart

    to_stdout = str(output) == "-"
    if to_stdout and fmt is None:
        raise ParameterError("writing to stdout (-o -) needs --format svg|png|pdf|dot|puml", field="--format")
    if fmt is not None and not to_stdout and output.suffix.lower() != "." + fmt.value:
        raise ParameterError(
            f"--format {fmt.value} does not match the file name {output.name!r}", field="--format"
        )
    model = load_chart(chart, params=_params(param or []), lenient=True)
    if machine is not None:
        model = model.machine(machine)
    if to_stdout:
        assert fmt is not None
        sys.stdout.buffer.write(chart_bytes(model, fmt.value, rankdir=rankdir.value))
        sys.stdout.flush()
        return
    render_chart(model, output, rankdir=rankdir.value)
    typer.echo(f"wrote {output}")


def _finding_json(f: Finding) -> dict[str, object]:
    return {
        "kind": f.kind,
        "severity": f.severity,
        "element": f.element,
        "file": f.file,
        "line": f.line,
        "message": f.message,
        "witness": dict(f.witness) if f.witness is not None else None,
    }


def check(
    chart: Annotated[Path, typer.Argument(help="Statechart YAML (sismic format).")],
    as_json: Annotated[bool, typer.Option("--json", help="Print the findings as JSON.")] = False,
    param: Annotated[
        list[str] | None, typer.Option("--param", "-p", metavar="NAME=VALUE", help="Override a parameter.")
    ] = None,
    strict: Annotated[
        bool, typer.Option("--strict", help="Exit 1 on warnings too (design defects such as overlaps).")
    ] = False,
) -> None:
    """Model checks: reachability, traps, initials, history, guard overlap (z3), never-true guards,
    Moore rule, undeclared/unused names, constructs outside the C-translatable subset. Errors are
    exactly what `generate` refuses: exit 0 means the chart generates C."""
    from statecharts.analysis import check_model
    from statecharts.loader import load_chart

    model = load_chart(chart, params=_params(param or []), lenient=True)
    findings = check_model(model)
    errors = [f for f in findings if f.severity == "error" or strict]
    if as_json:
        typer.echo(
            json.dumps(
                {
                    "chart": str(chart),
                    "errors": len(errors),
                    "warnings": len(findings) - len(errors),
                    "findings": [_finding_json(f) for f in findings],
                },
                indent=2,
            )
        )
    else:
        for f in findings:
            typer.echo(f"{f.severity}: {f.describe()}")
        typer.echo(f"{chart}: {len(errors)} error(s), {len(findings) - len(errors)} warning(s)")
    if errors:
        raise typer.Exit(1)


def _chart_for(traces: list[Path], chart: Path | None) -> ChartModel:
    from sim.trace import Trace
    from statecharts.loader import load_chart

    if chart is None:
        meta = Trace.load(traces[0]).metadata
        named = meta.get("chart")
        chart = Path(named) if isinstance(named, str) and named else DEFAULT_CHART
        if not chart.is_file():
            raise ChartError(
                f"the trace names chart {str(chart)!r}, which does not exist; pass --chart",
                file=traces[0],
                field="--chart",
            )
    return load_chart(chart, lenient=True)


def coverage(
    traces: Annotated[list[Path], typer.Argument(help="Recorded trace files (.npz, from `hillclimb run`).")],
    chart: Annotated[
        Path | None,
        typer.Option(
            "--chart",
            help="Statechart of the traces (default: the trace's metadata, else the thesis controller).",
        ),
    ] = None,
    output: Annotated[
        Path | None, typer.Option("--output", "-o", help="Coverage diagram (.svg/.png/.pdf/.dot).")
    ] = None,
    as_json: Annotated[
        bool, typer.Option("--json", help="Print ticks per state and firings per transition as JSON.")
    ] = False,
) -> None:
    """State and transition coverage of a chart over recorded traces, as a table and a diagram."""
    from statecharts.coverage import coverage_from_traces
    from statecharts.render import render_chart

    if output is not None and output.suffix.lower() == ".puml":
        raise ParameterError(
            "coverage diagrams are Graphviz only: use .svg, .png, .pdf or .dot", field="--output"
        )
    model = _chart_for(traces, chart)
    result = coverage_from_traces(model, traces)
    if output is not None:
        render_chart(model, output, coverage=result)
    if as_json:
        typer.echo(json.dumps(_coverage_json(result, traces), indent=1))
        if output is not None:
            typer.echo(f"wrote {output}", err=True)  # stdout holds only the JSON document
        return
    typer.echo(result.table())
    if output is not None:
        typer.echo(f"wrote {output}")


def _coverage_json(result: ChartCoverage, traces: list[Path]) -> dict[str, object]:
    model = result.model
    states_ratio, transitions_ratio = result.ratio()
    return {
        "chart": model.name,
        "traces": [str(p) for p in traces],
        "state_coverage": states_ratio,
        "transition_coverage": transitions_ratio,
        "states": [
            {"name": name, "ticks": ticks, "covered": ticks > 0} for name, ticks in result.state_ticks.items()
        ],
        "transitions": [
            {
                "index": t.index,
                "source": t.source,
                "target": t.target,
                "label": t.label,
                "fired": result.transition_fired[t.index],
                "covered": result.transition_fired[t.index] > 0,
            }
            for t in model.transitions
        ],
    }


def diagrams(
    output: Annotated[
        Path | None, typer.Option("--output", "-o", help="Folder (default: docs/diagrams).")
    ] = None,
    check_only: Annotated[
        bool, typer.Option("--check", help="Only check that the pictures match the charts; exit 1 if stale.")
    ] = False,
) -> None:
    """Regenerate the README's diagrams of the thesis charts (or check that they are up to date)."""
    from statecharts.render.gallery import DEFAULT_DIR, stale_pictures, write_gallery

    folder = output or DEFAULT_DIR
    if check_only:
        stale = stale_pictures(folder)
        if stale:
            typer.echo(f"stale diagrams in {folder}: {', '.join(stale)}; run `hillclimb diagrams`", err=True)
            raise typer.Exit(1)
        typer.echo(f"diagrams in {folder} are up to date")
        return
    for path in write_gallery(folder):
        typer.echo(f"wrote {path}")


def flatten(
    chart: Annotated[Path, typer.Argument(help="Statechart YAML (sismic format, may use include:).")],
    output: Annotated[
        Path, typer.Option("--output", "-o", help="Where to write the plain sismic YAML ('-': stdout).")
    ],
    param: Annotated[
        list[str] | None, typer.Option("--param", "-p", metavar="NAME=VALUE", help="Override a parameter.")
    ] = None,
) -> None:
    """Write the composed chart (includes resolved, --param values applied) as plain sismic YAML that
    sismic.io.import_from_yaml loads, for sismic's own tools (plantuml, bdd, contracts)."""
    from statecharts.loader import load_chart
    from statecharts.to_sismic import to_sismic, to_sismic_yaml

    params = _params(param or [])
    model = load_chart(chart, params=params)  # strict: the output must mean what the chart means
    to_sismic(model)  # sismic's own validation (and every piece of code checked), naming the chart
    shown = " ".join(f"{k}={v}" for k, v in params.items())
    header = f"# composed by `hillclimb flatten` from {chart}" + (f" with {shown}" if shown else "") + "\n"
    if model.navigation_used:
        header += (
            "# the navigation functions ("
            + ", ".join(sorted(model.navigation_used))
            + ") are not part of the chart: give them in the interpreter's initial context\n"
        )
    text = header + to_sismic_yaml(model, checked=False)  # the code as written: readable, same tree
    if str(output) == "-":
        typer.echo(text, nl=False)
        return
    try:
        output.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise ChartError(f"cannot write the flattened chart: {exc.strerror or exc}", file=output) from None
    typer.echo(f"wrote {output}", err=True)


def register(app: typer.Typer) -> None:
    """Add ``render``, ``check``, ``coverage``, ``diagrams`` and ``flatten`` to the ``hillclimb`` command."""
    app.command("flatten")(flatten)
    app.command("render")(render)
    app.command("diagrams")(diagrams)
    app.command("check")(check)
    app.command("coverage")(coverage)
