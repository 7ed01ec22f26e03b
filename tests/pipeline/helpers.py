"""Job functions for the pool tests (importable by spawned workers)."""

from __future__ import annotations

import os
import time


def job(task: dict) -> dict:
    """Behaves as the task says: return, sleep past the timeout, raise, or kill its own process."""
    what = task["what"]
    if what == "sleep":
        time.sleep(30)
    elif what == "raise":
        raise ValueError("bad data in " + task["name"])
    elif what == "die":
        os._exit(7)
    return {"name": task["name"], "pid": os.getpid()}
