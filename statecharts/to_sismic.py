"""Turn a :class:`~statecharts.model.ChartModel` into a sismic :class:`~sismic.model.Statechart`.

The model is written back as plain sismic YAML (includes composed, so sismic never sees
``include``; the preamble as assignments of the values in force, so sismic's context starts with the
declared defaults and ``--param`` overrides) and imported with :func:`sismic.io.import_from_yaml`,
which validates it. A composed chart therefore runs in sismic exactly as written.
"""

from __future__ import annotations

from io import StringIO
from typing import Any

from ruamel.yaml import YAML
from ruamel.yaml.scalarstring import LiteralScalarString
from sismic.exceptions import StatechartError
from sismic.io import import_from_yaml
from sismic.model import Statechart

from hillclimb.errors import ChartError
from statecharts.declarations import preamble_source
from statecharts.model import ChartModel, Contracts, TransitionModel

_TYPES = {"final": "final", "shallow_history": "shallow history", "deep_history": "deep history"}
_PRIORITIES = {1: "high", -1: "low"}


def _code(text: str) -> str:
    return LiteralScalarString(text + "\n") if "\n" in text else text


def _contract(contracts: Contracts) -> list[dict[str, str]]:
    return (
        [{"before": c.code} for c in contracts.preconditions]
        + [{"after": c.code} for c in contracts.postconditions]
        + [{"always": c.code} for c in contracts.invariants]
    )


def _transition(t: TransitionModel) -> dict[str, Any]:
    out: dict[str, Any] = {}
    if t.target is not None:
        out["target"] = t.target
    for key in ("event", "guard", "action"):
        value = getattr(t, key)
        if value is not None:
            out[key] = _code(value)
    if t.priority:
        out["priority"] = _PRIORITIES.get(t.priority, t.priority)
    if t.contracts:
        out["contract"] = _contract(t.contracts)
    return out


def _state(model: ChartModel, name: str) -> dict[str, Any]:
    s = model.states[name]
    out: dict[str, Any] = {"name": s.name}
    if s.kind in _TYPES:
        out["type"] = _TYPES[s.kind]
    if s.memory is not None:
        out["memory"] = s.memory
    if s.initial is not None:
        out["initial"] = s.initial
    if s.on_entry:
        out["on entry"] = _code(s.on_entry)
    if s.on_exit:
        out["on exit"] = _code(s.on_exit)
    if s.contracts:
        out["contract"] = _contract(s.contracts)
    transitions = [_transition(t) for t in model.transitions_from(name)]
    if transitions:
        out["transitions"] = transitions
    if s.children:
        out["parallel states" if s.kind == "orthogonal" else "states"] = [
            _state(model, c) for c in s.children
        ]
    return out


def to_sismic_dict(model: ChartModel) -> dict[str, Any]:
    """The plain sismic mapping of ``model`` (what :func:`to_sismic_yaml` writes)."""
    chart: dict[str, Any] = {"name": model.name}
    if model.description:
        chart["description"] = _code(model.description)
    preamble = preamble_source(model.declarations, uses_math=model.uses_math)
    if preamble:
        chart["preamble"] = LiteralScalarString(preamble + "\n")
    chart["root state"] = _state(model, model.root)
    return {"statechart": chart}


def to_sismic_yaml(model: ChartModel) -> str:
    """``model`` as plain sismic YAML text (includes composed, parameter values applied)."""
    out = StringIO()
    yaml = YAML(typ="rt")
    yaml.default_flow_style = False
    yaml.width = 4096
    yaml.dump(to_sismic_dict(model), out)
    return out.getvalue()


def to_sismic(model: ChartModel) -> Statechart:
    """A validated sismic statechart equivalent to ``model``.

    :raises ChartError: when sismic rejects the chart (e.g. a compound state without a valid initial).
    """
    try:
        return import_from_yaml(to_sismic_yaml(model))
    except StatechartError as exc:
        cause = exc.__cause__
        detail = f"{exc}" + (f" ({cause})" if cause is not None and str(cause) else "")
        raise ChartError(f"sismic rejects the chart: {detail}", file=model.source) from None


def transition_labels(model: ChartModel, statechart: Statechart) -> dict[int, str]:
    """``id(sismic transition)`` → the model's trace label (:attr:`TransitionModel.label`).

    sismic keeps each state's transitions in the order :func:`to_sismic` wrote them (the model's), so
    the n-th transition of a state in sismic is the n-th in the model.
    """
    labels: dict[int, str] = {}
    for name in model.states:
        for ours, theirs in zip(model.transitions_from(name), statechart.transitions_from(name), strict=True):
            labels[id(theirs)] = ours.label
    return labels
