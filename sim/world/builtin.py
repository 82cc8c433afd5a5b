"""Built-in worlds (``sim/worlds/*.yaml``) and the one entry point that resolves a world argument.

The built-ins are the thesis's two CyberSim environments and the two small test scenes, converted once
with :func:`sim.world.cybersim.import_cybersim` and committed in the project format (the CyberSim files
themselves are reference data and stay outside the repository, SPEC §5). Regenerate them with
``python -m sim.world.builtin /path/to/cybersim``.

``ramps-and-hills`` (CyberSim's 20 m × 20 m "Ramps and hills", mesh terrain) is named like a built-in
but imported from the CyberSim folder when first used (:data:`IMPORTED`): its terrain grid (1025 × 1025
heights) is derived from the reference mesh and is not committed. The folder is ``HILLCLIMB_CYBERSIM``,
else ``../shared/cybersim`` beside the repository; without it the name is one clear error.
"""

from __future__ import annotations

import os
import sys
from functools import lru_cache
from pathlib import Path

from hillclimb.errors import WorldError
from sim.world.format import load_world_file, save_world
from sim.world.model import World

WORLDS_DIR = Path(__file__).resolve().parent.parent / "worlds"

#: built-in name → the CyberSim environment it was imported from.
CYBERSIM_SOURCES = {
    "nhc1": "Environment - Navigation and Hill Climb 1.xml",
    "nhc3": "Environment - Navigation and Hill Climb 3.xml",
    "obstacle-front": "Environment - obstacle front.xml",
    "south-ramp-left": "Environment - south ramp left.xml",
}


#: names of the worlds imported from the CyberSim folder when first used (not committed, see above)
IMPORTED = {
    "ramps-and-hills": "Environment - Ramps and hills.xml",
}


def cybersim_dir() -> Path:
    """The CyberSim reference folder: ``$HILLCLIMB_CYBERSIM``, else ``../shared/cybersim`` beside the
    repository (as the tests' ``CYBERSIM_DIR``)."""
    env = os.environ.get("HILLCLIMB_CYBERSIM")
    return Path(env) if env else Path(__file__).resolve().parents[2].parent / "shared" / "cybersim"


def builtin_world_names() -> list[str]:
    """Names of the built-in worlds, sorted."""
    return sorted(p.stem for p in WORLDS_DIR.glob("*.yaml"))


def builtin_world_path(name: str) -> Path:
    """File of a built-in world.

    :raises WorldError: no built-in world has that name (the message lists them).
    """
    path = WORLDS_DIR / f"{name}.yaml"
    if not path.is_file():
        raise WorldError(
            f"unknown world {name!r}: not a file, and the built-in worlds are "
            f"{', '.join(builtin_world_names())} (and {', '.join(IMPORTED)}, imported from CyberSim)",
            field="world",
        )
    return path


def load_world(name_or_path: str | Path) -> World:
    """A world from a built-in name (``nhc1``) or a world YAML file path.

    A string that names an existing file, or contains a path separator or ends in ``.yaml``/``.yml``,
    is a path; anything else is a built-in name.
    """
    text = str(name_or_path)
    path = Path(text)
    if (
        isinstance(name_or_path, Path)
        or path.is_file()
        or "/" in text
        or "\\" in text
        or path.suffix in (".yaml", ".yml")
    ):
        if not path.is_file():
            raise WorldError("world file not found", file=path)
        return load_world_file(path)
    if text in IMPORTED:
        return _import_named(text, str(cybersim_dir()))
    path = builtin_world_path(text)
    return _load_builtin(path, path.stat().st_mtime_ns)


@lru_cache(maxsize=4)
def _import_named(name: str, folder: str) -> World:
    """Import :data:`IMPORTED` world ``name`` from the CyberSim ``folder`` (once per process)."""
    from sim.world.cybersim import import_cybersim

    xml = Path(folder) / IMPORTED[name]
    if not xml.is_file():
        raise WorldError(f"world {name!r} is imported from the CyberSim reference file {IMPORTED[name]!r}, "
                         f"which is not in {folder} (set HILLCLIMB_CYBERSIM to the CyberSim folder)",
                         file=xml, field="world")
    world, _ = import_cybersim(xml, name=name)
    return world


@lru_cache(maxsize=32)
def _load_builtin(path: Path, _mtime_ns: int) -> World:
    # worlds are frozen, so one parse per built-in (and file version) serves every run of an experiment
    return load_world_file(path)


def regenerate_builtins(cybersim_dir: str | Path) -> list[tuple[Path, list[str]]]:
    """Re-import every built-in from the CyberSim folder; returns (written file, warnings) pairs."""
    from sim.world.cybersim import import_cybersim

    out = []
    for name, xml in CYBERSIM_SOURCES.items():
        world, warnings = import_cybersim(Path(cybersim_dir) / xml, name=name)
        path = WORLDS_DIR / f"{name}.yaml"
        save_world(world, path)
        out.append((path, warnings))
    return out


if __name__ == "__main__":
    for written, warns in regenerate_builtins(sys.argv[1] if len(sys.argv) > 1 else "../shared/cybersim"):
        print(f"wrote {written}")
        for w in warns:
            print(f"  warning: {w}")
