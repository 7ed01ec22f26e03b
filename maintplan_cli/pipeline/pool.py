"""A local process pool that survives its jobs: per-job timeouts, crashed workers replaced.

``concurrent.futures`` cannot kill one hung job, and a worker that dies (segfault,
``os._exit``, out of memory) breaks the whole executor. Here every worker is a
``multiprocessing`` process with its own pipe; the parent waits on the pipes and the
process sentinels together, kills a worker whose job exceeds the timeout, records the
job as failed and starts a fresh worker. Workers come from a ``forkserver`` that has
imported numpy and the runners of the default stages once (``PRELOAD``): a fresh or replacement worker starts in
milliseconds, and nothing is forked from the parent, which runs threads (rich's
progress refresh).
"""

from __future__ import annotations

import importlib
import multiprocessing as mp
import os
import time
from collections.abc import Callable, Iterable
from multiprocessing.connection import wait
from typing import Any

PRELOAD = ["numpy", "maintplan_cli.pipeline.batch", "maintplan_cli.relgraph.run", "maintplan_cli.mp_plan.run"]


# One thread per worker process: the batch is parallel across processes, and BLAS/OpenMP/numba
# thread pools in every worker would each size themselves to the machine and fight for its cores.
SINGLE_THREAD = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")


def single_threaded_children() -> None:
    """Make worker processes started from now on single-threaded (unless the user set these)."""
    for var in SINGLE_THREAD:
        os.environ.setdefault(var, "1")


def _context() -> Any:
    try:
        ctx = mp.get_context("forkserver")
        ctx.set_forkserver_preload(PRELOAD)
        return ctx
    except ValueError:  # no forkserver on this platform
        return mp.get_context("spawn")


def prestart() -> None:
    """Start the forkserver now, so its imports (~0.5 s) overlap the caller's own set-up.

    ``ensure_running`` returns as soon as the server process is launched; the first
    worker's start then waits only for what is left of the preload. Measured on the
    1,000-assembly batch: the parent's serial part 2.1 -> 1.5 s.
    """
    single_threaded_children()
    ctx = _context()
    if ctx.get_start_method() == "forkserver":
        from multiprocessing import forkserver

        forkserver.ensure_running()


def _worker(conn: Any, fn_path: str) -> None:
    module, _, name = fn_path.partition(":")
    fn = getattr(importlib.import_module(module), name)
    while True:
        try:
            task = conn.recv()
        except (EOFError, OSError):
            return
        if task is None:
            return
        try:
            conn.send(("ok", fn(task)))
        except BaseException as exc:  # noqa: BLE001 - the job failed; the worker lives on
            import traceback

            conn.send(("error", f"{type(exc).__name__}: {exc}".splitlines()[0], traceback.format_exc()))


class _Slot:
    def __init__(self, ctx: Any, fn_path: str) -> None:
        self.conn, child = ctx.Pipe()
        self.proc = ctx.Process(target=_worker, args=(child, fn_path), daemon=True)
        self.proc.start()
        child.close()
        self.task: dict[str, Any] | None = None
        self.started = 0.0

    def kill(self) -> None:
        if self.proc.is_alive():
            self.proc.kill()
        self.proc.join(1.0)
        self.conn.close()


class _Feed:
    """The tasks, pulled from their iterable by a thread: reading a dataset overlaps the first jobs.

    A list is taken at once. Any other iterable (a generator that scans the dataset) runs in
    a background thread; each task it yields wakes the pool through a pipe, which
    ``connection.wait`` watches beside the workers. An exception in the iterable is kept
    and re-raised in the caller once the workers are stopped.
    """

    def __init__(self, tasks: Iterable[dict[str, Any]]) -> None:
        import collections
        import threading

        self.queue: collections.deque = collections.deque()
        self.error: BaseException | None = None
        if isinstance(tasks, (list, tuple)):
            self.queue.extend(tasks)
            self.done, self.wake_r, self.wake_w = True, None, None
            return
        self.done = False
        self.wake_r, self.wake_w = os.pipe()
        self.thread = threading.Thread(target=self._pull, args=(iter(tasks),), daemon=True, name="maintplan-feed")
        self.thread.start()

    def _pull(self, it: Any) -> None:
        try:
            for task in it:
                self.queue.append(task)
                os.write(self.wake_w, b".")
        except BaseException as exc:  # noqa: BLE001 - handed to the caller's thread
            self.error = exc
        finally:
            self.done = True
            os.write(self.wake_w, b".")

    def drain(self) -> None:
        if self.wake_r is not None:
            os.read(self.wake_r, 65536)

    def close(self) -> None:
        if self.wake_r is not None:
            self.thread.join(None if self.done else 0.0)
            if self.thread.is_alive():  # interrupted mid-scan: the daemon thread dies with the process
                return
            os.close(self.wake_r)
            os.close(self.wake_w)
            self.wake_r = self.wake_w = None


def run_pool(
    tasks: Iterable[dict[str, Any]],
    fn_path: str,
    *,
    workers: int,
    timeout: float | None,
    on_result: Callable[[dict[str, Any], dict[str, Any] | None, str | None], None],
) -> None:
    """Run ``fn(task)`` for every task on ``workers`` processes.

    ``tasks`` may be a lazy iterable: it is consumed in a thread while the first jobs run.
    ``on_result(task, result, failure)`` is called in the parent as each job ends, with
    the function's return value, or ``result=None`` and a one-line failure reason
    ("timeout after 5 s", "worker died (exit -11)", "ValueError: ...").
    """
    single_threaded_children()
    ctx = _context()
    feed = _Feed(tasks)
    slots: list[_Slot] = []
    workers = max(1, workers)
    try:
        while True:
            while feed.queue:  # hand out what is there; start workers as tasks arrive
                idle = next((i for i, s in enumerate(slots) if s.task is None), None)
                if idle is None and len(slots) < workers:
                    slots.append(_Slot(ctx, fn_path))
                    idle = len(slots) - 1
                if idle is None:
                    break
                s = slots[idle]
                if not s.proc.is_alive():
                    s.kill()
                    slots[idle] = s = _Slot(ctx, fn_path)
                s.task, s.started = feed.queue.popleft(), time.monotonic()
                s.conn.send(s.task)
            busy = [s for s in slots if s.task is not None]
            if not busy and feed.done and not feed.queue:
                break
            wait_for = None
            if timeout is not None and busy:
                wait_for = max(0.0, min(s.started + timeout for s in busy) - time.monotonic())
            handles = [s.conn for s in busy] + [s.proc.sentinel for s in busy]
            if not feed.done:
                handles.append(feed.wake_r)
            ready = set(wait(handles, timeout=wait_for))
            if feed.wake_r is not None and feed.wake_r in ready:
                feed.drain()
            now = time.monotonic()
            for i, s in enumerate(slots):
                if s.task is None:
                    continue
                task = s.task
                if s.conn in ready:
                    try:
                        msg = s.conn.recv()
                    except (EOFError, OSError):
                        msg = None
                    if msg is not None:
                        s.task = None
                        if msg[0] == "ok":
                            on_result(task, msg[1], None)
                        else:
                            on_result(task, None, f"raised {msg[1]}")
                        continue
                if s.conn in ready or s.proc.sentinel in ready:
                    s.proc.join(1.0)
                    code = s.proc.exitcode
                    s.kill()
                    slots[i] = _Slot(ctx, fn_path)
                    on_result(task, None, f"worker died (exit {code})")
                elif timeout is not None and now - s.started >= timeout:
                    s.kill()
                    slots[i] = _Slot(ctx, fn_path)
                    on_result(task, None, f"timeout after {timeout:g} s")
    finally:
        for s in slots:
            try:
                if s.proc.is_alive() and s.task is None:
                    s.conn.send(None)
            except (OSError, BrokenPipeError):
                pass
        for s in slots:
            s.proc.join(0.5)
            s.kill()
        feed.close()
    if feed.error is not None:
        raise feed.error
