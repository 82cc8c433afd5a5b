"""Turn a :class:`~statecharts.model.ChartModel` into a sismic :class:`~sismic.model.Statechart`.

The model is written back as plain sismic YAML (includes composed, so sismic never sees
``include``; the preamble as assignments of the values in force, so sismic's context starts with the
declared defaults and ``--param`` overrides) and imported with :func:`sismic.io.import_from_yaml`,
which validates it. A composed chart therefore runs in sismic exactly as written.

**sismic runs only checked code** (issue 12 item 1): for an interpreter (:func:`to_sismic`), every
guard, action, entry/exit code and contract condition is written from its checked typed tree
(:func:`statecharts.code.unparse`, the same Python syntax tree as the text, tested on every chart), and
code without a tree is refused. ``checked=False`` writes the text as written (``flatten``, PlantUML:
nothing is evaluated there).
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
from statecharts.code import unparse
from statecharts.declarations import preamble_source
from statecharts.model import ChartModel, Contracts, TransitionModel

_TYPES = {"final": "final", "shallow_history": "shallow history", "deep_history": "deep history"}
_PRIORITIES = {1: "high", -1: "low"}


def _code(text: str) -> str:
    return LiteralScalarString(text + "\n") if "\n" in text else text


class _Writer:
    """Writes code either from the checked trees or as written."""

    def __init__(self, model: ChartModel, *, checked: bool) -> None:
        self.model, self.checked = model, checked
        #: code as sismic gets it → the chart's own text (same syntax tree), for messages
        self.sources: dict[str, str] = {}

    def code(self, text: str, key: tuple[str, object, str]) -> str:
        if not self.checked:
            return _code(text)
        tree = self.model.code.get(key)
        if tree is None:
            raise ChartError(
                f"{key[0]} {key[1]} ({key[2]}): code outside the checked subset cannot be given to "
                "sismic",
                file=self.model.source,
            )
        written = unparse(tree)
        self.sources[written.strip()] = text.strip()
        return _code(written)

    def contract(self, kind: str, owner: object, contracts: Contracts) -> list[dict[str, str]]:
        out = []
        for role, conditions in (
            ("before", contracts.preconditions),
            ("after", contracts.postconditions),
            ("always", contracts.invariants),
        ):
            out += [{role: self.code(c.code, (kind, owner, f"{role}:{i}"))} for i, c in enumerate(conditions)]
        return out


def _transition(t: TransitionModel, w: _Writer) -> dict[str, Any]:
    out: dict[str, Any] = {}
    if t.target is not None:
        out["target"] = t.target
    if t.event is not None:
        out["event"] = _code(t.event)
    for key in ("guard", "action"):
        value = getattr(t, key)
        if value is not None:
            out[key] = w.code(value, ("transition", t.index, key))
    if t.priority:
        out["priority"] = _PRIORITIES.get(t.priority, t.priority)
    if t.contracts:
        out["contract"] = w.contract("transition", t.index, t.contracts)
    return out


def _state(model: ChartModel, name: str, w: _Writer) -> dict[str, Any]:
    s = model.states[name]
    out: dict[str, Any] = {"name": s.name}
    if s.kind in _TYPES:
        out["type"] = _TYPES[s.kind]
    if s.memory is not None:
        out["memory"] = s.memory
    if s.initial is not None:
        out["initial"] = s.initial
    if s.on_entry:
        out["on entry"] = w.code(s.on_entry, ("state", name, "entry"))
    if s.on_exit:
        out["on exit"] = w.code(s.on_exit, ("state", name, "exit"))
    if s.contracts:
        out["contract"] = w.contract("state", name, s.contracts)
    transitions = [_transition(t, w) for t in model.transitions_from(name)]
    if transitions:
        out["transitions"] = transitions
    if s.children:
        out["parallel states" if s.kind == "orthogonal" else "states"] = [
            _state(model, c, w) for c in s.children
        ]
    return out


def to_sismic_dict(
    model: ChartModel, *, checked: bool = True, sources: dict[str, str] | None = None
) -> dict[str, Any]:
    """The plain sismic mapping of ``model`` (what :func:`to_sismic_yaml` writes).

    :param checked: write code from the checked trees (refusing code without one), else as written.
    :param sources: filled with code as written for sismic → the chart's own text of it (error messages
        quote what the author wrote, e.g. ``x = 10 // n``, not the unparsed ``x = (10 // n)``).
    :raises ChartError: ``checked`` and some code has no checked tree.
    """
    chart: dict[str, Any] = {"name": model.name}
    if model.description:
        chart["description"] = _code(model.description)
    preamble = preamble_source(model.declarations, uses_math=model.uses_math)
    if preamble:
        chart["preamble"] = LiteralScalarString(preamble + "\n")
    writer = _Writer(model, checked=checked)
    chart["root state"] = _state(model, model.root, writer)
    if sources is not None:
        sources.update(writer.sources)
    return {"statechart": chart}


def to_sismic_yaml(
    model: ChartModel, *, checked: bool = True, sources: dict[str, str] | None = None
) -> str:
    """``model`` as plain sismic YAML text (includes composed, parameter values applied); see
    :func:`to_sismic_dict` for ``checked`` and ``sources``."""
    out = StringIO()
    yaml = YAML(typ="rt")
    yaml.default_flow_style = False
    yaml.width = 4096
    yaml.dump(to_sismic_dict(model, checked=checked, sources=sources), out)
    return out.getvalue()


def to_sismic(
    model: ChartModel, *, checked: bool = True, sources: dict[str, str] | None = None
) -> Statechart:
    """A validated sismic statechart equivalent to ``model``, its code written from the checked trees
    (``checked=False``: as written, for a diagram of a leniently loaded chart; never to interpret).

    :raises ChartError: when sismic rejects the chart (e.g. a compound state without a valid initial),
        or ``checked`` and some code is outside the checked subset.
    """
    yaml_text = to_sismic_yaml(model, checked=checked, sources=sources)
    try:
        return import_from_yaml(yaml_text)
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
