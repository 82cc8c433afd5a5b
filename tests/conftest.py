"""Shared test fixtures."""

from __future__ import annotations

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
#: CyberSim reference environments live beside the repository, never inside it (SPEC §5).
CYBERSIM_DIR = REPO.parent / "shared" / "cybersim"


@pytest.fixture
def cybersim_dir() -> Path:
    """The folder of real CyberSim environment files; the test is skipped when it is absent."""
    if not CYBERSIM_DIR.is_dir():
        pytest.skip(f"CyberSim reference data not found at {CYBERSIM_DIR}")
    return CYBERSIM_DIR


def cybersim_file(name: str) -> Path:
    """Path of one CyberSim environment XML by its short name (``nhc1``, ``nhc3``, ``obstacle-front``,
    ``south-ramp-left``); skips the calling test when the reference data is absent."""
    names = {
        "nhc1": "Environment - Navigation and Hill Climb 1.xml",
        "nhc3": "Environment - Navigation and Hill Climb 3.xml",
        "obstacle-front": "Environment - obstacle front.xml",
        "south-ramp-left": "Environment - south ramp left.xml",
    }
    path = CYBERSIM_DIR / names[name]
    if not path.is_file():
        pytest.skip(f"CyberSim reference file not found: {path}")
    return path
