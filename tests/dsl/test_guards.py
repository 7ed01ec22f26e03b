"""Guards per primitive: every primitive on a component whose belief is below its P_trust."""

from __future__ import annotations

import json

import pytest

from maintplan_cli.artifacts.beliefs import Beliefs
from maintplan_cli.artifacts.io import read_artifact, write_artifact
from maintplan_cli.artifacts.mpset import MPSet
from maintplan_cli.artifacts.sequence import Sequence
from maintplan_cli.dsl import ast
from maintplan_cli.dsl.checker import check_program
from maintplan_cli.dsl.compiler import compile_program
from maintplan_cli.dsl.interpreter import interpret
from maintplan_cli.dsl.parse import parse_program
from maintplan_cli.dsl.service import compile_command
from maintplan_cli.dsl.skills import load_skills


def _unsure(valve, component: str, probability: list[float], state: str = "uncertain") -> Beliefs:
    """The valve job's beliefs with ``component`` below P_trust (as a part no frame saw, admitted)."""
    art = read_artifact(valve["beliefs"], Beliefs)
    comps = [b.model_copy(update={"probability": probability, "log_odds": [0.0] * len(probability), "state": state})
             if b.id == component else b for b in art.data.components]
    art = art.model_copy(update={"data": art.data.model_copy(update={"components": comps})})
    write_artifact(valve["beliefs"], art)
    return art


def _guarded(body, under=()) -> dict[str, tuple[str, ...]]:
    """primitive id -> the components of the guards around it (outermost first)."""
    out = {}
    for st in body:
        if isinstance(st, ast.Guard):
            out.update(_guarded(st.then, under + (st.component.text,)))
        elif isinstance(st, ast.Retry):
            out.update(_guarded(st.body, under))
        elif isinstance(st, ast.Primitive) and st.op != "move":
            out[st.primitive_id] = under
    return out


def test_only_the_unconfirmed_components_primitives_are_guarded(valve):
    bel = _unsure(valve, "screw_2", [0.5]).data
    seq, mp = read_artifact(valve["sequence"], Sequence).data, read_artifact(valve["mpset"], MPSet).data
    prog = compile_program(seq, mp, beliefs=bel, retry=2)
    got = _guarded(prog.body)
    # the target's guard around everything, screw_2's around its own two primitives only
    assert got == {p.id: ("valve", "screw_2") if p.component == "screw_2" else ("valve",) for p in mp.primitives}
    inner = [g for g in ast.walk(prog.body) if isinstance(g, ast.Guard) and g.component.text == "screw_2"]
    assert len(inner) == 2 and all(g.threshold == 0.9 and isinstance(g.orelse[0], ast.Abort) for g in inner)
    # the move to the approach is inside the guard: nothing goes towards an unconfirmed part
    assert all(g.then[0].op == "move" for g in inner)
    # without the target guard the per-primitive guards stay
    bare = compile_program(seq, mp, beliefs=bel, guard=None)
    assert _guarded(bare.body) == {p.id: ("screw_2",) if p.component == "screw_2" else () for p in mp.primitives}


def test_all_confirmed_means_only_the_target_guard(valve):
    bel = read_artifact(valve["beliefs"], Beliefs).data
    seq, mp = read_artifact(valve["sequence"], Sequence).data, read_artifact(valve["mpset"], MPSet).data
    got = _guarded(compile_program(seq, mp, beliefs=bel).body)
    assert set(got.values()) == {("valve",)}


def test_an_unconfirmed_part_stops_the_run_before_it_is_touched(valve):
    _unsure(valve, "screw_2", [0.6, 0.7])
    out = valve["sequence"].parent / "program.mpl"
    compile_command(valve["sequence"], out, paths=valve["paths"])
    text = out.read_text()
    assert parse_program(text).program is not None
    r = check_program(text, base_dir=out.parent)
    assert r.ok, r.issues
    run = interpret(r.program, r.context, r.units, load_skills())
    assert run["outcome"] == "aborted" and "screw_2 not confirmed by vision before twist:screw_2" in run["message"]
    done = [s.get("primitive") for s in run["steps"] if s["kind"] == "primitive" and s.get("primitive")]
    assert "twist:screw_2" not in done and "twist:screw_1" in done
    guard = [s for s in run["steps"] if s["kind"] == "guard"][-1]
    assert guard["belief"] == pytest.approx(0.7) and guard["branch"] == "else"
    # confirmed by vision in the meantime (a later beliefs file): the same program completes
    art = json.loads(valve["beliefs"].read_text())
    for b in art["data"]["components"]:
        if b["id"] == "screw_2":
            b["probability"] = [0.7, 0.95]
    valve["beliefs"].write_text(json.dumps(art))
    r = check_program(text, base_dir=out.parent)
    assert interpret(r.program, r.context, r.units, load_skills())["outcome"] == "completed"
