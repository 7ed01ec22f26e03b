"""The local pool records timeouts, exceptions and dead workers as failures and goes on."""

from __future__ import annotations

from maintplan_cli.pipeline.pool import run_pool


def test_pool_survives_timeouts_crashes_and_exceptions():
    tasks = [{"name": f"j{i}", "what": w} for i, w in enumerate(["ok", "sleep", "ok", "raise", "die", "ok"])]
    seen: dict[str, tuple] = {}

    def on_result(task, result, failure):
        seen[task["name"]] = (result, failure)

    run_pool(tasks, "tests.pipeline.helpers:job", workers=2, timeout=3.0, on_result=on_result)
    assert sorted(seen) == [t["name"] for t in tasks]
    for name in ("j0", "j2", "j5"):
        assert seen[name][0]["name"] == name and seen[name][1] is None
    assert seen["j1"] == (None, "timeout after 3 s")
    assert seen["j3"][0] is None and seen["j3"][1].startswith("raised ValueError: bad data in j3")
    assert seen["j4"] == (None, "worker died (exit 7)")


class FakeClient:
    def __init__(self, versions):
        self.versions = versions

    def run(self, fn):
        return dict(self.versions)

    def scheduler_info(self):
        return {"workers": {w: {"nthreads": 2} for w in self.versions}}


def test_dask_workers_with_another_version_are_refused():
    import pytest

    from maintplan_cli import __version__
    from maintplan_cli.errors import InputError
    from maintplan_cli.pipeline.dask_engine import check_versions

    assert check_versions(FakeClient({"tcp://a:1": __version__, "tcp://b:1": __version__})) == 4
    with pytest.raises(InputError, match=r"tcp://b:1 has 0\.0\.1; this is .*install the same version"):
        check_versions(FakeClient({"tcp://a:1": __version__, "tcp://b:1": "0.0.1"}))
    with pytest.raises(InputError, match="no workers"):
        check_versions(FakeClient({}))


def test_pool_takes_a_lazy_feed_and_reraises_its_error():
    """Tasks from a generator run as they come; an error in the generator stops the pool and is raised."""
    import pytest

    def feed(n, fail_at=None):
        for i in range(n):
            if i == fail_at:
                raise RuntimeError("bad folder")
            yield {"name": f"j{i}", "what": "ok"}

    seen: list[str] = []
    run_pool(feed(5), "tests.pipeline.helpers:job", workers=2, timeout=None,
             on_result=lambda t, r, f: seen.append(r["name"]))
    assert sorted(seen) == [f"j{i}" for i in range(5)]
    seen.clear()
    with pytest.raises(RuntimeError, match="bad folder"):
        run_pool(feed(5, fail_at=3), "tests.pipeline.helpers:job", workers=2, timeout=None,
                 on_result=lambda t, r, f: seen.append(r["name"]))
    assert sorted(seen) == ["j0", "j1", "j2"]
