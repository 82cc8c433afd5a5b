"""Write the C controller of a chart: the generated core + the platform layer + a Makefile.

:func:`generate` renders the jinja2 templates of ``generator/templates/`` with the context of
:func:`generator.codegen.build_context` into ``out_dir`` (``hc_core.h``, ``hc_statechart.c`` and, when
the chart calls navigation functions, ``hc_navigation_api.h``), adds the static engine headers of
``generator/engine/`` (``hc_engine.h``, ``hc_python_ops.h``: plain C, no template), then copies the
platform layer (``generator/c/``, :func:`generator.c_layout.assemble`) and writes the
Makefile (:func:`generator.build.write_makefile`). The result builds with
:func:`generator.build.build` or ``make linux`` / ``make windows``.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import jinja2

from generator.build import write_makefile
from generator.c_layout import assemble
from generator.codegen import DEFAULT_CONTROL_PERIOD, build_context
from hillclimb.errors import GenerationError
from statecharts.loader import load_chart
from statecharts.model import ChartModel

TEMPLATES = Path(__file__).resolve().parent / "templates"
#: the static part of every core (plain C, no template): the chart-independent engine helpers and
#: Python's operator semantics, copied beside the generated files
ENGINE = Path(__file__).resolve().parent / "engine"
ENGINE_FILES = ("hc_engine.h", "hc_python_ops.h")
#: template → generated file name (hc_navigation_api.h only for charts that call navigation functions)
CORE_FILES = {
    "hc_core.h.j2": "hc_core.h",
    "hc_statechart.c.j2": "hc_statechart.c",
    "navigation_api.h.j2": "hc_navigation_api.h",
}


def _environment() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(TEMPLATES)),
        undefined=jinja2.StrictUndefined,  # a missing context key is a bug, not an empty string
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        autoescape=False,  # noqa: S701 - C source, not HTML
    )


def render_core(model: ChartModel, *, control_period: float = DEFAULT_CONTROL_PERIOD) -> dict[str, str]:
    """File name → text of the generated core of ``model``.

    :raises GenerationError: something in the chart cannot be translated exactly.
    """
    context = build_context(model, control_period=control_period)
    env = _environment()
    out = {}
    for template, name in CORE_FILES.items():
        if name == "hc_navigation_api.h" and context["navigation"] is None:
            continue
        out[name] = env.get_template(template).render(**context)
    for name in ENGINE_FILES:
        out[name] = (ENGINE / name).read_text()
    return out


def generate(
    chart_path_or_model: str | Path | ChartModel,
    out_dir: str | Path,
    *,
    params: Mapping[str, str] | None = None,
    control_period: float = DEFAULT_CONTROL_PERIOD,
) -> list[Path]:
    """Generate the C controller of a chart into ``out_dir``; returns the files written, sorted.

    :param chart_path_or_model: a chart YAML (loaded with ``params``) or an already loaded model.
    :param params: ``--param`` overrides, ``{NAME: VALUE-string}`` (only with a path; a model already
        carries its values).
    :param control_period: seconds per tick, the clock of ``after()``/``idle()`` (15 ms in CyberSim).
    :raises ChartError, ParameterError: from loading the chart.
    :raises GenerationError: a construct that cannot be translated exactly, naming the element.
    """
    if isinstance(chart_path_or_model, ChartModel):
        if params:
            raise GenerationError(
                "params are applied when loading a chart; pass a path, or load the model "
                "with load_chart(path, params=...)",
                field="params",
            )
        model = chart_path_or_model
    else:
        model = load_chart(chart_path_or_model, params=params)
    files = render_core(model, control_period=control_period)
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
        stale = out / "hc_navigation_api.h"
        if "hc_navigation_api.h" not in files and stale.is_file():
            stale.unlink()  # left over from an earlier chart that used navigation
        for name, text in files.items():
            path = out / name
            if not path.is_file() or path.read_text() != text:  # unchanged files keep their mtime
                path.write_text(text)
        assemble(out, out)
        write_makefile(out)
    except OSError as exc:
        raise GenerationError(
            f"cannot write the generated controller: {exc.strerror or exc}", file=out
        ) from None
    return sorted(p for p in out.rglob("*") if p.is_file())
