"""A regular-expression token source equivalent to the generated ANTLR lexer, 10x faster.

ANTLR's Python lexer simulates its ATN per character (about 50 µs per token here) and
takes over half of the parse time. The lexical grammar of ManipulationProgram is
regular and free of lexer modes, so one compiled Python regex produces the very same
tokens: same types (read from the generated lexer), texts, channels, lines and
columns, with ANTLR's rules for longest match and keyword priority. The generated
lexer stays the reference: ``tests/dsl/test_fastlex.py`` compares both token streams
on valid programs, fuzzed mutants and random garbage. ``parse_program(...,
lexer="antlr")`` uses the generated one.
"""

from __future__ import annotations

import re

from antlr4 import Token
from antlr4.CommonTokenFactory import CommonTokenFactory
from antlr4.Token import CommonToken

from maintplan_cli.dsl.generated.ManipulationProgramLexer import ManipulationProgramLexer as L

#: literal token text -> type, from the generated lexer (keywords and punctuation)
LITERALS = {name[1:-1]: t for t, name in enumerate(L.literalNames) if name.startswith("'")}
KEYWORDS = {text: t for text, t in LITERALS.items() if text[0].isalpha()}

# Alternatives in an order where no earlier one can steal a longer match from a later
# one (their first characters decide, except '-' for NUMBER and ARROW, which cannot
# both match), so the first match is ANTLR's longest match.
_MASTER = re.compile(
    r"""(?P<WS>[ \t\r\n\f]+)
      |(?P<LINE_COMMENT>//[^\r\n]*)
      |(?P<BLOCK_COMMENT>/\*.*?\*/)
      |(?P<STRING>"(?:[^"\\\r\n]|\\["\\nt])*")
      |(?P<NUMBER>-?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)
      |(?P<ID>[A-Za-z_][A-Za-z0-9_]*(?:[.-][A-Za-z0-9_]+)*)
      |(?P<OP>->|>=|<=|[><=;:,(){}\[\]])
      |(?P<ERRCHAR>.)""",
    re.VERBOSE | re.DOTALL,
)
_TYPES = {"LINE_COMMENT": L.LINE_COMMENT, "BLOCK_COMMENT": L.BLOCK_COMMENT, "STRING": L.STRING,
          "NUMBER": L.NUMBER, "ERRCHAR": L.ERRCHAR}


class FastTokenSource:
    """A TokenSource for ``CommonTokenStream``: tokens on demand, EOF at the end."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.pos = 0
        self.line = 1
        self.column = 0
        self._factory = CommonTokenFactory.DEFAULT
        self._source = (self, None)

    def getSourceName(self) -> str:  # noqa: N802 - ANTLR API
        return "<string>"

    def getInputStream(self):  # noqa: N802 - ANTLR API
        return None

    def _advance(self, s: str) -> None:
        nl = s.count("\n")
        if nl:
            self.line += nl
            self.column = len(s) - s.rfind("\n") - 1
        else:
            self.column += len(s)

    def nextToken(self):  # noqa: N802 - ANTLR API
        text, match = self.text, _MASTER.match
        while True:
            if self.pos >= len(text):
                t = CommonToken(self._source, Token.EOF, Token.DEFAULT_CHANNEL, self.pos, self.pos - 1)
                t.line, t.column, t.text = self.line, self.column, "<EOF>"
                return t
            m = match(text, self.pos)
            kind, s = m.lastgroup, m.group()
            if kind == "WS":
                self.pos = m.end()
                self._advance(s)
                continue
            if kind == "ID":
                ttype = KEYWORDS.get(s, L.ID)
            elif kind == "OP":
                ttype = LITERALS[s]
            else:
                ttype = _TYPES[kind]
            channel = Token.HIDDEN_CHANNEL if kind in ("LINE_COMMENT", "BLOCK_COMMENT") else Token.DEFAULT_CHANNEL
            t = CommonToken(self._source, ttype, channel, self.pos, m.end() - 1)
            t.line, t.column, t.text = self.line, self.column, s
            self.pos = m.end()
            self._advance(s)
            return t


def tokenize(text: str) -> list:
    """All tokens of ``text`` at once (EOF last), indexed as ``CommonTokenStream`` would.

    Filling the stream up front skips the runtime's per-token fetch machinery; used
    for inputs of ordinary size (garbage stays lazy, see ``parse.EAGER_CHARS``).
    """
    src = FastTokenSource(text)
    out = []
    line, col = 1, 0
    source = src._source
    hidden, default, ident = Token.HIDDEN_CHANNEL, Token.DEFAULT_CHANNEL, L.ID
    for m in _MASTER.finditer(text):
        kind, s = m.lastgroup, m.group()
        if kind != "WS":
            if kind == "ID":
                ttype = KEYWORDS.get(s, ident)
            elif kind == "OP":
                ttype = LITERALS[s]
            else:
                ttype = _TYPES[kind]
            t = CommonToken(source, ttype, hidden if kind.endswith("COMMENT") else default, m.start(), m.end() - 1)
            t.line, t.column, t.text, t.tokenIndex = line, col, s, len(out)
            out.append(t)
        nl = s.count("\n") if kind in ("WS", "BLOCK_COMMENT", "ERRCHAR") else 0
        if nl:
            line += nl
            col = len(s) - s.rfind("\n") - 1
        else:
            col += len(s)
    t = CommonToken(source, Token.EOF, default, len(text), len(text) - 1)
    t.line, t.column, t.text, t.tokenIndex = line, col, "<EOF>", len(out)
    out.append(t)
    return out
