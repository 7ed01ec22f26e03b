"""Mutation fuzzing: deleted, inserted and swapped characters never crash or hang the checker.

Every mutant either checks or gives ``file:line:col`` issues inside the text; the
command exits 0 or 1, with only located lines, source lines and carets on stderr.
"""

from __future__ import annotations

import re

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from maintplan_cli.cli.main import app
from maintplan_cli.dsl.checker import check_program, render_issues
from maintplan_cli.dsl.formatter import format_program
from maintplan_cli.dsl.parse import MAX_ERRORS
from tests.dsl.fixtures import write_valve

ALPHABET = st.sampled_from(list("{}[]();:,.=<>-\"\\/*#%$ \t\nabz019_é") + ["->", ">=", "//", "/*", "retry ", "if "])
LOCATED = re.compile(r"^\S+:\d+:\d+: error: ")


@pytest.fixture(scope="module")
def job(tmp_path_factory):
    from maintplan_cli.dsl.service import compile_command

    folder = tmp_path_factory.mktemp("fuzz")
    files = write_valve(folder)
    out = folder / "program.mpl"
    compile_command(files["sequence"], out, paths=files["paths"], retry=2)
    return folder, out.read_text()


def _mutate(text: str, ops) -> str:
    for kind, pos, chunk in ops:
        if not text:
            break
        i = pos % len(text)
        if kind == "delete":
            text = text[:i] + text[i + 1 + len(chunk) % 3:]
        elif kind == "insert":
            text = text[:i] + chunk + text[i:]
        else:
            j = (i + 1 + len(chunk)) % len(text)
            a, b = sorted((i, j))
            text = text[:a] + text[b] + text[a + 1:b] + text[a] + text[b + 1:] if a != b else text
    return text


MUTATIONS = st.lists(st.tuples(st.sampled_from(["delete", "insert", "swap"]), st.integers(0, 10**6), ALPHABET),
                     min_size=1, max_size=4)


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(ops=MUTATIONS)
def test_mutants_check_or_report_located_issues(job, ops):
    folder, text = job
    mutant = _mutate(text, ops)
    r = check_program(mutant, base_dir=folder)
    n_lines = mutant.count("\n") + 1
    assert len(r.issues) <= MAX_ERRORS
    for i in r.issues:
        assert 1 <= i.line <= n_lines and i.col >= 1
    report = render_issues(r.issues, mutant, "p.mpl")
    assert all(LOCATED.match(ln) or ln.startswith("    ") for ln in report.splitlines())
    if r.ok:  # a mutant that still checks is also stable under the formatter
        text1 = format_program(r.program)
        assert check_program(text1, base_dir=folder).ok
        from maintplan_cli.dsl.parse import parse_program

        assert format_program(parse_program(text1).program) == text1


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(ops=MUTATIONS)
def test_cli_exit_codes_on_mutants(job, ops, tmp_path_factory):
    folder, text = job
    p = folder / "mutant.mpl"
    p.write_text(_mutate(text, ops), encoding="utf-8")
    r = CliRunner().invoke(app, ["compile-dsl", "--check", str(p)])
    assert r.exit_code in (0, 1), r.output
    assert "Traceback" not in r.output
    if r.exit_code == 1:
        lines = r.stderr.splitlines()
        assert lines and LOCATED.match(lines[0])
        assert all(LOCATED.match(ln) or ln.startswith("    ") for ln in lines)


def test_every_deleted_character_is_handled(job):
    folder, text = job
    head = text[: text.index("// step 2")]  # header, declarations and the first step
    for i in range(0, len(head), 11):
        r = check_program(head[:i] + head[i + 1:] + "}\n", base_dir=folder)
        assert all(x.line >= 1 and x.col >= 1 for x in r.issues)


def test_a_megabyte_of_garbage_is_rejected(tmp_path):
    import random

    rng = random.Random(0)
    garbage = "".join(rng.choice("{}[]();:,.=<>-\"/*abc 019\n") for _ in range(1 << 20))
    p = tmp_path / "garbage.mpl"
    p.write_text(garbage)
    r = CliRunner().invoke(app, ["compile-dsl", "--check", str(p)])
    assert r.exit_code == 1
    located = [ln for ln in r.stderr.splitlines() if LOCATED.match(ln)]
    assert 1 <= len(located) <= MAX_ERRORS


SEPARATORS = st.sampled_from([" ", "  ", "\n", "\t", "\r\n", " \n\n "])


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seps=st.lists(SEPARATORS, min_size=1, max_size=50), comments=st.booleans(), data=st.randoms())
def test_changed_whitespace_and_comments_still_check(job, seps, comments, data):
    from maintplan_cli.dsl.parse import make_lexer, parse_program

    folder, text = job
    src, toks = make_lexer(text), []
    while (t := src.nextToken()).type != -1:
        if t.channel == 0:
            toks.append(t.text)
    out = []
    for k, tok in enumerate(toks):
        sep = seps[k % len(seps)]
        if comments and data.random() < 0.05:
            sep = data.choice([" /* note */ ", " // note\n", "\n// note\n"])
        out.append(tok + sep)
    mutant = "".join(out)
    r = check_program(mutant, base_dir=folder)
    assert r.ok, render_issues(r.issues, mutant, "m.mpl")
    if not comments:  # same tree: the canonical text is the original's without its comments
        bare = parse_program("".join(t + " " for t in toks)).program
        assert format_program(r.program) == format_program(bare)
