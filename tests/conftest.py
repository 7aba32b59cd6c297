"""Shared test fixtures: where the real motion-capture data lives."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
# The shared data sits beside the repository (in CI too); an override helps elsewhere.
MOCAP = Path(os.environ.get("DUALMOTION_MOCAP", REPO.parent / "shared" / "mocap"))


@pytest.fixture(scope="session")
def mocap() -> Path:
    if not MOCAP.is_dir():
        pytest.fail(f"real motion-capture data not found at {MOCAP} (set DUALMOTION_MOCAP)")
    return MOCAP
