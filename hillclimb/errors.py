"""The one exception hierarchy of the project.

Every error a user can cause (bad YAML, bad world file, bad CLI value, bad sensor stream, missing
compiler) is raised as a :class:`HillclimbError` subclass that carries where it happened. The CLI prints
``error: <where>: <message>`` and exits with status 2; nothing else prints a traceback to a user.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Location:
    """Where in the user's input an error is: file, line (1-based) and field path, each optional."""

    file: str | None = None
    line: int | None = None
    field: str | None = None

    def __str__(self) -> str:
        parts: list[str] = []
        if self.file is not None:
            parts.append(self.file if self.line is None else f"{self.file}:{self.line}")
        elif self.line is not None:
            parts.append(f"line {self.line}")
        if self.field:
            parts.append(self.field)
        return ": ".join(parts)


class HillclimbError(Exception):
    """Base of every error the toolkit reports to a user.

    :param message: what is wrong and what was expected.
    :param file: the file the error is in, if any.
    :param line: the 1-based line in that file, if known.
    :param field: the field (dotted path, e.g. ``robot.start.heading_deg``) or CLI option, if any.
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | Path | None = None,
        line: int | None = None,
        field: str | None = None,
    ) -> None:
        self.message = message
        self.location = Location(str(file) if file is not None else None, line, field)
        super().__init__(self.describe())

    def describe(self) -> str:
        where = str(self.location)
        return f"{where}: {self.message}" if where else self.message


class WorldError(HillclimbError):
    """A world file (project YAML, CyberSim XML, STL) is malformed or inconsistent."""


class ChartError(HillclimbError):
    """A statechart YAML file is malformed, or uses something outside the supported subset."""


class ParameterError(HillclimbError):
    """A ``--param NAME=VALUE`` override names no parameter or has a bad value."""


class SimulationError(HillclimbError):
    """The simulator was configured with invalid values."""


class TraceError(HillclimbError):
    """A trace file cannot be read."""


class GenerationError(HillclimbError):
    """The C generator met a construct it cannot translate exactly."""


class BuildError(HillclimbError):
    """Compiling generated C failed, or the compiler is missing."""


class ExperimentError(HillclimbError):
    """An experiment spec or results database is invalid."""
