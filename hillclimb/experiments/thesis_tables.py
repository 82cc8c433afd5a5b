"""The thesis's results (Tables 4.1–4.3, SPEC §6): search duration in seconds per setting and
environment, ``*`` = hill found but the climb failed, ``—`` = hill not found (2 runs each; runs beyond
about 1.5·10⁴ s died in CyberSim).
"""

from __future__ import annotations

from typing import Any

from hillclimb.experiments.spec import THESIS_DEFAULT

#: thesis environment name → the built-in world names it corresponds to.
ENVIRONMENTS = {"env 1": ("nhc1",), "env 3": ("nhc3",)}

#: table → (parameter varied, {value: (env 1, env 3)}); the other two parameters stay at the default.
TABLES: dict[str, tuple[str, dict[int, tuple[str, str]]]] = {
    "4.1": (
        "N_DIRECTIONS",
        {
            72: ("2146*", "5341*"),
            24: ("—", "6061"),
            18: ("655.8*", "1453*"),
            12: ("13840", "1539"),
            8: ("616.0", "2551*"),
        },
    ),
    "4.2": (
        "CELL_SIZE",
        {
            100: ("2888", "4123"),
            250: ("12880", "4403"),
            350: ("655.8*", "1453*"),
            500: ("—", "856.9"),
            750: ("1212", "—"),
        },
    ),
    "4.3": (
        "DRIVE_SPEED",
        {
            20: ("1021", "7858*"),
            40: ("655.8*", "1453*"),
            60: ("1307", "1733"),
            80: ("1893", "147.3"),
            100: ("—", "—"),
        },
    ),
}


def _env_index(world: str) -> int | None:
    for i, names in enumerate(ENVIRONMENTS.values()):
        if world in names or any(world.endswith(f"{n}.yaml") or world.endswith(f"{n}.xml") for n in names):
            return i
    return None


def thesis_result(params: dict[str, Any], world: str) -> str | None:
    """The thesis's number for a setting on a world, or ``None`` when the thesis has none.

    A setting matches a table row when it equals the thesis default in all three parameters except
    (possibly) the one the table varies.
    """
    env = _env_index(world)
    if env is None:
        return None
    for name, rows in TABLES.values():
        others = {k: v for k, v in THESIS_DEFAULT.items() if k != name}
        if all(params.get(k) == v for k, v in others.items()) and params.get(name) in rows:
            return rows[int(params[name])][env]
    return None


def angle_label(n_directions: int) -> str:
    """``N_DIRECTIONS`` as the thesis's angle size (360°/n)."""
    return f"{360 / n_directions:g}°"
