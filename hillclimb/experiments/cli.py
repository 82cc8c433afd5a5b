"""``hillclimb sweep``, ``tune``, ``results export / list / rerun`` and ``report`` (issue 6)."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Annotated

import typer

from hillclimb.errors import ExperimentError

SpecArg = Annotated[
    str, typer.Argument(help="Spec YAML file, or a built-in spec name (thesis-4.1, -4.2, -4.3, sensitivity).")
]
DbArg = Annotated[Path, typer.Argument(help="SQLite results database.")]


#: options shared by ``sweep`` and ``tune`` (both run through the sweep executor)
OutputOption = Annotated[Path, typer.Option("-o", "--output", help="SQLite results database.")]
WorkersOption = Annotated[
    int | None, typer.Option("--workers", help="Worker processes (default: all cores).")
]
SchedulerOption = Annotated[str | None, typer.Option("--scheduler", help="Dask scheduler tcp://HOST:PORT.")]
DaskLocalOption = Annotated[bool, typer.Option("--dask-local", help="Run on a Dask LocalCluster.")]


def register(app: typer.Typer) -> None:
    """Add the experiment subcommands to the ``hillclimb`` app."""

    @app.command()
    def sweep(
        spec: SpecArg,
        output: OutputOption = Path("results.db"),
        workers: WorkersOption = None,
        scheduler: SchedulerOption = None,
        dask_local: DaskLocalOption = False,
        seeds: Annotated[int | None, typer.Option("--seeds", help="Override the seeds per setting.")] = None,
        max_time: Annotated[
            float | None, typer.Option("--max-time", help="Override the time cap (s).")
        ] = None,
        controller: Annotated[
            str | None, typer.Option("--controller", help="Override the controller: sismic, c, bounce.")
        ] = None,
        faults: Annotated[
            str | None, typer.Option("--faults", help="Override the sensor fault profile: clean, thesis.")
        ] = None,
        quiet: Annotated[bool, typer.Option("-q", "--quiet", help="No progress bar.")] = False,
        as_json: Annotated[
            bool, typer.Option("--json", help="Print the summary as one JSON object (progress: stderr).")
        ] = False,
        sim: Annotated[
            list[str] | None,
            typer.Option(
                "--sim",
                metavar="KEY=VALUE",
                help="Change a simulator setting for every run, e.g. wheel_accel=1.0 (repeatable).",
            ),
        ] = None,
    ) -> None:
        """Run a parameter sweep; resumes where a stopped sweep left off."""
        from hillclimb.errors import SimulationError
        from hillclimb.experiments.executor import run_sweep
        from hillclimb.experiments.spec import load_spec
        from sim.config import parse_assignments

        if scheduler is not None and dask_local:
            raise ExperimentError("give either --scheduler or --dask-local", field="--scheduler")
        try:
            overrides = parse_assignments(sim or [])
        except SimulationError as exc:
            raise ExperimentError(exc.message, field="--sim") from None
        loaded = load_spec(spec).with_overrides(
            seeds=seeds, max_time=max_time, controller=controller, faults=faults, sim=overrides
        )
        summary = run_sweep(
            loaded, db=output, workers=workers, scheduler=scheduler, dask_local=dask_local, progress=not quiet
        )
        if as_json:
            document = {"spec": loaded.name, "database": str(output), **dataclasses.asdict(summary)}
            typer.echo(json.dumps(document, sort_keys=True))
            return
        typer.echo(
            f"{loaded.name}: {summary.total} runs, {summary.skipped} already done, {summary.ran} run now "
            f"in {summary.wall_time:.1f} s -> {output}"
        )

    @app.command()
    def tune(
        spec: Annotated[
            str, typer.Argument(help="Tune spec YAML file, or a built-in one (tune-thesis-small).")
        ],
        output: OutputOption = Path("results.db"),
        workers: WorkersOption = None,
        scheduler: SchedulerOption = None,
        dask_local: DaskLocalOption = False,
        trials: Annotated[int | None, typer.Option("--trials", min=1, help="Override the trials.")] = None,
        quiet: Annotated[bool, typer.Option("-q", "--quiet", help="No progress bar.")] = False,
    ) -> None:
        """Search a chart's declared parameters (Optuna TPE) on training worlds, then compare the best
        setting with the default on separate validation worlds; resumes a stopped tune."""
        from dataclasses import replace

        from hillclimb.experiments.tune import load_tune_spec, result_lines, run_tune

        if scheduler is not None and dask_local:
            raise ExperimentError("give either --scheduler or --dask-local", field="--scheduler")
        loaded = load_tune_spec(spec)
        if trials is not None:
            loaded = replace(loaded, trials=trials)
        result = run_tune(loaded, db=output, workers=workers, scheduler=scheduler, dask_local=dask_local,
                          progress=not quiet)
        for line in result_lines(result):
            typer.echo(line)
        typer.echo(f"study {result.study_name} -> {output}")

    results = typer.Typer(help="Work with a results database.", no_args_is_help=True)
    app.add_typer(results, name="results")

    @results.command("export")
    def export(
        db: DbArg,
        output: Annotated[Path, typer.Option("-o", "--output", help="runs.csv or runs.parquet")],
    ) -> None:
        """Export every run to CSV or Parquet."""
        from hillclimb.experiments.store import export_runs

        n = export_runs(db, output)
        typer.echo(f"{n} runs -> {output}")

    @results.command("list")
    def list_command(
        db: DbArg,
        outcome: Annotated[str | None, typer.Option(help="Only this outcome (fell, timeout, ...).")] = None,
        spec: Annotated[str | None, typer.Option(help="Only runs of this spec name.")] = None,
        world: Annotated[str | None, typer.Option(help="Only worlds whose label contains this.")] = None,
        limit: Annotated[int, typer.Option("--limit", min=1, help="At most this many rows.")] = 50,
    ) -> None:
        """List stored runs with their ids (for `results rerun`)."""
        from hillclimb.experiments.rerun import LIST_COLUMNS, list_runs

        rows = list_runs(db, outcome=outcome, spec=spec, world=world, limit=limit)
        if not rows:
            typer.echo("no runs match")
            return
        typer.echo("\t".join(LIST_COLUMNS))
        for row in rows:
            typer.echo("\t".join("—" if row[c] is None else f"{row[c]:.2f}" if isinstance(row[c], float)
                                 else str(row[c]) for c in LIST_COLUMNS))

    @results.command("rerun")
    def rerun_command(
        db: DbArg,
        run_id: Annotated[int, typer.Argument(metavar="RUN_ID", help="Row id (`hillclimb results list`).")],
        trace: Annotated[Path | None, typer.Option(help="Write the trace (.npz).")] = None,
        plot: Annotated[Path | None, typer.Option(help="Draw the trajectory (.png/.svg/.pdf).")] = None,
        replay: Annotated[Path | None, typer.Option(help="Write the replay page (.html).")] = None,
        show_timeline: Annotated[bool, typer.Option("--timeline", help="Print every state change.")] = False,
        start: Annotated[float, typer.Option("--from", help="Timeline from this time, s.")] = 0.0,
        end: Annotated[float | None, typer.Option("--to", help="Timeline up to this time, s.")] = None,
        every: Annotated[float | None, typer.Option("--every", min=0.015,
                                                    help="Also a timeline line every this many s.")] = None,
    ) -> None:
        """Run one stored run again exactly as its sweep ran it (the stored spec, setting, world, seed), with
        its trace: to read a result tick by tick before explaining it."""
        from hillclimb.experiments.rerun import rerun, timeline
        from hillclimb.experiments.tasks import controller_params
        from sim.cli import check_mission_files, write_mission_files

        check_mission_files(trace=trace, plot=plot, replay=replay)
        again = rerun(db, run_id)
        row, result = again.row, again.result
        stored = f"{row['outcome']} at {row['mission_time']:.2f} s" if row["mission_time"] is not None \
            else row["outcome"]
        typer.echo(f"run {run_id}: {row['spec_name']} [{row['setting_key'] or 'defaults'}] {row['world']} "
                   f"seed {row['seed']} — stored {stored} (hillclimb {row['hillclimb_version']})")
        search = "—" if result.search_time is None else f"{result.search_time:.2f} s"
        typer.echo(f"re-run: {result.outcome} at {result.mission_time:.2f} s, search {search}")
        if not again.same:
            typer.echo("warning: the re-run differs from the stored row: the code or the simulator changed "
                       "since it was stored (its version is above)", err=True)
        if show_timeline:
            for line in timeline(result.trace, start=start, end=end, every=every):
                typer.echo(line)
        title = (f"run {run_id}: {row['world']} seed {row['seed']}, {result.outcome} after "
                 f"{result.mission_time:.0f} s")
        write_mission_files(result.trace, again.world(), title=title, trace=trace, plot=plot, replay=replay,
                            chart=None if again.task.chart is None else Path(again.task.chart),
                            params=controller_params(again.task.setting))
        for path, what in ((trace, "trace"), (plot, "picture"), (replay, "replay")):
            if path is not None:
                typer.echo(f"{what}: {path}")

    @app.command()
    def report(
        db: DbArg,
        output: Annotated[Path, typer.Option("-o", "--output", help="Report folder.")] = Path("report"),
        trajectories: Annotated[
            bool,
            typer.Option(
                "--trajectories/--no-trajectories", help="Re-run best/median/worst seeds, draw them."
            ),
        ] = True,
    ) -> None:
        """Write report.md and a self-contained report.html (tables beside the thesis's numbers, plots)."""
        from hillclimb.experiments.report import write_report

        md, html = write_report(db, output, trajectories=trajectories)
        typer.echo(f"{md}\n{html}")
