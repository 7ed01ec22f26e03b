"""Detections read as columns (fuse's path): a huge quaternion is one error, no overflow warning."""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest

from maintplan_cli.artifacts.detections import read_detection_columns
from maintplan_cli.errors import ArtifactError

CASE = Path(__file__).resolve().parents[1] / "fuzz" / "cases" / "detections_huge_quaternion.json"


def test_huge_quaternion_is_refused_without_a_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a RuntimeWarning would be a second stderr line
        with pytest.raises(ArtifactError) as e:
            read_detection_columns(CASE)
    assert "quaternion" in str(e.value) and "detections_huge_quaternion.json" in str(e.value)
