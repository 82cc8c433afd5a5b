"""Experiment specs: a YAML file that names a controller, a parameter grid, worlds, seeds, faults,
start jitter and a time cap (issue 6). Validated with a JSON schema; every error names the file, the
line and the field.

A spec expands into **settings** (one parameter combination each) × **worlds** × **seeds**; each run
is determined by (spec, setting, world, seed) alone, so a sweep can be stopped and resumed.
"""

from __future__ import annotations

import hashlib
import itertools
import json
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import Any

import jsonschema
from ruamel.yaml import YAML
from ruamel.yaml.error import YAMLError

from hillclimb.errors import ExperimentError


def _version() -> str:
    from hillclimb import __version__

    return __version__

SPECS_DIR = Path(__file__).resolve().parent / "specs"
#: the thesis's default setting (chapter 4: 20°, 350 mm, 40 mm/s), the baseline of the log-rank tests.
THESIS_DEFAULT: dict[str, Any] = {"N_DIRECTIONS": 18, "CELL_SIZE": 350, "DRIVE_SPEED": 40}

#: JSON schema of a spec file (draft 2020-12).
SCHEMA: dict[str, Any] = json.loads((Path(__file__).with_name("spec.schema.json")).read_text())


@dataclass(frozen=True)
class WorldRef:
    """One world of a spec: a built-in name, a file, or a generated world (``generate_world(seed=…)``)."""

    label: str
    source: str
    seed: int | None = None
    params: tuple[tuple[str, Any], ...] = ()

    @property
    def generated(self) -> bool:
        return self.seed is not None


@dataclass(frozen=True)
class Setting:
    """One parameter combination; ``key`` is its canonical text (sorted ``NAME=value`` pairs)."""

    params: tuple[tuple[str, Any], ...]

    @property
    def key(self) -> str:
        return ",".join(f"{k}={json.dumps(v)}" for k, v in self.params)

    def as_dict(self) -> dict[str, Any]:
        return dict(self.params)


def make_setting(params: dict[str, Any]) -> Setting:
    return Setting(tuple(sorted(params.items())))


@dataclass(frozen=True)
class ExperimentSpec:
    """A validated experiment spec.

    ``hash`` covers the *run conditions* (controller, chart, faults, jitter, cap): with the setting,
    world and seed it determines a run. Seeds, settings, worlds, batch size and name are not in it, so
    widening ``seeds`` reuses the runs already done, and specs sharing a setting (the thesis default
    is in all three thesis tables) share its runs in one database."""

    name: str
    controller: str
    settings: tuple[Setting, ...]
    worlds: tuple[WorldRef, ...]
    seeds: tuple[int, ...]
    chart: str | None = None
    contracts: bool = False
    baseline: Setting = field(default_factory=lambda: make_setting(THESIS_DEFAULT))
    faults: str = "clean"
    position_sd: float = 0.0
    heading_sd_deg: float = 0.0
    max_time: float = 3600.0
    batch: int = 10
    description: str = ""
    #: simulator settings for every run (``sim:`` block / ``--sim``), sorted ``(key, value)`` pairs
    sim: tuple[tuple[str, Any], ...] = ()

    def identity(self) -> dict[str, Any]:
        """The result-determining content, as plain JSON data (``sim`` only when set, so specs without
        it keep their hash and their stored runs)."""
        return {
            "controller": self.controller,
            "chart_sha256": self.chart_digest(),
            "hillclimb": _version(),
            "contracts": self.contracts,
            "faults": self.faults,
            "position_sd": self.position_sd,
            "heading_sd_deg": self.heading_sd_deg,
            "max_time": self.max_time,
        } | ({"sim": dict(self.sim)} if self.sim else {})

    def chart_digest(self) -> str | None:
        """SHA-256 of the *composed* chart (includes resolved) the runs execute, so editing an included
        machine or the default chart invalidates old results; ``None`` for the bounce controller."""
        if self.controller == "bounce":
            return None
        from runtime.sismic_controller import DEFAULT_CHART
        from statecharts.loader import load_chart
        from statecharts.to_sismic import to_sismic_yaml

        model = load_chart(Path(self.chart) if self.chart is not None else DEFAULT_CHART)
        return hashlib.sha256(to_sismic_yaml(model).encode("utf-8")).hexdigest()

    @cached_property
    def hash(self) -> str:
        """Of :meth:`identity`; computed once per spec (a sweep asks for it per task, and the chart
        digest parses the whole chart: 1 600 tasks spent minutes there before any run started)."""
        text = json.dumps(self.identity(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def to_json(self) -> str:
        """The whole spec as JSON (stored beside the results so a report can re-run any seed)."""
        data = self.identity() | {
            "name": self.name,
            "description": self.description,
            "chart": self.chart,
            "settings": [list(map(list, s.params)) for s in self.settings],
            "baseline": list(map(list, self.baseline.params)),
            "seeds": list(self.seeds),
            "batch": self.batch,
            "worlds": [
                {"label": w.label, "source": w.source, "seed": w.seed, "params": list(map(list, w.params))}
                for w in self.worlds
            ],
        }
        return json.dumps(data, sort_keys=True)

    def with_overrides(
        self,
        *,
        seeds: int | None = None,
        max_time: float | None = None,
        controller: str | None = None,
        faults: str | None = None,
        sim: dict[str, Any] | None = None,
    ) -> ExperimentSpec:
        """The spec with the CLI overrides (``--seeds``, ``--max-time``, ``--controller``, ``--faults``,
        ``--sim KEY=VALUE``)."""
        out = self
        if sim:
            out = replace(out, sim=tuple(sorted((dict(self.sim) | sim).items())))
            check_sim_settings(dict(out.sim), field="--sim")
        if faults is not None:
            if faults not in ("clean", "thesis"):
                raise ExperimentError(f"expected clean or thesis, got {faults!r}", field="--faults")
            out = replace(out, faults=faults)
        if seeds is not None:
            if seeds < 1:
                raise ExperimentError(f"expected a positive number of seeds, got {seeds}", field="--seeds")
            start = self.seeds[0] if self.seeds else 0
            out = replace(out, seeds=tuple(range(start, start + seeds)))
        if max_time is not None:
            if max_time <= 0:
                raise ExperimentError(f"expected a positive time cap, got {max_time}", field="--max-time")
            out = replace(out, max_time=float(max_time))
        if controller is not None:
            if controller not in ("sismic", "c", "bounce"):
                raise ExperimentError(
                    f"expected sismic, c or bounce, got {controller!r}", field="--controller"
                )
            out = replace(out, controller=controller)
        return out


def spec_from_json(text: str) -> ExperimentSpec:
    """Rebuild a spec stored by :meth:`ExperimentSpec.to_json`."""
    d = json.loads(text)
    return ExperimentSpec(
        name=d["name"],
        controller=d["controller"],
        chart=d["chart"],
        contracts=d["contracts"],
        settings=tuple(Setting(tuple(map(tuple, s))) for s in d["settings"]),
        worlds=tuple(
            WorldRef(w["label"], w["source"], w["seed"], _frozen_params(w["params"])) for w in d["worlds"]
        ),
        seeds=tuple(d["seeds"]),
        baseline=Setting(tuple(map(tuple, d["baseline"]))),
        faults=d["faults"],
        position_sd=d["position_sd"],
        heading_sd_deg=d["heading_sd_deg"],
        max_time=d["max_time"],
        batch=d["batch"],
        description=d["description"],
        sim=tuple((str(k), v) for k, v in d.get("sim", {}).items()),
    )


def check_sim_settings(values: dict[str, Any], *, field: str, file: Path | None = None,
                       line: int | None = None) -> None:
    """Validate simulator settings (``sim:`` block, ``sim.*``/``faults.*`` keys of a setting, ``--sim``)
    against the simulator's own checks; raises ExperimentError naming the field."""
    from hillclimb.errors import SimulationError
    from sim.config import SimConfig, apply_settings
    from sim.faults import FaultProfile

    try:
        apply_settings(values, SimConfig(), FaultProfile.named("thesis"))
    except SimulationError as exc:
        raise ExperimentError(exc.describe(), file=file, line=line, field=field) from None


def split_setting(params: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """A setting's chart parameters (no dot) and simulator settings (``sim.*``, ``faults.*``)."""
    chart = {k: v for k, v in params.items() if "." not in k}
    return chart, {k: v for k, v in params.items() if "." in k}


def _frozen_params(items: Any) -> tuple[tuple[str, Any], ...]:
    """Generator keyword arguments as a hashable tuple (YAML/JSON lists become tuples)."""
    return tuple((str(k), tuple(v) if isinstance(v, list) else v) for k, v in items)


#: label prefix of a generated world: ``generated:SEED{generator arguments as JSON}``
GENERATED = "generated:"


def generated_label(seed: int, params: tuple[tuple[str, Any], ...]) -> str:
    """The label of generated world ``seed`` (results rows name their world by it)."""
    return f"{GENERATED}{seed}{json.dumps(dict(params), sort_keys=True) if params else ''}"


def world_from_label(label: str) -> WorldRef:
    """The world a label names: the inverse of the labels :func:`load_spec` gives (generated, a built-in
    name, or a resolved file path)."""
    if not label.startswith(GENERATED):
        return WorldRef(label, label)
    seed, brace, rest = label[len(GENERATED):].partition("{")
    params = _frozen_params(sorted(json.loads(brace + rest).items())) if brace else ()
    return WorldRef(label, "generated", int(seed), params)


def builtin_specs() -> list[str]:
    return sorted(p.stem for p in SPECS_DIR.glob("*.yaml"))


def _line_of(node: Any, path: list[str | int]) -> int | None:
    """1-based line of the deepest element of ``path`` that ruamel recorded a position for."""
    line = None
    for part in path:
        lc = getattr(node, "lc", None)
        try:
            if isinstance(part, int) and lc is not None:
                line = lc.item(part)[0] + 1
            elif lc is not None:
                line = lc.key(part)[0] + 1
            node = node[part]
        except (KeyError, IndexError, TypeError, AttributeError):
            break
    return line


def read_spec_document(
    name_or_path: str | Path, *, folder: Path, schema: Mapping[str, Any], what: str
) -> tuple[Path, Any]:
    """The YAML file ``name_or_path`` (or the built-in ``folder/NAME.yaml``) read with its line marks and
    validated against ``schema``; returns its path and its ruamel tree. Shared by sweep and tune specs.

    :param what: what the file is, for the message when there is none (``spec``, ``tune spec``).
    :raises ExperimentError: naming file, line and field of the first problem.
    """
    path = Path(name_or_path)
    if not path.is_file():
        builtin = folder / f"{name_or_path}.yaml"
        if not builtin.is_file():
            names = ", ".join(sorted(p.stem for p in folder.glob("*.yaml")))
            raise ExperimentError(
                f"no such {what} file or built-in {what} (built-in: {names})", file=str(name_or_path)
            )
        path = builtin
    try:
        data = YAML(typ="rt").load(path.read_text())
    except YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        raise ExperimentError(
            f"not valid YAML: {getattr(exc, 'problem', exc)}", file=path, line=mark.line + 1 if mark else None
        ) from None
    except OSError as exc:
        raise ExperimentError(f"cannot read: {exc.strerror}", file=path) from None
    if not isinstance(data, dict):
        raise ExperimentError("expected a mapping at the top level", file=path, line=1)
    errors = sorted(
        jsonschema.Draft202012Validator(schema).iter_errors(data), key=lambda e: list(e.absolute_path)
    )
    if errors:
        err = errors[0]
        where = list(err.absolute_path)
        dotted = ".".join(str(p) for p in where) or "(top level)"
        message = err.message if err.validator != "oneOf" else f"{err.instance!r} is not a valid entry"
        raise ExperimentError(message, file=path, line=_line_of(data, where) or 1, field=dotted)
    return path, data


def load_spec(name_or_path: str | Path) -> ExperimentSpec:
    """Load and validate a spec file, or a built-in spec by name (``thesis-4.1``).

    :raises ExperimentError: naming file, line and field of the first problem.
    """
    path, data = read_spec_document(name_or_path, folder=SPECS_DIR, schema=SCHEMA, what="spec")
    return _build(json.loads(json.dumps(data)), data, path)


def _build(data: dict[str, Any], marks: Any, path: Path) -> ExperimentSpec:
    """Expand validated plain ``data``; ``marks`` is the ruamel tree, for line numbers."""
    base = dict(data.get("base", {}))
    if "grid" in data and "settings" in data:
        raise ExperimentError(
            "give either grid or settings, not both",
            file=path,
            line=_line_of(marks, ["settings"]),
            field="settings",
        )
    combos: list[dict[str, Any]]
    if "grid" in data:
        names = list(data["grid"])
        combos = [
            dict(zip(names, values, strict=True))
            for values in itertools.product(*(list(data["grid"][n]) for n in names))
        ]
    elif "settings" in data:
        combos = [dict(s) for s in data["settings"]]
    else:
        combos = [{}]
    settings = tuple(dict.fromkeys(make_setting(base | c) for c in combos))
    worlds: list[WorldRef] = []
    for i, item in enumerate(data["worlds"]):
        if isinstance(item, str):
            candidate = (path.parent / item) if not Path(item).is_absolute() else Path(item)
            source = str(candidate.resolve()) if candidate.suffix and candidate.is_file() else item
            # a file's label is its resolved path: the same label must mean the same world in every spec
            worlds.append(WorldRef(item if source == item else source, source))
        else:
            gen = dict(item["generate"])
            lo, hi = gen.pop("seeds")
            if hi <= lo:
                raise ExperimentError(
                    f"expected seeds [start, stop) with stop > start, got [{lo}, {hi}]",
                    file=path,
                    line=_line_of(marks, ["worlds", i, "generate", "seeds"]),
                    field=f"worlds.{i}.generate.seeds",
                )
            params = _frozen_params(sorted(gen.items()))
            worlds.extend(WorldRef(generated_label(s, params), "generated", s, params) for s in range(lo, hi))
    seeds = data.get("seeds", 10)
    start, count = (0, seeds) if isinstance(seeds, int) else (seeds.get("start", 0), seeds["count"])
    chart = data["controller"].get("chart")
    if chart is not None:
        chart_path = Path(chart) if Path(chart).is_absolute() else path.parent / chart
        if not chart_path.is_file():
            raise ExperimentError(
                "no such chart file",
                file=path,
                line=_line_of(marks, ["controller", "chart"]),
                field="controller.chart",
            )
        chart = str(chart_path.resolve())
    jitter = data.get("start_jitter", {})
    sim_block = dict(data.get("sim", {}))
    check_sim_settings(sim_block, field="sim", file=path, line=_line_of(marks, ["sim"]))
    for setting in settings:
        _, varied = split_setting(setting.as_dict())
        if varied:
            where = "grid" if "grid" in data else "settings" if "settings" in data else "base"
            check_sim_settings(sim_block | varied, field=where, file=path, line=_line_of(marks, [where]))
    return ExperimentSpec(
        name=str(data.get("name", path.stem)),
        description=str(data.get("description", "")),
        controller=str(data["controller"]["kind"]),
        chart=chart,
        contracts=bool(data["controller"].get("contracts", False)),
        settings=settings,
        worlds=tuple(worlds),
        seeds=tuple(range(start, start + count)),
        baseline=make_setting(dict(data.get("baseline", THESIS_DEFAULT))),
        faults=str(data.get("faults", "clean")),
        position_sd=float(jitter.get("position_sd", 0.0)),
        heading_sd_deg=float(jitter.get("heading_sd_deg", 0.0)),
        max_time=float(data.get("max_time", 3600.0)),
        batch=int(data.get("batch", 10)),
        sim=tuple(sorted(sim_block.items())),
    )
