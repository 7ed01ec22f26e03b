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


CORPUS = REPO / ".cache" / "corpus"


@pytest.fixture(scope="session")
def corpus() -> Path:
    """The generated STEP corpus (``make corpus``); built here when it is missing."""
    if not (CORPUS / ".built").is_file():
        pytest.importorskip("build123d", reason="the corpus extra (build123d, bd_warehouse) is not installed")
        import importlib.util

        spec = importlib.util.spec_from_file_location("build_corpus", SAMPLES / "cad_corpus" / "build_corpus.py")
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        mod.build(CORPUS)
        mod.bad_inputs(CORPUS)
        mod.build(CORPUS, ["flange_joint"], screws=25)
        (CORPUS / ".built").touch()
    return CORPUS
