"""Checker: each kind of semantic error, at the right token, and a valid program that checks."""

from __future__ import annotations

import re

import pytest

from maintplan_cli.dsl.checker import check_program, render_issues


def _issues(text, base):
    r = check_program(text, base_dir=base)
    return r, [(i.line, i.col, i.message) for i in r.issues]


def test_compiled_program_checks(valve_program):
    path, text = valve_program
    r = check_program(text, base_dir=path.parent)
    assert r.ok, render_issues(r.issues, text, "program.mpl")
    assert r.context.components and r.context.beliefs["valve"] == pytest.approx(0.95)


def _at(text: str, needle: str, nth: int = 0) -> tuple[int, int]:
    """1-based (line, col) of the nth occurrence of needle."""
    idx = -1
    for _ in range(nth + 1):
        idx = text.index(needle, idx + 1)
    line = text.count("\n", 0, idx) + 1
    return line, idx - (text.rfind("\n", 0, idx) + 1) + 1


@pytest.mark.parametrize(
    "old, new, needle, message",
    [
        ("with sd.M4 from screw_1", "with sd.M5 from screw_1", "sd.M5", "unknown tool 'sd.M5'"),
        ("to screw_1.pull.target", "to screw_1.pull.tgt", "screw_1.pull.tgt", "undefined pose 'screw_1.pull.tgt'"),
        ("via connector.pull.leg;", "via connector.leg;", "connector.leg", "undefined path 'connector.leg'"),
        ('"leg:5->pull:connector"', '"leg:9->pull:connector"', '"leg:9', "no path 'leg:9->pull:connector' in paths.json"),
        ("pull airhose_1 with", "pull airhose_9 with", "airhose_9", "component 'airhose_9' is not in the assembly"),
        ("rot(screw_1) -> fits(screw_1)", "fits(screw_1) -> free(screw_1)", "fits(screw_1) -> free(screw_1)",
         "contradicts the relation graph: the relation graph says rot(screw_1)"),
        ("belief(valve)", "belief(vlave)", "vlave", "no belief for 'vlave' in beliefs.json (did you mean 'valve'?)"),
        ('assembly "assembly.json"', 'assembly "missing.json"', '"missing.json"', "assembly file 'missing.json': no such file"),
        ('mpset "mpset.json"', 'mpset "beliefs.json"', '"beliefs.json"', "kind is 'maintplan.beliefs'"),
        ("units m, N, Nm, rad", "units m, N, Nm, grad", "grad", "unknown unit 'grad'"),
        ('robot "sphere:0.02"', 'robot "arm.urdf"', '"arm.urdf"', "robot file 'arm.urdf': no such file"),
        (">= 0.9 {", ">= 1.9 {", "1.9", "not a probability"),
        ("along [0, 0, 1] force 15", "along [0, 1, 1] force 15", "[0, 1, 1]",
         "pull direction [0, 1, 1] leaves the disassembly space of 'airhose_1'"),
        ("along [0, 0, 1] torque 0.8", "along [1, 0, 0] torque 0.8", "[1, 0, 0]",
         "twist axis [1, 0, 0] is not the rotation axis [0.0, 0.0, 1.0] of 'screw_1'"),
    ],
)
def test_semantic_errors_point_at_the_token(valve_program, old, new, needle, message):
    path, text = valve_program
    assert old in text
    bad = text.replace(old, new, 1)
    r, issues = _issues(bad, path.parent)
    assert not r.ok
    where = _at(bad, needle)
    assert any((ln, col) == where and message in msg for ln, col, msg in issues), issues


def test_state_is_tracked_through_the_program(valve_program):
    path, text = valve_program
    # pulling screw_1 twice: the second pull starts from free, not fits
    dup = text.replace("    // step 4:", "    pull screw_1 with gr.3f from screw_1.pull.approach to screw_1.pull.target "
                       ": fits(screw_1) -> free(screw_1);\n    // step 4:")
    r, issues = _issues(dup, path.parent)
    assert any("after the previous primitive it is free(screw_1)" in m for _, _, m in issues)


def test_missing_parts_of_a_primitive(tmp_path):
    r, issues = _issues("program x;\ntool g;\npose a = [0, 0, 0];\npull c with g from a;\n", tmp_path)
    msgs = [m for _, _, m in issues]
    assert "pull needs a transition (: pre(C) -> post(C))" in msgs
    assert "pull needs a goal pose (to POSE) or a path (via PATH)" in msgs


def test_checks_without_files_and_header_rules(tmp_path):
    text = ("program x;\nunits m, mm;\ntool g;\ntool g;\npose a = [0, 0];\npose b = [0, 0, 1] quat [0, 0, 0, 2];\n"
            "path p = \"q\";\nretry 11 { move to a; }\nif belief(c) > 0.5 { move to b; }\n")
    r, issues = _issues(text, tmp_path)
    msgs = " | ".join(m for _, _, m in issues)
    for part in ("second length unit 'mm'", "tool 'g' declared twice", "position needs 3 numbers",
                 "not unit length", "names none", "retry count must be a whole number from 1 to 10",
                 "names no beliefs file"):
        assert part in msgs, part


def test_render_has_file_line_col_source_and_caret(tmp_path):
    text = "program x;\n\tmove to nowhere;\n"
    r = check_program(text, base_dir=tmp_path)
    out = render_issues(r.issues, text, "p.mpl")
    lines = out.splitlines()
    assert re.match(r"p\.mpl:2:10: error: undefined pose 'nowhere'", lines[0])
    assert lines[1] == "    \tmove to nowhere;"
    assert lines[2] == "    \t        ^^^^^^^"
