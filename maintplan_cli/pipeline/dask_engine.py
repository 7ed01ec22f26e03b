"""The same batch jobs on a Dask distributed cluster (optional extra: ``pip install "dask[distributed]"``).

``--scheduler ADDRESS`` connects to a running scheduler; ``--scheduler local`` starts
a LocalCluster on loopback (127.0.0.1, no dashboard) with one single-threaded worker
process per ``--workers``. Before any job is sent, every worker reports its maintplan
version and the batch refuses to start when one differs (rows from two versions
could not be compared). Jobs are submitted in a sliding window of as many jobs as the
cluster has threads, so a job's ``--job-timeout`` counts from about when it starts; a
job past its timeout is recorded as failed and cancelled (Dask cannot stop a running
thread; it finishes in the background). A job whose worker dies is retried by Dask
and recorded as failed when the worker dies again.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from maintplan_cli import __version__
from maintplan_cli.errors import InputError


def _client(address: str, workers: int):
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise InputError(
            '--scheduler needs Dask distributed: pip install "dask[distributed]" (or maintplan[dask])'
        ) from None
    if address == "local":
        from maintplan_cli.pipeline.pool import single_threaded_children

        single_threaded_children()
        cluster = LocalCluster(n_workers=max(1, workers), threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None, silence_logs=50)
        return Client(cluster), cluster
    try:
        return Client(address, timeout=15), None
    except OSError as exc:
        raise InputError(f"--scheduler {address}: cannot connect ({exc}); is the scheduler running?") from None


def check_versions(client: Any) -> int:
    """Refuse workers with another maintplan version; returns the number of worker threads."""
    from maintplan_cli.pipeline.batch import worker_version

    try:
        versions = client.run(worker_version)
    except Exception as exc:  # a worker without maintplan cannot even unpickle the function
        raise InputError(f"--scheduler: a worker could not run maintplan ({type(exc).__name__}: {exc})") from None
    if not versions:
        raise InputError("--scheduler: the cluster has no workers")
    bad = {w: v for w, v in versions.items() if v != __version__}
    if bad:
        first = ", ".join(f"{w} has {v}" for w, v in sorted(bad.items())[:3])
        raise InputError(f"--scheduler: workers run another maintplan version ({first}; this is {__version__}); "
                         "install the same version on every worker")
    info = client.scheduler_info().get("workers", {})
    return max(1, sum(int(w.get("nthreads", 1)) for w in info.values()))


def run_dask(
    tasks: list[dict[str, Any]],
    address: str,
    *,
    workers: int,
    timeout: float | None,
    on_result: Callable[[dict[str, Any], dict[str, Any] | None, str | None], None],
) -> None:
    """Run every task on the cluster; ``on_result`` as in :func:`maintplan_cli.pipeline.pool.run_pool`."""
    from distributed import wait

    from maintplan_cli.pipeline.batch import run_task

    client, cluster = _client(address, workers)
    try:
        window = check_versions(client)
        pending = list(reversed(tasks))
        running: dict[Any, tuple[dict[str, Any], float]] = {}
        while pending or running:
            while pending and len(running) < window:
                task = pending.pop()
                fut = client.submit(run_task, task, key=f"maintplan-{task['name']}-{task['key'][:12]}", pure=False)
                running[fut] = (task, time.monotonic())
            wait_for = None
            if timeout is not None:
                wait_for = max(0.01, min(t0 + timeout for _, t0 in running.values()) - time.monotonic())
            try:
                done, _ = wait(list(running), timeout=wait_for, return_when="FIRST_COMPLETED")
            except TimeoutError:  # distributed raises when nothing finished within the timeout
                done = set()
            now = time.monotonic()
            for fut in list(running):
                task, t0 = running[fut]
                if fut in done or fut.done():
                    del running[fut]
                    if fut.status == "finished":
                        on_result(task, fut.result(), None)
                    else:
                        exc = fut.exception()
                        on_result(task, None, f"raised {type(exc).__name__}: {exc}".splitlines()[0])
                elif timeout is not None and now - t0 >= timeout:
                    del running[fut]
                    fut.cancel()
                    on_result(task, None, f"timeout after {timeout:g} s")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
