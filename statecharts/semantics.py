"""sismic's execution orders, computed from the model in one place (issue 10 item 2).

The C generator (and any other consumer) reads these instead of rebuilding a sismic statechart to ask
it; ``tests/test_semantics_orders.py`` pins every function to sismic 1.6.14's own
(``sismic/model/statechart.py``, ``sismic/interpreter/default.py``) on every chart of the fixtures:

- ``depth``: 1 for the root, parent's + 1;
- ``lca``: sismic's ``least_common_ancestor``, the first *strict* ancestor of the source that is a
  strict ancestor of the target (a self-transition's LCA is the state's parent);
- ``sismic_children``: sismic's importer adds the children of a state in *reversed* document order,
  and ``descendants_for`` is a breadth-first walk over them;
- exits of an external transition: the active states among the descendants of the LCA's child on the
  source's side, in reversed ``descendants_for`` order, then that child (``_create_steps``);
- entries: the states from below the LCA down to the target, outermost first;
- transition selection visits source states by (-depth, name); stabilisation visits leaves by
  (-depth, name); deep history restores its memory by (depth, name).
"""

from __future__ import annotations

from statecharts.model import ChartModel, TransitionModel


def depth(model: ChartModel, name: str) -> int:
    """sismic's ``depth_for``: 1 for the root."""
    return len(model.ancestors(name)) + 1


def lca(model: ChartModel, source: str, target: str) -> str | None:
    """sismic's ``least_common_ancestor`` (``None``: only the (absent) top level is common)."""
    above_target = set(model.ancestors(target))
    return next((a for a in model.ancestors(source) if a in above_target), None)


def sismic_children(model: ChartModel, name: str) -> tuple[str, ...]:
    """Children of ``name`` in the order sismic stores them (reversed document order)."""
    return tuple(reversed(model.states[name].children))


def sismic_descendants(model: ChartModel, name: str) -> list[str]:
    """sismic's ``descendants_for``: breadth-first over :func:`sismic_children`."""
    out: list[str] = []
    todo = [name]
    while todo:
        for child in sismic_children(model, todo.pop(0)):
            todo.append(child)
            out.append(child)
    return out


def exited_by(model: ChartModel, t: TransitionModel) -> list[str]:
    """States an external transition exits, in exit order (each only if active at the time)."""
    if t.target is None:
        return []
    top = lca(model, t.source, t.target)
    last = t.source
    for state in model.ancestors(t.source):
        if state == top:
            break
        last = state
    return [*reversed(sismic_descendants(model, last)), last]


def entered_by(model: ChartModel, t: TransitionModel) -> list[str]:
    """States an external transition enters before stabilisation, outermost first."""
    if t.target is None:
        return []
    top = lca(model, t.source, t.target)
    entered = [t.target]
    for state in model.ancestors(t.target):
        if state == top:
            break
        entered.insert(0, state)
    return entered


def by_depth_then_name(model: ChartModel, names: list[str], *, deepest_first: bool) -> list[str]:
    """Selection and stabilisation order (``deepest_first``), or deep-history restore order."""
    sign = -1 if deepest_first else 1
    return sorted(names, key=lambda n: (sign * depth(model, n), n))
