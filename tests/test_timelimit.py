"""--time-limit: one rule (maintplan_cli.timelimit) for every command and request that takes it."""

from __future__ import annotations

import math

import pytest
from typer.testing import CliRunner

from maintplan_cli.cli.main import app
from maintplan_cli.errors import UsageError
from maintplan_cli.timelimit import check_time_limit, deadline, resolve

BAD = ["0", "-1", "nan", "inf", "-inf", "abc", "", "1s"]


@pytest.mark.parametrize("value", [0, -1, 0.0, float("nan"), float("inf"), True, [1], *BAD])
def test_bad_limits_are_usage_errors(value):
    with pytest.raises(UsageError, match="--time-limit"):
        check_time_limit(value)


@pytest.mark.parametrize(("value", "seconds"), [("0.01", 0.01), (2, 2.0), (" 1e-3 ", 1e-3), ("none", None),
                                                (None, None), ("Off", None)])
def test_good_limits(value, seconds):
    assert check_time_limit(value) == seconds


def test_no_limit_wins_and_deadlines():
    assert resolve("abc", True) is None  # --no-time-limit: the text is not read
    assert resolve("2", False) == 2.0
    assert deadline(None) == 0.0
    assert math.isclose(deadline(2.0, now=10.0), 12.0)


@pytest.mark.parametrize("value", BAD)
@pytest.mark.parametrize("command", [
    ["sequence", "--tsplib", "../shared/data/tsplib/sop/ESC07.sop"],
    ["pathplan", "../shared/data/scenes/bin_1cm.json"],
    ["pathplan-set", "tests/pathplan/data"],
])
def test_every_command_refuses_them_in_one_line_with_exit_2(tmp_path, command, value):
    out = tmp_path / "o.json"
    r = CliRunner().invoke(app, [*command, "-o", str(out), "--time-limit", value])
    assert r.exit_code == 2, r.output
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and "--time-limit" in lines[0] and "Traceback" not in r.output
    assert not out.exists()


def test_the_run_config_refuses_them_too(tmp_path):
    from maintplan_cli.runner import make_request
    from maintplan_cli.sequence.run import SequenceRequest

    with pytest.raises(UsageError, match="--time-limit"):
        make_request(SequenceRequest, {"output": tmp_path / "s.json", "tsplib": tmp_path / "x.sop",
                                       "time_limit": 0}, where="run.yaml: data.stages.sequence.options")
    req = make_request(SequenceRequest, {"output": tmp_path / "s.json", "tsplib": tmp_path / "x.sop",
                                         "time_limit": None})
    assert req.time_limit is None  # a config's "time-limit: none" (null): no limit
