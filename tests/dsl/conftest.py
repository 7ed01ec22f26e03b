"""Fixtures of the DSL tests: the valve job on disk and its compiled program."""

from __future__ import annotations

import pytest

from tests.dsl.fixtures import write_valve


@pytest.fixture
def valve(tmp_path):
    """Artifacts of the valve job in tmp_path (kind -> file)."""
    return write_valve(tmp_path)


@pytest.fixture
def valve_program(valve):
    """(program path, text) compiled from the valve job with paths."""
    from maintplan_cli.dsl.service import compile_command

    out = valve["sequence"].parent / "program.mpl"
    compile_command(valve["sequence"], out, paths=valve["paths"])
    return out, out.read_text()
