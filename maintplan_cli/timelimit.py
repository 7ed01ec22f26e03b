"""``--time-limit``: one rule for every planner and solver, the CLI, requests and the run config.

A time limit is a positive, finite number of seconds (0.01 s and up make sense: the clock of
every search is read often enough for that). ``None`` is "no limit", which a user asks for
explicitly (``--no-time-limit``, or ``time-limit: none`` in a run config), never by passing
0, a negative number, ``nan`` or ``inf``: those are usage errors (exit 2, one line).
"""

from __future__ import annotations

import math
import time

from maintplan_cli.errors import UsageError

NO_LIMIT_WORDS = ("none", "no", "off")  # what a run config may write for "no limit"


def check_time_limit(value, option: str = "--time-limit") -> float | None:
    """``value`` (a number, or text from a command line or a config) as seconds, or None.

    ``None`` passes as "no limit"; so do the words of :data:`NO_LIMIT_WORDS` (text only).
    Anything else must be a finite number > 0, else :class:`UsageError` naming ``option``.
    """
    if value is None:
        return None
    if isinstance(value, str):
        text = value.strip()
        if text.lower() in NO_LIMIT_WORDS:
            return None
        try:
            seconds = float(text)
        except ValueError:
            raise UsageError(f"{option} {value!r}: expected a number of seconds > 0 "
                             f"(or --no-time-limit)") from None
    elif isinstance(value, bool) or not isinstance(value, (int, float)):
        raise UsageError(f"{option} {value!r}: expected a number of seconds > 0 (or --no-time-limit)")
    else:
        seconds = float(value)
    if not math.isfinite(seconds) or seconds <= 0:
        raise UsageError(f"{option} {seconds:g}: must be a finite number of seconds > 0 "
                         f"(for no limit use --no-time-limit)")
    return seconds


def resolve(value, no_limit: bool, option: str = "--time-limit") -> float | None:
    """The pair ``--time-limit T`` / ``--no-time-limit``: the seconds, or None for no limit."""
    return None if no_limit else check_time_limit(value, option)


def field_type():
    """The type of a request's ``time_limit`` field: seconds or None, checked by
    :func:`check_time_limit` before pydantic sees it (so bad values are usage errors, exit 2,
    and text from a command line or a config is accepted). Use with ``no_time_limit: bool``."""
    from typing import Annotated, Optional

    from pydantic import BeforeValidator

    return Annotated[Optional[float], BeforeValidator(check_time_limit)]


def deadline(limit: float | None, now: float | None = None) -> float:
    """The ``time.perf_counter()`` value at which a search of ``limit`` seconds stops; 0.0 for
    none (the kernels' convention: a deadline <= 0 is never reached)."""
    if limit is None:
        return 0.0
    return (time.perf_counter() if now is None else now) + limit


def describe(limit: float | None) -> str:
    """``limit`` as a params/log value: the seconds, or "none"."""
    return "none" if limit is None else f"{limit:g}"
