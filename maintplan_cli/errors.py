"""The exceptions a user can act on.

Every ``MaintplanError`` is caught at the CLI edge (``cli.common.user_errors``) and
printed as one line on stderr, with its ``exit_code``. Anything else is a bug and
keeps its traceback.
"""

from __future__ import annotations


class MaintplanError(Exception):
    """Something the user can fix. ``str(e)`` is one line that says the fix."""

    exit_code = 1


class InputError(MaintplanError):
    """A bad input file, field or value (exit 1)."""


class ArtifactError(InputError):
    """An artifact that does not parse, validate or match its recorded inputs (exit 1)."""


class UsageError(MaintplanError):
    """Options that do not fit together (exit 2, like typer's own usage errors)."""

    exit_code = 2


class NoSolution(MaintplanError):
    """The inputs are fine but the stage found no solution; the message says why (exit 3)."""

    exit_code = 3


def did_you_mean(word: str, known) -> str:
    """`` (did you mean 'valve'?)`` for the known name closest to ``word`` (case-insensitive), or ''."""
    import difflib

    def norm(x: str) -> str:
        return str(x).lower().replace("-", "_")

    names = sorted(str(k) for k in known)
    lower = {norm(n): n for n in names}
    w = norm(word)
    if w in lower:
        return f" (did you mean {lower[w]!r}?)"
    close = difflib.get_close_matches(w, list(lower), n=1, cutoff=0.6)
    if not close:  # a command's name for its config key (simulate-detections -> simulate)
        close = sorted((k for k in lower if len(k) >= 3 and (w.startswith(k) or k.startswith(w))), key=len)[-1:]
    return f" (did you mean {lower[close[0]]!r}?)" if close else ""
