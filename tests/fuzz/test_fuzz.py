"""Seeded-mutation fuzzing of every stage (issue 23): no traceback, no hang, no lost file, no nonsense accepted.

Each stage gets ``CASES[stage]`` seeded cases (tests/fuzz/stages.py): mutants of its
inputs, bad options and unsafe outputs of a small valid job, and the job itself. Every
case must pass the harness's judgement (tests/fuzz/harness.py). The seed is fixed so a
failure reproduces; ``python -m tests.fuzz.run --stage S --n N --log f.jsonl`` runs more.
The failing inputs found on the way are kept in tests/fuzz/cases/ (test_cases.py).
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from tests.fuzz.corpus import build
from tests.fuzz.harness import describe, run_case
from tests.fuzz.stages import STAGES, cases

# cases per stage: sized for ~60-90 s of the whole fuzz suite on 2 cores (most cases are refused
# in milliseconds; the unmutated and still-valid ones run the stage on the small job)
CASES = {
    "relgraph": 40, "mp-plan": 40, "simulate-detections": 40, "fuse": 40, "sequence": 40, "sequence-tsplib": 40,
    "voxelize": 40, "asd": 40, "pathplan": 30, "pathplan-sequence": 20, "compile-dsl": 40, "run": 12,
    "validate": 60,
}
SEED = 23


@pytest.fixture(scope="session")
def fuzz_corpus(tmp_path_factory):
    return build(tmp_path_factory.mktemp("fuzz-corpus"))


@pytest.mark.parametrize("stage", list(STAGES))
def test_stage_survives_mutations(stage, fuzz_corpus, tmp_path):
    work = tmp_path / "work"
    shutil.copytree(fuzz_corpus, work)
    rng = np.random.default_rng([SEED, sum(map(ord, stage))])
    todo = cases(stage, rng, CASES[stage], work)
    bad = [o for o in (run_case(c, work) for c in todo) if o.problems]
    assert not bad, f"{len(bad)}/{len(todo)} cases failed:\n" + "\n".join(describe(o) for o in bad[:8])


def test_every_stage_has_a_case_count():
    assert set(CASES) == set(STAGES)
