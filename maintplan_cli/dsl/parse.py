"""Parse program text with the ANTLR-generated parser into :mod:`maintplan_cli.dsl.ast`.

Two-stage parsing, as ANTLR recommends for speed: first SLL prediction with a
bail-out error strategy (fast, no recovery), and only when that fails a second pass
in full LL mode with the default recovering strategy and a collecting error listener,
which gathers every syntax error as a :class:`Issue` (nothing is printed by ANTLR).
The number of collected errors is capped, so a megabyte of garbage is rejected after
the first :data:`MAX_ERRORS` problems in bounded time.
"""

from __future__ import annotations

from dataclasses import dataclass

from antlr4 import CommonTokenStream, InputStream, Token
from antlr4.atn.PredictionMode import PredictionMode
from antlr4.error.ErrorListener import ErrorListener
from antlr4.error.Errors import ParseCancellationException
from antlr4.error.ErrorStrategy import BailErrorStrategy, DefaultErrorStrategy

from maintplan_cli.dsl.build import build_program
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


class _TooMany(Exception):
    pass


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


def _parser(text: str):
    lexer = ManipulationProgramLexer(InputStream(text))
    lexer.removeErrorListeners()
    stream = CommonTokenStream(lexer)
    parser = ManipulationProgramParser(stream)
    parser.removeErrorListeners()
    return parser, stream


def parse_program(text: str, *, build: bool = True) -> ParseResult:
    """Parse ``text``; returns the AST (or None) and the syntax issues, sorted by position.

    Parameters
    ----------
    text : str
        The whole program.
    build : bool
        Build the AST (False only checks the syntax, for benchmarks).
    """
    parser, stream = _parser(text)
    parser._interp.predictionMode = PredictionMode.SLL
    parser._errHandler = BailErrorStrategy()
    mode = "SLL"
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
        parser._errHandler = DefaultErrorStrategy()
        listener = CollectingErrorListener()
        parser.addErrorListener(listener)
        try:
            tree = parser.program()
        except _TooMany:
            tree = None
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


def _too_deep(parser) -> Issue:
    tok = parser.getCurrentToken()
    line, col = (tok.line, tok.column + 1) if tok is not None else (1, 1)
    return Issue(line, col, "blocks are nested too deeply (flatten the if/retry blocks)")
