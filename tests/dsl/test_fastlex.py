"""The regex token source gives exactly the generated ANTLR lexer's tokens."""

from __future__ import annotations

import random

from hypothesis import given, settings
from hypothesis import strategies as st

from maintplan_cli.dsl.parse import make_lexer
from tests.dsl.test_parse import SAMPLE

PIECES = ["program", "twist", "twists", "pull", "in", "->", "-", ">=", ">", "<=", "<", "=", ";", ":", ",", "(", ")",
          "{", "}", "[", "]", "1", "-1.5", ".5", "1.", "1e5", "1e", "-.", "2E-3", "a", "gr.2f", "x-1", "a-", "a.",
          "sd.M4", '"s"', '"a\\"b"', '"\\q"', '"open', "//c", "/*c*/", "/*/ */", "/", "*", " ", "\t", "\n", "\r\n",
          "\f", "\v", "é", "#", "_"]


def _tokens(text: str, lexer: str):
    src = make_lexer(text, lexer)
    out = []
    while True:
        t = src.nextToken()
        out.append((t.type, t.text, t.line, t.column, t.channel, t.start, t.stop))
        if t.type == -1:
            return out


def _eager(text: str):
    from maintplan_cli.dsl.fastlex import tokenize

    toks = tokenize(text)
    assert [t.tokenIndex for t in toks] == list(range(len(toks)))
    return [(t.type, t.text, t.line, t.column, t.channel, t.start, t.stop) for t in toks]


def test_sample_program_tokens_match():
    assert _tokens(SAMPLE, "fast") == _tokens(SAMPLE, "antlr") == _eager(SAMPLE)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.sampled_from(PIECES), max_size=40))
def test_token_streams_match_on_fragments(pieces):
    text = "".join(pieces)
    assert _tokens(text, "fast") == _tokens(text, "antlr") == _eager(text)


def test_token_streams_match_on_garbage():
    rng = random.Random(1)
    alphabet = "{}[]();:,.=<>-+\"\\/*#%abzAZ09_eE. \t\r\n\x0béλ"
    for _ in range(30):
        text = "".join(rng.choice(alphabet) for _ in range(300))
        text = text.replace("/*", "/ *")  # unclosed comments are cut before lexing (parse.unterminated_comment)
        assert _tokens(text, "fast") == _tokens(text, "antlr") == _eager(text)
