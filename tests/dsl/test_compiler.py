"""Compiler: one statement per primitive, symbolic without paths, guard and retry, determinism."""

from __future__ import annotations

import pytest

from maintplan_cli.artifacts.io import read_artifact
from maintplan_cli.artifacts.mpset import MPSet
from maintplan_cli.artifacts.sequence import Sequence
from maintplan_cli.dsl import ast
from maintplan_cli.dsl.checker import check_program
from maintplan_cli.dsl.compiler import compile_program, compile_text
from maintplan_cli.dsl.formatter import format_program
from maintplan_cli.dsl.parse import parse_program
from maintplan_cli.dsl.service import compile_command
from maintplan_cli.errors import InputError
from tests.dsl.fixtures import PRIMITIVES


def _load(valve):
    return read_artifact(valve["sequence"], Sequence).data, read_artifact(valve["mpset"], MPSet).data


def test_one_statement_per_primitive_in_sequence_order(valve_program):
    _, text = valve_program
    prog = parse_program(text).program
    prims = [s for s in ast.walk(prog.body) if isinstance(s, ast.Primitive) and s.op != "move"]
    assert [p.primitive_id for p in prims] == [f"{op}:{c}" for op, c, *_ in PRIMITIVES]
    twist = prims[1]
    assert (twist.tool.text, twist.torque, twist.rotate) == ("sd.M4", 0.8, 12.566)
    assert (twist.transition.pre.text, twist.transition.post.text) == ("rot", "fits")
    moves = [s for s in ast.walk(prog.body) if isinstance(s, ast.Primitive) and s.op == "move"]
    assert all(m.via is not None for m in moves)  # with paths: every leg follows its planned path
    pulls = [p for p in prims if p.op == "pull"]
    assert all(p.via is not None and p.via.text == f"{p.component.text}.pull.path" for p in pulls)
    assert prog.path_refs()["connector.pull.path"].ref.text == "pull:connector"


def test_emit_parse_emit_is_stable(valve_program):
    _, text = valve_program
    assert format_program(parse_program(text).program) == text


def test_without_paths_motions_stay_symbolic(tmp_path):
    from tests.dsl.fixtures import write_valve

    files = write_valve(tmp_path, paths=False)
    out = tmp_path / "p.mpl"
    compile_command(files["sequence"], out)
    text = out.read_text()
    assert " via " not in text and "paths " not in text
    assert check_program(text, base_dir=tmp_path).ok


def test_guard_retry_and_determinism(valve):
    seq, mp = _load(valve)
    from maintplan_cli.artifacts.beliefs import Beliefs

    bel = read_artifact(valve["beliefs"], Beliefs).data
    a = compile_text(seq, mp, beliefs=bel, retry=2)
    b = compile_text(seq, mp, beliefs=bel, retry=2)
    assert a == b
    prog = parse_program(a).program
    g = prog.body[0]
    assert isinstance(g, ast.Guard) and g.component.text == "valve" and isinstance(g.orelse[0], ast.Abort)
    retries = [s for s in ast.walk(prog.body) if isinstance(s, ast.Retry)]
    assert len(retries) == 2 and all(r.count == 2 and r.body[0].op == "twist" for r in retries)
    unguarded = compile_program(seq, mp, beliefs=bel, guard=None)
    assert not any(isinstance(s, ast.Guard) for s in unguarded.body)


def test_order_naming_an_unknown_primitive_is_an_input_error(valve):
    seq, mp = _load(valve)
    seq = seq.model_copy(update={"order": seq.order + ["pull:nothing"]})
    with pytest.raises(InputError, match=r"order\[7\]: primitive 'pull:nothing' is not in the mpset"):
        compile_program(seq, mp)
