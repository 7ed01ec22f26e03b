"""ANTLR parse tree -> :mod:`maintplan_cli.dsl.ast`, with the comments attached.

Comments live on ANTLR's hidden channel. Each one is attached to an *anchor*: a
header item, a declaration, a simple statement, the head of an ``if``/``retry``/``else``
(up to its ``{``), a closing ``}`` or the end of the file. A comment on the same line
as the end of an anchor trails it; any other comment leads the next anchor (a comment
written inside a statement moves in front of it). So ``--reformat`` keeps every comment.
"""

from __future__ import annotations

from bisect import bisect_left

from antlr4 import Token
from antlr4.tree.Tree import TerminalNode

from maintplan_cli.dsl import ast
from maintplan_cli.dsl.generated.ManipulationProgramParser import ManipulationProgramParser as P

_ESCAPES = {'"': '"', "\\": "\\", "n": "\n", "t": "\t"}


def _loc(tok) -> ast.Loc:
    return ast.Loc(tok.line, tok.column + 1)


def unquote(text: str) -> str:
    """The value of a STRING token (quotes removed, ``\\" \\\\ \\n \\t`` decoded)."""
    body = text[1:-1]
    if "\\" not in body:
        return body
    out, i = [], 0
    while i < len(body):
        c = body[i]
        if c == "\\" and i + 1 < len(body):
            out.append(_ESCAPES.get(body[i + 1], body[i + 1]))
            i += 2
        else:
            out.append(c)
            i += 1
    return "".join(out)


class _Builder:
    def __init__(self, stream) -> None:
        self.stream = stream
        self.anchors: list[tuple[int, int, int, list[str], list[str]]] = []  # first, last, last line, lead, trail

    # ------------------------------------------------------------------ helpers
    def anchor(self, first_tok, last_tok, lead: list[str], trail: list[str]) -> None:
        self.anchors.append((first_tok.tokenIndex, last_tok.tokenIndex, last_tok.line, lead, trail))

    def name(self, ctx) -> ast.Name:
        tok = ctx.start
        text = unquote(tok.text) if tok.type == P.STRING else tok.text
        return ast.Name(text, _loc(tok))

    def vector(self, ctx) -> ast.Vector:
        return ast.Vector([float(t.getText()) for t in ctx.NUMBER()], _loc(ctx.start))

    # ------------------------------------------------------------------ program
    def program(self, ctx) -> ast.Program:
        header = self.header(ctx.header())
        decls = [self.declaration(d) for d in ctx.declaration()]
        body = [self.statement(s) for s in ctx.statement()]
        prog = ast.Program(loc=header.loc, header=header, declarations=decls, body=body)
        eof = ctx.EOF().symbol
        self.anchor(eof, eof, prog.end_comments, prog.end_comments)
        self.attach_comments()
        return prog

    def header(self, ctx) -> ast.Header:
        h = ast.Header(loc=_loc(ctx.start), name=self.name(ctx.name()))
        self.anchor(ctx.start, ctx.SEMI().symbol, h.comments, h.trailing)
        for item in ctx.headerItem():
            if isinstance(item, P.FileItemContext):
                key, values = item.key.text, [ast.Name(unquote(item.STRING().getText()), _loc(item.STRING().symbol))]
            elif isinstance(item, P.RobotItemContext):
                key, values = "robot", [ast.Name(unquote(item.STRING().getText()), _loc(item.STRING().symbol))]
            elif isinstance(item, P.TargetItemContext):
                key, values = "target", [self.name(item.name())]
            else:
                key, values = "units", [self.name(n) for n in item.name()]
            hi = ast.HeaderItem(loc=_loc(item.start), key=key, values=values)
            self.anchor(item.start, item.stop, hi.comments, hi.trailing)
            h.items.append(hi)
        return h

    def declaration(self, ctx):
        if isinstance(ctx, P.ToolDeclContext):
            s = ctx.STRING()
            node = ast.ToolDecl(loc=_loc(ctx.start), name=self.name(ctx.name()),
                                description=unquote(s.getText()) if s is not None else None)
        elif isinstance(ctx, P.PoseDeclContext):
            vecs = ctx.vector()
            frame = ctx.frame()
            node = ast.PoseDecl(loc=_loc(ctx.start), name=self.name(ctx.name()), position=self.vector(vecs[0]),
                                quaternion=self.vector(vecs[1]) if len(vecs) > 1 else None,
                                frame=ast.Name(frame.getText(), _loc(frame.start)) if frame is not None else None)
        else:
            node = ast.PathDecl(loc=_loc(ctx.start), name=self.name(ctx.name()),
                                ref=ast.Name(unquote(ctx.STRING().getText()), _loc(ctx.STRING().symbol)))
        self.anchor(ctx.start, ctx.stop, node.comments, node.trailing)
        return node

    # ------------------------------------------------------------------ statements
    def statement(self, ctx):
        inner = ctx.getChild(0)
        if isinstance(inner, P.PrimitiveContext):
            return self.primitive(inner)
        if isinstance(inner, P.GuardContext):
            return self.guard(inner)
        if isinstance(inner, P.RetryContext):
            return self.retry(inner)
        node = ast.Abort(loc=_loc(inner.start), message=unquote(inner.STRING().getText()))
        self.anchor(inner.start, inner.stop, node.comments, node.trailing)
        return node

    def primitive(self, ctx) -> ast.Primitive:
        node = ast.Primitive(loc=_loc(ctx.start), op=ctx.op.text)
        after_with = False
        for child in ctx.getChildren():
            if isinstance(child, TerminalNode):
                after_with = after_with or child.symbol.type == P.WITH
            elif isinstance(child, P.NameContext):
                if after_with:
                    node.tool = self.name(child)
                else:
                    node.component = self.name(child)
            elif isinstance(child, P.CarryingContext):
                node.members = [self.name(n) for n in child.name()]
            elif isinstance(child, P.MotionContext):
                self.motion(child, node)
            elif isinstance(child, P.ScalarParamContext):
                key = child.kind.text
                node.params.setdefault(key, _loc(child.start))
                setattr(node, key, float(child.NUMBER().getText()))
            elif isinstance(child, P.AlongParamContext):
                node.params.setdefault("along", _loc(child.start))
                node.along = self.vector(child.vector())
            elif isinstance(child, P.TransitionContext):
                a, b = child.sdofTerm()
                node.transition = ast.Transition(self.name(a.name(0)), self.name(a.name(1)),
                                                 self.name(b.name(0)), self.name(b.name(1)))
        self.anchor(ctx.start, ctx.stop, node.comments, node.trailing)
        return node

    def motion(self, ctx, node: ast.Primitive) -> None:
        key = None
        for child in ctx.getChildren():
            if isinstance(child, TerminalNode):
                key = {P.FROM: "from_", P.TO: "to", P.VIA: "via"}[child.symbol.type]
            else:
                setattr(node, key, self.name(child))

    def block(self, ctx, end_lead: list[str], end_trail: list[str]) -> list:
        body = [self.statement(s) for s in ctx.statement()]
        rb = ctx.RBRACE().symbol
        self.anchor(rb, rb, end_lead, end_trail)
        return body

    def guard(self, ctx) -> ast.Guard:
        num = ctx.NUMBER()
        node = ast.Guard(loc=_loc(ctx.start), component=self.name(ctx.name()), comparator=ctx.cmp.text,
                         threshold=float(num.getText()), threshold_loc=_loc(num.symbol))
        blocks = ctx.block()
        self.anchor(ctx.start, blocks[0].start, node.comments, node.trailing)
        node.then = self.block(blocks[0], node.then_end_comments, node.then_end_trailing)
        else_tok = ctx.ELSE()
        if else_tok is not None:
            if len(blocks) > 1:
                self.anchor(else_tok.symbol, blocks[1].start, node.else_comments, node.else_trailing)
                node.orelse = self.block(blocks[1], node.else_end_comments, node.else_end_trailing)
            else:
                self.anchor(else_tok.symbol, else_tok.symbol, node.else_comments, node.else_trailing)
                node.orelse = [self.guard(ctx.guard())]
                node.else_if = True
        return node

    def retry(self, ctx) -> ast.Retry:
        num = ctx.NUMBER()
        text = num.getText()
        count = int(float(text)) if float(text).is_integer() else -1
        node = ast.Retry(loc=_loc(ctx.start), count=count, count_loc=_loc(num.symbol))
        blk = ctx.block()
        self.anchor(ctx.start, blk.start, node.comments, node.trailing)
        node.body = self.block(blk, node.end_comments, node.end_trailing)
        return node

    # ------------------------------------------------------------------ comments
    def attach_comments(self) -> None:
        tokens = self.stream.tokens
        comments = [t for t in tokens if t.channel == Token.HIDDEN_CHANNEL]
        if not comments:
            return
        anchors = sorted(self.anchors, key=lambda a: a[0])
        lasts = [a[1] for a in anchors]
        for c in comments:
            k = bisect_left(lasts, c.tokenIndex)  # first anchor ending after the comment
            text = c.text.rstrip()
            if k > 0:
                prev = anchors[k - 1]
                inside_next = k < len(anchors) and anchors[k][0] < c.tokenIndex
                if not inside_next and prev[2] == c.line:
                    prev[4].append(text)
                    continue
            if k >= len(anchors):
                anchors[-1][3].append(text)
            else:
                anchors[k][3].append(text)


def build_program(tree, stream) -> ast.Program:
    """The AST of a parse tree without syntax errors; ``stream`` holds its tokens."""
    return _Builder(stream).program(tree)
