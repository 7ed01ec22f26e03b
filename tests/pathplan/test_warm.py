"""The warm-up plans with the run's robot and planner on a small empty map, so the kernels
it compiles are the ones pathplan then loads from numba's cache."""

from __future__ import annotations

import pytest

from maintplan_cli.pathplan import kernels_lattice, kernels_rrt
from maintplan_cli.pathplan.warm import main, warm


@pytest.mark.parametrize(("robot", "planner", "kernel"), [("sphere:0.03", "astar", kernels_lattice.lattice_search),
                                                        ("ur5", "birrt", kernels_rrt.birrt_chunk)])
def test_warm_up_plans_and_loads_the_planner_kernel(robot, planner, kernel):
    assert warm(robot, planner, "cartesian")
    assert len(kernel.signatures) >= 1


def test_warm_up_failure_is_an_exit_code_not_a_traceback(capsys):
    assert main(["--robot", "no_such_robot.yaml"]) == 1
    assert "warm-up incomplete" in capsys.readouterr().out
