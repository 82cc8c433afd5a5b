"""``hillclimb check``: model checks on a parsed chart.

:func:`check_model` gathers, in this order: constructs outside the C-translatable subset, Moore
violations and undeclared names (:mod:`statecharts.expressions`, the loader's own checks, here as
findings); structure (bad initials, unreachable and trap states, history never re-entered:
:mod:`.structure`); guards never true and guard overlaps without priority (z3, :mod:`.guards`);
unused declarations; the rules of the C translation (:mod:`.translatable`). Errors are exactly what
``generate`` refuses, so ``check`` exit 0 ⇔ ``generate`` succeeds (issue 10 item 1); design defects
sismic and the C both run (overlaps: both report the non-determinism; traps, unreachable states) are
warnings, which ``check --strict`` also counts.
"""

from __future__ import annotations

from collections.abc import Mapping

from statecharts.analysis.guards import guard_findings
from statecharts.analysis.structure import structure_findings, usage_findings
from statecharts.analysis.translatable import c_findings
from statecharts.expressions import check_chart_code
from statecharts.loader import default_navigation
from statecharts.model import ChartModel, Finding

__all__ = ["check_model"]


def _bound_parameters() -> tuple[str, ...]:
    try:
        from runtime.navigation import BOUND_PARAMETERS, OPTIONAL_PARAMETERS
    except ImportError:
        return ()
    return (*BOUND_PARAMETERS, *OPTIONAL_PARAMETERS)


def check_model(model: ChartModel, *, navigation: Mapping[str, object] | None = None) -> list[Finding]:
    """Every finding on ``model`` (loaded with ``lenient=True`` to see code problems as findings)."""
    navigation = default_navigation() if navigation is None else navigation
    code, _use = check_chart_code(model, navigation=navigation)
    findings = [*model.load_findings, *code, *c_findings(model), *structure_findings(model)]
    findings += guard_findings(model, navigation=navigation)
    findings += usage_findings(model, bound=_bound_parameters())
    return findings
