"""Parse program text with the ANTLR-generated parser into :mod:`maintplan_cli.dsl.ast`.

Two-stage parsing, as ANTLR recommends for speed: first SLL prediction with a
bail-out error strategy (fast, no recovery), and only when that fails a second pass
in full LL mode with the default recovering strategy and a collecting error listener,
which gathers every syntax error as a :class:`Issue` (nothing is printed by ANTLR).
The number of collected errors is capped, so a megabyte of garbage is rejected after
the first :data:`MAX_ERRORS` problems in bounded time.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from antlr4 import CommonTokenStream, InputStream, Token
from antlr4.atn.PredictionMode import PredictionMode
from antlr4.error.ErrorListener import ErrorListener
from antlr4.error.Errors import ParseCancellationException
from antlr4.error.ErrorStrategy import BailErrorStrategy, DefaultErrorStrategy

from maintplan_cli.dsl.build import build_program
from maintplan_cli.dsl.fastlex import FastTokenSource, tokenize
from maintplan_cli.dsl.generated.ManipulationProgramLexer import ManipulationProgramLexer
from maintplan_cli.dsl.generated.ManipulationProgramParser import ManipulationProgramParser

#: stop collecting after this many syntax errors: one mistake usually cascades, and a
#: cap bounds the time spent on garbage input.
MAX_ERRORS = 20

_P = ManipulationProgramParser
_FRIENDLY = {"ID": "a name", "NUMBER": "a number", "STRING": "a string", "ERRCHAR": "a character"}


@dataclass(frozen=True)
class Issue:
    """One problem at a 1-based ``line``/``col`` of the program text."""

    line: int
    col: int
    message: str
    length: int = 1


#: recovery may skip at most this many tokens in total: beyond it the input is not a
#: program with mistakes but something else, and lexing it all would cost ~20 s per MB
MAX_SKIPPED_TOKENS = 2000


class _TooMany(Exception):
    pass


class _BoundedRecovery(DefaultErrorStrategy):
    """ANTLR's recovery, but giving up after :data:`MAX_SKIPPED_TOKENS` skipped tokens."""

    def __init__(self) -> None:
        super().__init__()
        self.skipped = 0
        self.gave_up_at = None

    def consumeUntil(self, recognizer, set_):  # noqa: N802 - ANTLR API
        ttype = recognizer.getTokenStream().LA(1)
        while ttype != Token.EOF and ttype not in set_:
            self.skipped += 1
            if self.skipped > MAX_SKIPPED_TOKENS:
                self.gave_up_at = recognizer.getCurrentToken()
                raise _TooMany()
            recognizer.consume()
            ttype = recognizer.getTokenStream().LA(1)


def token_name(ttype: int) -> str:
    """How a token type reads in a message: ``';'``, ``'twist'``, ``a name``, ``end of file``."""
    if ttype == Token.EOF:
        return "end of file"
    lit = _P.literalNames[ttype] if ttype < len(_P.literalNames) else "<INVALID>"
    if lit != "<INVALID>":
        return lit
    sym = _P.symbolicNames[ttype] if ttype < len(_P.symbolicNames) else "?"
    return _FRIENDLY.get(sym, sym)


def describe_token(tok) -> str:
    if tok is None or tok.type == Token.EOF:
        return "end of file"
    text = tok.text if len(tok.text) <= 30 else tok.text[:27] + "..."
    if tok.type == _P.ERRCHAR:
        return f"character {text!r}"
    return repr(text).replace("\\\\", "\\")


def _expected_names(recognizer) -> list[str]:
    try:
        types = sorted(t for t in recognizer.getExpectedTokens() if t > 0 or t == Token.EOF)
    except Exception:  # the ATN cannot always say (e.g. during recovery)
        return []
    return [token_name(t) for t in types]


def _expected(recognizer) -> str:
    names = _expected_names(recognizer)
    if not names:
        return ""
    if len(names) > 8:
        return f" (expecting one of {', '.join(names[:8])}, ... {len(names) - 8} more)"
    if len(names) == 1:
        return f" (expecting {names[0]})"
    return f" (expecting one of {', '.join(names)})"


class CollectingErrorListener(ErrorListener):
    """Collects syntax errors as :class:`Issue` instead of printing them."""

    def __init__(self, cap: int = MAX_ERRORS) -> None:
        self.issues: list[Issue] = []
        self.cap = cap

    def syntaxError(self, recognizer, offendingSymbol, line, column, msg, e):  # noqa: N802 - ANTLR API
        tok = offendingSymbol
        if msg.startswith("missing "):
            names = _expected_names(recognizer)
            what = " or ".join(names[:4]) if names else msg[len("missing "):].split(" at ", 1)[0]
            text = f"missing {what} before {describe_token(tok)}"
        elif msg.startswith("extraneous input"):
            text = f"unexpected {describe_token(tok)}{_expected(recognizer)}"
        else:
            text = f"unexpected {describe_token(tok)}{_expected(recognizer)}"
        length = max(1, len(tok.text)) if tok is not None and tok.type != Token.EOF and tok.text else 1
        self.issues.append(Issue(line, column + 1, text, min(length, 40)))
        if len(self.issues) >= self.cap:
            raise _TooMany()


@dataclass
class ParseResult:
    program: object | None  # ast.Program when there are no syntax errors
    issues: list[Issue]
    mode: str  # "SLL" or "LL" (which pass produced the tree)


def make_lexer(text: str, lexer: str = "fast"):
    """The token source: the regex one (default) or ANTLR's generated lexer (``"antlr"``)."""
    if lexer == "fast":
        return FastTokenSource(text)
    lex = ManipulationProgramLexer(InputStream(text))
    lex.removeErrorListeners()
    return lex


#: inputs up to this size are tokenized in one pass before parsing; larger ones lazily,
#: so that bounded error recovery also bounds the lexing of garbage
EAGER_CHARS = 200_000


def _parser(text: str, lexer: str = "fast"):
    stream = CommonTokenStream(make_lexer(text, lexer))
    if lexer == "fast" and len(text) <= EAGER_CHARS:
        stream.tokens = tokenize(text)
        stream.fetchedEOF = True
    parser = ManipulationProgramParser(stream)
    parser.removeErrorListeners()
    return parser, stream


# the lexer's view of where a block comment can start: outside complete strings and line comments
_SCAN = re.compile(r'//[^\n]*|"(?:[^"\\\r\n]|\\["\\nt])*"|/\*')


def unterminated_comment(text: str) -> int | None:
    """Offset of a ``/*`` that no ``*/`` closes, or None.

    ANTLR's lexer would retry such a comment to the end of the file at every ``/*``
    (quadratic on garbage); finding it first in linear time bounds the work.
    """
    pos = 0
    while True:
        m = _SCAN.search(text, pos)
        if m is None:
            return None
        if m.group() == "/*":
            end = text.find("*/", m.end())
            if end < 0:
                return m.start()
            pos = end + 2
        else:
            pos = m.end()


def _offset_loc(text: str, offset: int) -> tuple[int, int]:
    line = text.count("\n", 0, offset) + 1
    return line, offset - (text.rfind("\n", 0, offset) + 1) + 1


def parse_program(text: str, *, build: bool = True, lexer: str = "fast", sll: bool = True) -> ParseResult:
    """Parse ``text``; an unclosed ``/*`` is reported and only the text before it parsed.

    Parameters
    ----------
    text : str
        The whole program.
    build : bool
        Build the AST (False only checks the syntax, for benchmarks).
    lexer : str
        ``"fast"`` (regex token source) or ``"antlr"`` (the generated lexer); same tokens.
    sll : bool
        Try SLL prediction with bail-out first (False: LL with recovery only, for benchmarks).
    """
    cut = unterminated_comment(text)
    if cut is None:
        return _parse(text, build, lexer, sll)
    line, col = _offset_loc(text, cut)
    first = Issue(line, col, "unterminated /* comment (close it with */)", 2)
    before = _parse(text[:cut], False, lexer, sll)
    issues = [i for i in before.issues if (i.line, i.col) < (line, col)][: MAX_ERRORS - 1]
    return ParseResult(None, issues + [first], "LL")


def _parse(text: str, build: bool, lexer: str, sll: bool) -> ParseResult:
    parser, stream = _parser(text, lexer)
    tree = None
    mode = "SLL"
    if sll:
        parser._interp.predictionMode = PredictionMode.SLL
        parser._errHandler = BailErrorStrategy()
        try:
            tree = parser.program()
        except ParseCancellationException:
            tree = None
        except RecursionError:
            return ParseResult(None, [_too_deep(parser)], mode)
    if tree is None:
        mode = "LL"
        stream.seek(0)
        parser.reset()
        parser._interp.predictionMode = PredictionMode.LL
        parser._errHandler = strategy = _BoundedRecovery()
        listener = CollectingErrorListener()
        parser.addErrorListener(listener)
        try:
            tree = parser.program()
        except _TooMany:
            tree = None
            tok = strategy.gave_up_at
            if tok is not None and len(listener.issues) < listener.cap:
                listener.issues.append(Issue(tok.line, tok.column + 1, f"stopped after {MAX_SKIPPED_TOKENS} tokens "
                                             "that do not form statements (is this a program file?)"))
        except RecursionError:
            listener.issues.append(_too_deep(parser))
            tree = None
        issues = sorted(set(listener.issues), key=lambda i: (i.line, i.col, i.message))
        if issues or tree is None:
            return ParseResult(None, issues or [_too_deep(parser)], mode)
    if not build:
        return ParseResult(None, [], mode)
    try:
        program = build_program(tree, stream)
    except RecursionError:
        return ParseResult(None, [_too_deep(parser)], mode)
    return ParseResult(program, [], mode)


_WARM = """program w; assembly "a"; robot "r"; target t; units m;
tool g "d"; pose a = [0, 0, 0] quat [0, 0, 0, 1] in assembly; path p = "q";
if belief(t) >= 0.5 { move to a via p; retry 2 { twist c with g from a to a along [0, 0, 1] torque 1 rotate 1
: rot(c) -> fits(c); } pull c carrying d with g from a to a force 1 : fits(c) -> free(c); }
else if belief(t) < 0.1 { put c with g from a to a : free(c) -> fits(c); } else { abort "x"; }
"""


def warm_up() -> None:
    """Parse a program with every construct once: fills ANTLR's shared prediction DFA cache.

    ANTLR builds its DFA lazily, so the first parse of a process pays for it; a
    long-running user (an editor, a robot controller node) calls this at start-up.
    """
    parse_program(_WARM)


def _too_deep(parser) -> Issue:
    tok = parser.getCurrentToken()
    line, col = (tok.line, tok.column + 1) if tok is not None else (1, 1)
    return Issue(line, col, "blocks are nested too deeply (flatten the if/retry blocks)")
