"""Shared test fixtures: the real motion-capture data, the default database, the app."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from dualmotion.database import Database
from dualmotion.server import create_app

REPO = Path(__file__).resolve().parents[1]
# The shared data sits beside the repository (in CI too); an override helps elsewhere.
MOCAP = Path(os.environ.get("DUALMOTION_MOCAP", REPO.parent / "shared" / "mocap"))


@pytest.fixture(scope="session")
def mocap() -> Path:
    if not MOCAP.is_dir():
        pytest.fail(f"real motion-capture data not found at {MOCAP} (set DUALMOTION_MOCAP)")
    return MOCAP


@pytest.fixture(scope="session")
def db() -> Database:
    """The embedded default database (files with a database of their own override this)."""
    return Database.open_default()


@pytest.fixture(scope="module")
def app(db, tmp_path_factory):
    """The real app on the default database, with a designs file of its own per test module."""
    return create_app(db, tmp_path_factory.mktemp("designs") / "designs.sqlite")


@pytest.fixture(scope="module")
def client(app):
    with TestClient(app) as c:
        yield c
