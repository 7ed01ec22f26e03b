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
