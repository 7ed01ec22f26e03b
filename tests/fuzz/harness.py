"""Run one fuzz case in-process and judge it.

A case is a command line plus the mutant files it reads, and an oracle derived from
the mutation: ``reject`` (the input is invalid by construction: exit 0 is a finding)
or ``any`` (the mutation may or may not keep the input valid: any exit in {0, 1, 2, 3}
is fine as long as the run is clean). Every case must also

* finish without a traceback and within the time limit (an interval timer raises
  inside Python code; a watchdog thread ends the process if compiled code ignores it),
* on failure, leave the working folder exactly as it was (no new, changed or removed
  file, temporary files included) and print exactly one line on stderr, no warnings,
  that names one of the case's files or options,
* on success, change nothing but its declared outputs.
"""

from __future__ import annotations

import os
import shutil
import signal
import stat
import sys
import threading
import time
import traceback
import warnings
from dataclasses import dataclass, field
from pathlib import Path

from typer.testing import CliRunner

VALID_CODES = {0, 1, 2, 3}
KINDS = ("traceback", "hang", "bad_exit", "changed", "accepted", "stderr")


@dataclass
class Case:
    stage: str
    label: str                      # the mutation, e.g. "json:nonfinite" (the table groups by stage only)
    argv: list[str]                 # after ``maintplan``; paths relative to the work folder are made absolute
    files: dict[str, bytes] = field(default_factory=dict)   # mutants written into the work folder first
    expect: str = "any"             # "reject" | "any"
    names: tuple[str, ...] = ()     # an error line must contain one of these (file names, options)
    outputs: tuple[str, ...] = ()   # what a successful run may create or replace
    timeout: float = 20.0
    links: dict[str, str] = field(default_factory=dict)   # hard links made first: name -> existing file


@dataclass
class Outcome:
    case: Case
    code: int | None
    stderr: str
    seconds: float
    problems: dict[str, str]        # kind -> detail


class _Hang(BaseException):
    """Raised by the interval timer: not an Exception, so no handler in the stage swallows it."""


def _snapshot(folder: Path) -> dict[str, tuple[int, int, int]]:
    snap = {}
    for root, dirs, files in os.walk(folder):
        for name in files + dirs:
            p = os.path.join(root, name)
            try:
                st = os.lstat(p)
            except OSError:
                continue
            # a folder's mtime moves when a file in it is made and removed again: not a change
            is_dir = stat.S_ISDIR(st.st_mode)
            snap[os.path.relpath(p, folder)] = (-1 if is_dir else st.st_size, 0 if is_dir else st.st_mtime_ns, st.st_ino)
    return snap


def _diff(before: dict, after: dict) -> list[str]:
    out = []
    for k in sorted(set(before) | set(after)):
        if k not in after:
            out.append(f"removed {k}")
        elif k not in before:
            out.append(f"created {k}")
        elif before[k] != after[k]:
            out.append(f"changed {k}")
    return out


_app = None


def _get_app():
    global _app
    if _app is None:
        from maintplan_cli.cli.main import app

        _app = app
    return _app


def run_case(case: Case, work: Path) -> Outcome:
    """Write the mutants, run the command, judge it, clean up the mutants and outputs."""
    work = Path(work)
    for name, payload in case.files.items():
        (work / name).parent.mkdir(parents=True, exist_ok=True)
        (work / name).write_bytes(payload)
    for name, target in case.links.items():
        os.link(work / target, work / name)
    argv = [_absolute(a, work) for a in case.argv]
    before = _snapshot(work)
    runner = CliRunner()
    problems: dict[str, str] = {}
    hard = case.timeout * 3 + 10

    def _watchdog():  # compiled loops do not see the timer; do not hang the whole suite
        sys.__stderr__.write(f"\nfuzz: HANG (hard) {case.stage} {case.label} {argv}\n")
        sys.__stderr__.flush()
        os._exit(70)

    dog = threading.Timer(hard, _watchdog)
    dog.daemon = True
    old = signal.signal(signal.SIGALRM, _raise_hang)
    t0 = time.perf_counter()
    code = None
    stderr = ""
    caught: list[warnings.WarningMessage] = []
    try:
        dog.start()
        signal.setitimer(signal.ITIMER_REAL, case.timeout)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            result = runner.invoke(_get_app(), argv, catch_exceptions=True)
        signal.setitimer(signal.ITIMER_REAL, 0)
        code = result.exit_code
        stderr = result.stderr
        exc = result.exception
        if exc is not None and not isinstance(exc, SystemExit):
            tb = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__)[-3:])
            problems["traceback"] = f"{type(exc).__name__}: {exc}"[:300] + " | " + tb.replace("\n", " ")[-400:]
    except _Hang:
        problems["hang"] = f"still running after {case.timeout} s"
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
        dog.cancel()
    seconds = time.perf_counter() - t0
    after = _snapshot(work)
    if "traceback" not in problems and "hang" not in problems:
        if code not in VALID_CODES:
            problems["bad_exit"] = f"exit {code}"
        if code == 0:
            if case.expect == "reject":
                problems["accepted"] = "exit 0 on an invalid input"
            changes = [d for d in _diff(before, after) if d.split(" ", 1)[1] not in case.outputs]
            if changes:
                problems["changed"] = "; ".join(changes[:4])
        else:
            changes = _diff(before, after)
            if changes:
                problems["changed"] = "; ".join(changes[:4])
            lines = [ln for ln in stderr.splitlines() if ln.strip()]
            lines += [f"{w.category.__name__}: {w.message}" for w in caught
                      if issubclass(w.category, (RuntimeWarning, UserWarning))]
            if len(lines) != 1:
                problems["stderr"] = f"{len(lines)} lines: " + " | ".join(lines[:4])[:400]
            elif case.names and not any(n in lines[0] for n in case.names):
                problems["stderr"] = f"names none of {list(case.names)[:4]}: {lines[0][:300]}"
    # clean up: mutants and whatever the run wrote, so the next case starts from the base
    for k in _diff(before, after):
        verb, rel = k.split(" ", 1)
        if verb == "created":
            p = work / rel
            if p.is_dir():
                shutil.rmtree(p, ignore_errors=True)
            else:
                p.unlink(missing_ok=True)
    for name in list(case.files) + list(case.links):
        (work / name).unlink(missing_ok=True)
    return Outcome(case, code, stderr, seconds, problems)


def _raise_hang(signum, frame):
    raise _Hang()


def _absolute(arg: str, work: Path) -> str:
    """``@name`` in an argument is a file of the work folder (``--opt=@name`` too)."""
    if "@" not in arg:
        return arg
    head, _, tail = arg.partition("@")
    return head + str(work / tail)


def tally(outcomes: list[Outcome]) -> dict[str, int]:
    counts = {k: 0 for k in KINDS}
    for o in outcomes:
        for k in o.problems:
            counts[k] += 1
    counts["cases"] = len(outcomes)
    return counts


def describe(o: Outcome) -> str:
    c = o.case
    return f"[{c.stage}] {c.label} argv={c.argv} exit={o.code} {o.problems}"
