"""Shared fixtures: paths to the repository, the sample assemblies and ../shared/data."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SAMPLES = REPO / "sample_assemblies"
SHARED_DATA = Path(os.environ.get("MAINTPLAN_SHARED_DATA", REPO.parent / "shared" / "data"))


@pytest.fixture
def shared_data() -> Path:
    """../shared/data, or skip cleanly where it is absent (a user's clone)."""
    if not SHARED_DATA.is_dir():
        pytest.skip(f"reference data not found at {SHARED_DATA} (set MAINTPLAN_SHARED_DATA)")
    return SHARED_DATA


@pytest.fixture
def samples() -> Path:
    return SAMPLES
