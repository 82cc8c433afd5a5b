"""``hillclimb sweep``, ``hillclimb results export`` and ``hillclimb report`` (issue 6)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from hillclimb.errors import ExperimentError

SpecArg = Annotated[
    str, typer.Argument(help="Spec YAML file, or a built-in spec name (thesis-4.1, -4.2, -4.3, sensitivity).")
]
DbArg = Annotated[Path, typer.Argument(help="SQLite results database.")]


def register(app: typer.Typer) -> None:
    """Add the experiment subcommands to the ``hillclimb`` app."""

    @app.command()
    def sweep(
        spec: SpecArg,
        output: Annotated[Path, typer.Option("-o", "--output", help="SQLite results database.")] = Path(
            "results.db"
        ),
        workers: Annotated[
            int | None, typer.Option("--workers", help="Worker processes (default: all cores).")
        ] = None,
        scheduler: Annotated[
            str | None, typer.Option("--scheduler", help="Dask scheduler tcp://HOST:PORT.")
        ] = None,
        dask_local: Annotated[bool, typer.Option("--dask-local", help="Run on a Dask LocalCluster.")] = False,
        seeds: Annotated[int | None, typer.Option("--seeds", help="Override the seeds per setting.")] = None,
        max_time: Annotated[
            float | None, typer.Option("--max-time", help="Override the time cap (s).")
        ] = None,
        controller: Annotated[
            str | None, typer.Option("--controller", help="Override: sismic, c, bounce.")
        ] = None,
        faults: Annotated[
            str | None, typer.Option("--faults", help="Override the sensor fault profile: clean, thesis.")
        ] = None,
        quiet: Annotated[bool, typer.Option("-q", "--quiet", help="No progress bar.")] = False,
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
        typer.echo(
            f"{loaded.name}: {summary.total} runs, {summary.skipped} already done, {summary.ran} run now "
            f"in {summary.wall_time:.1f} s -> {output}"
        )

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
