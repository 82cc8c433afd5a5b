"""The documented Python API (hillclimb/api.py): its docstring examples are the test."""

from __future__ import annotations

import doctest
from pathlib import Path

import pytest

import hillclimb.api

REPO = Path(__file__).resolve().parent.parent


def test_api_examples(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(REPO)  # the examples name charts relative to a checkout
    result = doctest.testmod(hillclimb.api, optionflags=doctest.ELLIPSIS)
    assert result.attempted >= 10
    assert result.failed == 0
