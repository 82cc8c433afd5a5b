"""Contracts go through the checked subset (issue 12 item 1): sismic never evaluates unchecked code."""

from __future__ import annotations

from pathlib import Path

import pytest
from sismic.exceptions import ContractError
from sismic.interpreter import Interpreter

from hillclimb.cli import main
from hillclimb.errors import ChartError
from runtime.sismic_controller import SismicController
from statecharts.loader import load_chart
from statecharts.to_sismic import to_sismic

CHART = """\
statechart:
  name: contracts
  preamble: |
    n: int = 0
  root state:
    name: root
    initial: A
    contract:
      - always: {always}
    states:
      - name: A
        transitions:
          - target: A
            guard: bumpLeft
            action: n += 1
            contract:
              - before: n >= 0
              - after: n == __old__.n + 1
"""


def _chart(tmp_path: Path, always: str) -> Path:
    path = tmp_path / "c.yaml"
    path.write_text(CHART.format(always=always))
    return path


def test_code_execution_from_a_contract_is_refused_by_every_command(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    canary = tmp_path / "canary"
    path = _chart(tmp_path, f"\"__import__('os').system('touch {canary}') == 0\"")
    commands = [
        ["check", str(path)],
        ["render", str(path), "-o", str(tmp_path / "c.svg")],
        ["generate", str(path), "--out", str(tmp_path / "gen")],
        ["run", "--chart", str(path), "--contracts", "--max-time", "1"],
    ]
    for command in commands:
        assert main(command) == 2, command
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1, err
        assert err.startswith(f"error: {path}:9: state root (contract always): ")
        assert "call of __import__('os').system is outside the C-translatable subset" in err
    with pytest.raises(ChartError, match="contract always"):
        SismicController(1, chart=path, contracts=True)
    assert not canary.exists()


@pytest.mark.parametrize(
    ("always", "message"),
    [
        ("open('x').read() == ''", r"call of open\('x'\).read is outside the C-translatable subset"),
        ("n.__class__ == int", "attribute access is outside the C-translatable subset"),
        ("[c for c in 'ab'] == []", "a list comprehension is outside the C-translatable subset"),
    ],
)
def test_contracts_outside_the_subset(tmp_path: Path, always: str, message: str) -> None:
    with pytest.raises(ChartError, match=message):
        load_chart(_chart(tmp_path, f'"{always}"'), lenient=True)


def test_old_only_after_and_always(tmp_path: Path) -> None:
    path = _chart(tmp_path, "n >= 0")
    text = path.read_text().replace("- before: n >= 0", "- before: __old__.n >= 0")
    path.write_text(text)
    with pytest.raises(ChartError, match="__old__ exists only in 'after' and 'always' contracts"):
        load_chart(path)


def test_checked_contracts_run_in_sismic(tmp_path: Path) -> None:
    model = load_chart(_chart(tmp_path, "n < 2"))
    interp = Interpreter(to_sismic(model), ignore_contract=False)
    ctx = interp._evaluator._context
    ctx["bumpLeft"] = 0
    interp.execute_once()
    ctx["bumpLeft"] = 1
    interp.execute_once()  # n: 0 -> 1, the postcondition n == __old__.n + 1 holds
    assert ctx["n"] == 1
    with pytest.raises(ContractError, match="n < 2"):
        interp.execute_once()  # n -> 2 breaks the root's invariant


def test_an_undeclared_name_in_a_contract_is_a_finding_for_drawing(tmp_path: Path) -> None:
    # sismic's own charts create variables in actions; drawing them is harmless, running them is not
    from statecharts.analysis import check_model

    path = _chart(tmp_path, "timer >= 0")
    model = load_chart(path, lenient=True)
    (f,) = [f for f in check_model(model) if f.severity == "error"]
    assert (f.kind, f.element, f.line) == ("undeclared", "state root (contract always)", 9)
    with pytest.raises(ChartError, match="name 'timer' is not declared"):
        load_chart(path)
