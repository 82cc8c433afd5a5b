"""sismic's orders computed from the model (statecharts/semantics.py), pinned to sismic itself."""

from __future__ import annotations

from pathlib import Path

import pytest

from hillclimb.errors import HillclimbError
from statecharts import semantics
from statecharts.loader import load_chart
from statecharts.to_sismic import to_sismic

REPO = Path(__file__).resolve().parent.parent


def _models():
    out = []
    for path in sorted((REPO / "tests" / "fixtures").rglob("*.yaml")) + sorted(
        (REPO / "statecharts" / "charts").glob("*.yaml")
    ):
        try:
            model = load_chart(path, lenient=True)
            out.append((path, model, to_sismic(model, checked=False)))
        except HillclimbError:
            continue  # malformed on purpose: sismic has no statechart to compare with
    return out


MODELS = _models()
IDS = [str(p.relative_to(REPO)) for p, _, _ in MODELS]


@pytest.mark.parametrize(("path", "model", "sc"), MODELS, ids=IDS)
def test_orders_equal_sismics(path: Path, model, sc) -> None:
    for name in model.states:
        assert semantics.depth(model, name) == sc.depth_for(name)
        assert list(semantics.sismic_children(model, name)) == sc.children_for(name)
        assert semantics.sismic_descendants(model, name) == sc.descendants_for(name)
        for other in model.states:
            assert semantics.lca(model, name, other) == sc.least_common_ancestor(name, other)
    for t in model.transitions:
        if t.target is None:
            continue
        # sismic 1.6.14 _create_steps, with sismic's own tree functions
        lca = sc.least_common_ancestor(t.source, t.target)
        last = t.source
        for state in sc.ancestors_for(t.source):
            if state == lca:
                break
            last = state
        assert semantics.exited_by(model, t) == [*sc.descendants_for(last)[::-1], last]
        entered = [t.target]
        for state in sc.ancestors_for(t.target):
            if state == lca:
                break
            entered.insert(0, state)
        assert semantics.entered_by(model, t) == entered


def test_the_fixtures_cover_nesting_and_regions() -> None:
    assert len(MODELS) >= 20
    assert any(s.kind == "orthogonal" for _, m, _ in MODELS for s in m.states.values())
    assert max(semantics.depth(m, n) for _, m, _ in MODELS for n in m.states) >= 4
