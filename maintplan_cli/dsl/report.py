"""Issues as a compiler reports them: ``file:line:col: error: message``, the line, a caret."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from maintplan_cli.dsl.parse import Issue

def render_issues(issues: list[Issue], text: str, source: str) -> str:
    """``file:line:col: error: message``, the source line and a caret under the place.

    Columns are 1-based code points; tabs in the source line are kept in the caret
    line so that the caret stays under the place in a terminal. Lines longer than 200
    characters (garbage) are shown as a window around the column.
    """
    lines = text.split("\n")  # as ANTLR counts lines: only "\n" ends one
    out = []
    for i in issues:
        out.append(f"{source}:{i.line}:{i.col}: error: {i.message}")
        if 1 <= i.line <= len(lines):
            src = lines[i.line - 1].replace("\r", " ")
            if len(src) > 200:  # keep garbage lines readable: a window around the column
                lo = max(0, i.col - 80)
                src, col = src[lo:lo + 160], i.col - lo
            else:
                col = i.col
            pad = "".join(c if c == "\t" else " " for c in src[: col - 1])
            out.append(f"    {src}")
            out.append(f"    {pad}{'^' * max(1, min(i.length, len(src) - col + 1))}")
    return "\n".join(out)
