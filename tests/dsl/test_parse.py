"""Parser: SLL/LL two-stage parsing, positions, comments, canonical layout."""

from __future__ import annotations

from maintplan_cli.dsl import ast
from maintplan_cli.dsl.formatter import format_program
from maintplan_cli.dsl.parse import MAX_ERRORS, parse_program

SAMPLE = """// hand-written
program demo;   // trailing
units mm, N, Nm, deg;
tool   sd.M4 "screwdriver";
pose a = [1, 2, 3];
pose b = [1, 2, 9] quat [0, 0, 0, 1] in world;
path p = "leg:start->twist:screw_1";
if belief(valve) >= 0.9 {
  /* inner */ move to a via p;
  retry 3 { twist screw_1 with sd.M4 from a to b along [0,0,1] torque 0.8 rotate 720 : rot(screw_1) -> fits(screw_1); }
} else if belief(valve) < 0.2 {
  abort "gone";
} else {
  abort "unsure"; // why
}
// end
"""


def test_sample_parses_fast_path_with_fields():
    r = parse_program(SAMPLE)
    assert r.issues == [] and r.mode == "SLL"
    p = r.program
    assert p.header.name.text == "demo"
    assert [v.text for v in p.header.get("units").values] == ["mm", "N", "Nm", "deg"]
    assert p.tools()["sd.M4"].description == "screwdriver"
    assert p.poses()["b"].frame.text == "world" and p.poses()["b"].quaternion.values == [0, 0, 0, 1]
    g = p.body[0]
    assert isinstance(g, ast.Guard) and g.threshold == 0.9 and g.else_if
    twist = g.then[1].body[0]
    assert twist.op == "twist" and twist.tool.text == "sd.M4" and twist.rotate == 720.0
    assert twist.transition.pre.text == "rot" and twist.transition.post.text == "fits"
    assert twist.loc == ast.Loc(10, 13)  # 1-based line and column


def test_comments_survive_reformat_and_layout_is_stable():
    text = format_program(parse_program(SAMPLE).program)
    for c in ("// hand-written", "// trailing", "/* inner */", "// why", "// end"):
        assert c in text
    again = format_program(parse_program(text).program)
    assert again == text
    assert "    retry 3 {\n        twist screw_1" in text


def test_whitespace_and_comments_do_not_change_the_tree():
    a = parse_program(SAMPLE).program
    squashed = SAMPLE.replace("  ", " ").replace("// why", "").replace("/* inner */", "/* x\ny */")
    b = parse_program(squashed).program
    strip = lambda p: format_program(p).replace("/* x\ny */\n", "").replace("/* inner */\n", "")  # noqa: E731
    lines_a = [ln.split(" //")[0].strip() for ln in strip(a).splitlines() if not ln.strip().startswith(("//", "/*"))]
    lines_b = [ln.split(" //")[0].strip() for ln in strip(b).splitlines() if not ln.strip().startswith(("//", "/*"))]
    assert [x for x in lines_a if x] == [x for x in lines_b if x]


def test_syntax_errors_are_collected_with_positions():
    r = parse_program("program x;\nmove to a\npull b with c from d to e : fits(b) -> free(b);\n")
    assert r.program is None and r.mode == "LL"
    assert r.issues[0].line == 3 and r.issues[0].col == 1
    assert "expecting" in r.issues[0].message
    r = parse_program("program x;\ntool %;\n")
    assert (r.issues[0].line, r.issues[0].col) == (2, 6) and "character '%'" in r.issues[0].message


def test_garbage_is_rejected_with_a_bounded_number_of_errors():
    garbage = ("}{;@#" * 50 + "\n") * 4200  # about 1 MB
    r = parse_program(garbage)
    assert r.program is None and 1 <= len(r.issues) <= MAX_ERRORS


def test_deep_nesting_is_an_issue_not_a_crash():
    text = "program x;\n" + "retry 1 {" * 3000 + "}" * 3000
    r = parse_program(text)
    assert r.program is None and r.issues
    assert "nested" in r.issues[0].message


def test_keyword_component_names_are_quoted():
    r = parse_program('program "to";\npull "target" with g from a to b : fits("target") -> free("target");\n')
    assert r.issues == []
    text = format_program(r.program)
    assert 'pull "target" with g' in text and 'program "to";' in text
    assert format_program(parse_program(text).program) == text


def test_valve_sample_program_is_canonical_and_consistent(samples):
    from maintplan_cli.dsl.checker import check_program

    path = samples / "valve" / "program.mpl"
    text = path.read_text()
    r = parse_program(text)
    assert r.issues == [] and format_program(r.program) == text
    assert check_program(text, base_dir=path.parent, load_files=False).ok
