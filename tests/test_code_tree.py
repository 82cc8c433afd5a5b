"""The typed expression tree of chart code (statecharts/code.py), built once by the loader's checks."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import statecharts.code as nodes
from hillclimb.errors import HillclimbError
from statecharts.loader import load_chart
from statecharts.model import ChartModel

REPO = Path(__file__).resolve().parent.parent


def _loads(path: Path) -> bool:
    try:
        load_chart(path, lenient=True)
    except HillclimbError:
        return False  # malformed on purpose (bad YAML, include conflict, …): no code to compare
    return True


FIXTURES, THESIS = REPO / "tests" / "fixtures", REPO / "statecharts" / "charts"
ALL = [*sorted(FIXTURES.rglob("*.yaml")), *sorted(THESIS.glob("*.yaml"))]
CHARTS = [p for p in ALL if _loads(p)]


def _texts(model: ChartModel) -> dict[tuple[str, object, str], tuple[str, str]]:
    pieces = zip(model.code_keys(), model.iter_code(), strict=True)
    out = {k: (role, code) for k, (_e, role, code, _l, _f) in pieces}
    contracts = zip(model.contract_keys(), model.iter_contracts(), strict=True)
    out.update({k: (role, code) for k, (_e, role, code, _l, _f) in contracts})
    return out


def _dump(text: str, role: str) -> str:
    return ast.dump(ast.parse(text.strip(), mode="exec" if role in ("action", "entry", "exit") else "eval"))


@pytest.mark.parametrize("path", CHARTS, ids=lambda p: str(p.relative_to(REPO)))
def test_every_tree_is_the_code_it_was_built_from(path: Path) -> None:
    model = load_chart(path, lenient=True)
    for key, (role, text) in _texts(model).items():
        tree = model.code.get(key)
        if tree is not None:
            assert _dump(nodes.unparse(tree), role) == _dump(text, role), (key, text)


def test_the_thesis_controller_is_all_trees() -> None:
    model = load_chart(REPO / "statecharts" / "charts" / "controller.yaml")
    assert set(model.code) == set(model.code_keys()) | set(model.contract_keys())
    assert len(model.code) > 60


def _guard(tmp_path: Path, guard: str) -> nodes.Expr:
    path = tmp_path / "c.yaml"
    path.write_text(
        "statechart:\n  name: c\n  preamble: |\n    n: int = 0\n    x: float = 0.0\n    f: bool = False\n"
        "  root state:\n    name: r\n    initial: A\n    states:\n      - name: A\n        transitions:\n"
        f"          - target: B\n            guard: {guard}\n      - name: B\n"
    )
    model = load_chart(path)
    tree = model.tree("transition", 0, "guard")
    assert tree is not None and tree.expression is not None
    return tree.expression


@pytest.mark.parametrize(
    ("guard", "types"),
    [
        ("n / 2 > 1", ("bool", "float", "int", "int", "int")),  # true division is float, as in Python
        ("n // 2 + f > 0", ("bool", "int", "int", "int", "int", "bool", "int")),  # bool arithmetic is int
        ("(n or x) > 0", ("bool", "float", "int", "float", "int")),
        ("math.floor(x) == n", ("bool", "int", "float", "int")),
        ("abs(-x) if f else wallSignal", ("float", "bool", "float", "float", "float", "int")),
        ("bumpLeft and not wall", ("bool", "bool", "bool", "bool")),
    ],
)
def test_expression_types_follow_python(tmp_path: Path, guard: str, types: tuple[str, ...]) -> None:
    root = _guard(tmp_path, guard)
    got = tuple(node.type for node in nodes.walk(nodes.Code("guard", expression=root)))  # type: ignore[union-attr]
    assert got == types


def test_strings_and_origins(tmp_path: Path) -> None:
    root = _guard(tmp_path, "active('A') and wallSignal > n and after(1.5)")
    assert isinstance(root, nodes.BoolOp)
    active, compare, after = root.values
    assert isinstance(active, nodes.Call) and (active.func, active.text, active.args) == ("active", "A", ())
    assert isinstance(compare, nodes.Compare)
    assert [o.origin for o in compare.operands if isinstance(o, nodes.Name)] == ["input", "declaration"]
    assert isinstance(after, nodes.Call) and after.args == (nodes.Const(1.5, "float", 1),)


def test_sismic_is_given_the_checked_trees_only(tmp_path: Path) -> None:
    from hillclimb.errors import ChartError
    from statecharts.to_sismic import to_sismic

    model = load_chart(REPO / "statecharts" / "charts" / "controller.yaml")
    chart = to_sismic(model)
    guards = 0
    for name in model.states:  # sismic keeps each state's transitions in the model's order
        for ours, theirs in zip(model.transitions_from(name), chart.transitions_from(name), strict=True):
            if ours.guard:
                assert theirs.guard == nodes.unparse(model.code[("transition", ours.index, "guard")])
                guards += 1
    assert guards > 20
    rejected = load_chart(FIXTURES / "charts" / "subset_comprehension.yaml", lenient=True)
    with pytest.raises(ChartError, match="outside the checked subset cannot be given to sismic"):
        to_sismic(rejected)
    assert to_sismic(rejected, checked=False)  # a diagram may still show it


def test_event_parameters_are_typed_nodes(tmp_path: Path) -> None:
    """``event.p`` is an EventParam typed by inference, ``send('E', p=v)`` a Call with keywords; a type
    learnt from one event's send flows into another's through a forwarded parameter (fixpoint)."""
    path = tmp_path / "e.yaml"
    path.write_text(
        "statechart:\n  name: e\n  preamble: |\n    limit = 2.5\n  root state:\n    name: r\n"
        "    initial: A\n    states:\n      - name: A\n        transitions:\n"
        "          - event: relay\n            target: A\n            action: send('out', v=event.x + 1)\n"
        "          - event: go\n            target: A\n            action: send('relay', x=limit)\n"
        "          - event: out\n            target: A\n            guard: event.v > limit\n"
    )
    model = load_chart(path)
    assert [(p.event, p.name, p.type) for p in model.event_parameters] == [
        ("out", "v", "float"),
        ("relay", "x", "float"),
    ]
    relay = next(t for t in model.transitions if t.event == "relay")
    (do,) = model.code[("transition", relay.index, "action")].statements
    assert isinstance(do, nodes.Do) and do.call.func == "send" and do.call.text == "out"
    ((name, value),) = do.call.keywords
    assert name == "v" and isinstance(value, nodes.Binary) and value.type == "float"
    assert value.left == nodes.EventParam("relay", "x", "float", line=1)
    out = next(t for t in model.transitions if t.event == "out")
    guard = model.code[("transition", out.index, "guard")].expression
    assert isinstance(guard, nodes.Compare)
    assert guard.operands[0] == nodes.EventParam("out", "v", "float", line=1)
    assert nodes.unparse(model.code[("transition", relay.index, "action")]) == "send('out', v=(event.x + 1))"
