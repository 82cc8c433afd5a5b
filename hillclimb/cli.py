"""The ``hillclimb`` console command.

Each area of the toolkit registers its own subcommands (``sim/cli.py``, ``statecharts/cli.py``,
``generator/cli.py``, ``hillclimb/experiments/cli.py``); this module only assembles them and turns every
:class:`~hillclimb.errors.HillclimbError` into one clear line on stderr and exit status 2.
"""

from __future__ import annotations

import importlib
import sys

import typer

from hillclimb import __version__
from hillclimb.errors import HillclimbError

#: modules that provide ``register(app)``; each adds its subcommands.
COMMAND_MODULES = (
    "sim.cli",
    "statecharts.cli",
    "generator.cli",
    "hillclimb.experiments.cli",
    "hillclimb.replay.cli",
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"hillclimb {__version__}")
        raise typer.Exit()


def build_app() -> typer.Typer:
    app = typer.Typer(
        name="hillclimb",
        help="Statecharts in YAML for the iRobot Create hill-climbing controller: simulate, render, "
        "check, generate C, and run experiments.",
        no_args_is_help=True,
        pretty_exceptions_enable=False,
        add_completion=False,
        context_settings={"help_option_names": ["-h", "--help"]},
    )

    @app.callback()
    def _root(
        version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                     help="Print the version and exit."),
    ) -> None:
        """hillclimb command line."""

    for name in COMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name is not None and (name == exc.name or name.startswith(exc.name + ".")):
                continue  # that area is not built yet
            raise
        module.register(app)
    return app


def main(argv: list[str] | None = None) -> int:
    app = build_app()
    try:
        # without standalone mode click returns (not raises) the code of a `typer.Exit(n)`
        code = app(args=argv, standalone_mode=False)
    except HillclimbError as exc:
        typer.echo(f"error: {exc.describe()}", err=True)
        return 2
    except KeyboardInterrupt:
        typer.echo("interrupted", err=True)
        return 130
    except typer.Exit as exc:
        return int(exc.exit_code or 0)
    except typer.Abort:
        typer.echo("aborted", err=True)
        return 130
    except typer.TyperException as exc:  # usage errors: bad option values, unknown commands
        show = getattr(exc, "show", None)
        if callable(show):
            show()
        else:
            typer.echo(f"error: {exc}", err=True)
        return 2
    return code if isinstance(code, int) else 0


if __name__ == "__main__":
    sys.exit(main())
