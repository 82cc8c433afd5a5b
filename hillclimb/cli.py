"""The ``hillclimb`` console command.

Each area of the toolkit registers its own subcommands (``sim/cli.py``, ``statecharts/cli.py``,
``generator/cli.py``, ``hillclimb/experiments/cli.py``); this module only assembles them and turns every
:class:`~hillclimb.errors.HillclimbError` into one clear line on stderr and exit status 2.
"""

from __future__ import annotations

import importlib
import sys
from typing import Any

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


def _plain_flags(command: Any) -> None:
    """Give every on/off flag (``--json``, ``--contracts/--no-contracts``, ``--help``) an empty metavar,
    in ``command`` and all its subcommands: typer's rich help otherwise shows ``<bool>`` beside flags
    that take no value (issue 13)."""
    ctx = typer.Context(command, info_name=command.name, help_option_names=["-h", "--help"])
    help_option = command.get_help_option(ctx)  # created once and cached by the command
    for param in [*command.params, *([help_option] if help_option is not None else [])]:
        if getattr(param, "is_flag", False):
            param.metavar = ""
    for sub in getattr(command, "commands", {}).values():
        _plain_flags(sub)


def build_command() -> Any:
    """The click command behind ``hillclimb`` with its help conventions applied."""
    command = typer.main.get_command(build_app())
    _plain_flags(command)
    return command


def main(argv: list[str] | None = None) -> int:
    command = build_command()
    try:
        # without standalone mode click returns (not raises) the code of a `typer.Exit(n)`
        code = command.main(args=argv, prog_name="hillclimb", standalone_mode=False)
    except HillclimbError as exc:
        typer.echo(f"error: {exc.describe()}", err=True)
        return 2
    except OSError as exc:  # a backstop: each command turns the OSErrors it expects into clear errors
        where = f"{exc.filename}: " if exc.filename else ""
        typer.echo(f"error: {where}{exc.strerror or exc}", err=True)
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
