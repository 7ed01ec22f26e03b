"""Relation graphs of the four Table I samples, built once per session (n = 10,000, seed 0)."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.artifacts.assembly import Assembly
from maintplan_cli.artifacts.io import read_artifact
from tests.conftest import SAMPLES

TABLE_I_TARGETS = {"block": "block", "puzzle": "puzzle_1", "screwed_block": "block", "valve": "valve"}


@pytest.fixture(scope="session")
def sample_graphs():
    from maintplan_cli.relgraph.sda import build_relation_graph

    out = {}
    for name in TABLE_I_TARGETS:
        asm = read_artifact(SAMPLES / name / "assembly.yaml", Assembly).data
        out[name] = build_relation_graph(asm, n_samples=10_000, rng=np.random.default_rng(0))
    return out
