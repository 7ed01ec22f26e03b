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
