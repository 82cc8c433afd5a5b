"""Which declared ranges of ``int`` variables are invariants of the chart (proved, not assumed).

A variable's trailing comment may declare a closed range (``turn_sign: int = 1  # [-1, 1]``,
:mod:`statecharts.declarations`); the default value is checked against it when the chart loads, but the
chart's code could still assign a value outside it. :func:`proven_ranges` proves, by interval
arithmetic on the checked expression tree, which ranges no assignment can leave:

- the value of every assignment to the variable (``x = e`` and ``x += e`` alike) lies in its range,
  given that the *other* proven variables lie in theirs (literals are exact, parameters are their
  value, int inputs span their record type, bools are ``[0, 1]``; ``+ - *``, unary ``-``, ``abs``,
  ``min``, ``max``, conditional expressions and ``%`` by a positive constant are followed exactly;
  anything else, e.g. an event parameter or a navigation result, is unbounded);
- the set of proven variables is the greatest one where this holds for every member (start from all
  ranged ``int`` variables, drop one that fails, repeat): every step then keeps every member in range
  (induction over assignments, starting from the checked default).

The C generator stores such a variable in the smallest fixed-width type holding its range
(docs/c-generation.md, "Types"); Python and the C agree because the value never leaves the range.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping

import statecharts.code as nodes
from statecharts.interface import INPUTS
from statecharts.model import ChartModel

Interval = tuple[int, int] | None  # None: unbounded (or not an int)


def proven_ranges(model: ChartModel) -> dict[str, tuple[int, int]]:
    """Variable name → its declared ``(lo, hi)`` for every ``int`` variable whose range is proved an
    invariant of ``model`` (see the module docstring)."""
    candidates = {
        d.name: (int(d.range[0]), int(d.range[1]))
        for d in model.declarations.values()
        if d.kind == "variable" and d.type == "int" and d.range is not None
    }
    assignments = list(_assignments(model))
    changed = True
    while changed:
        changed = False
        for name, (lo, hi) in list(candidates.items()):
            for node in assignments:
                if node.target != name:
                    continue
                value = _interval(node.value, model, candidates)
                if node.op is not None:
                    value = _binary(node.op, candidates[name], value, node.value)
                if value is None or not lo <= value[0] <= value[1] <= hi:
                    del candidates[name]
                    changed = True
                    break
    return candidates


def _assignments(model: ChartModel) -> Iterator[nodes.Assign]:
    for key in model.code_keys():
        tree = model.code.get(key)
        if tree is None:
            continue
        for node in nodes.walk(tree):
            if isinstance(node, nodes.Assign):
                yield node


def _interval(node: nodes.Expr, model: ChartModel, proven: Mapping[str, tuple[int, int]]) -> Interval:
    """Smallest interval interval arithmetic gives for the int value of ``node`` (``None``: unbounded)."""
    if isinstance(node, nodes.Const):
        value = node.value
        return (int(value), int(value)) if isinstance(value, (bool, int)) else None
    if node.type == "bool":
        return (0, 1)  # a bool in int arithmetic is 0 or 1, like Python's
    if node.type != "int":
        return None
    if isinstance(node, nodes.Name):
        decl = model.declarations.get(node.id)
        if decl is not None:
            if decl.kind == "parameter":
                return (int(decl.value), int(decl.value))
            return proven.get(node.id)
        spec = INPUTS.get(node.id)
        if spec is not None and spec.lo is not None and spec.hi is not None:
            return (spec.lo, spec.hi)
        return None
    if isinstance(node, nodes.Unary):
        inner = _interval(node.operand, model, proven)
        if inner is None or node.op == "not":
            return None
        return inner if node.op == "+" else (-inner[1], -inner[0])
    if isinstance(node, nodes.Binary):
        return _binary(node.op, _interval(node.left, model, proven), _interval(node.right, model, proven),
                       node.right)
    if isinstance(node, nodes.IfExp):
        a, b = _interval(node.body, model, proven), _interval(node.orelse, model, proven)
        return None if a is None or b is None else (min(a[0], b[0]), max(a[1], b[1]))
    if isinstance(node, nodes.Call) and node.func in ("abs", "min", "max"):
        args = [_interval(a, model, proven) for a in node.args]
        if not args or any(a is None for a in args):
            return None
        bounds = [a for a in args if a is not None]
        if node.func == "abs" and len(bounds) == 1:
            lo, hi = bounds[0]
            return (0 if lo <= 0 <= hi else min(abs(lo), abs(hi)), max(abs(lo), abs(hi)))
        if node.func == "min" and len(bounds) >= 2:
            return (min(b[0] for b in bounds), min(b[1] for b in bounds))
        if node.func == "max" and len(bounds) >= 2:
            return (max(b[0] for b in bounds), max(b[1] for b in bounds))
    return None


def _binary(op: str, left: Interval, right: Interval, right_node: nodes.Expr) -> Interval:
    if (op == "%" and isinstance(right_node, nodes.Const) and isinstance(right_node.value, int)
            and not isinstance(right_node.value, bool) and right_node.value > 0):
        return (0, right_node.value - 1)  # Python's % by a positive int: the result has its sign
    if left is None or right is None:
        return None
    if op == "+":
        return (left[0] + right[0], left[1] + right[1])
    if op == "-":
        return (left[0] - right[1], left[1] - right[0])
    if op == "*":
        products = [a * b for a in left for b in right]
        return (min(products), max(products))
    return None
