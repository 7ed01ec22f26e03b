"""Problem sets: MoveIt scenes and requests planned in one call, each with its own scene."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.errors import InputError


def test_seven_joint_goal_in_collision_is_a_clean_error():
    """A joint-vector goal of a 7-joint arm in collision: an InputError naming the goal (it raised
    UnboundLocalError: the other-IK-branch retry read the TCP pose a joint vector does not have)."""
    from maintplan_cli.pathplan.planner import resolve_state
    from maintplan_cli.pathplan.world import build_map
    from maintplan_cli.robots.load import load_robot

    occ = np.zeros((100, 100, 60), bool)
    occ[:, :, :15] = True  # a floor 30 cm thick: the folded-down arm is inside it
    pm = build_map(occ, [-1.0, -1.0, -0.1], 0.02, s_max=0.16, rho_limit=0.02, max_depth=3)
    robot = load_robot("panda")
    q = np.array([0.0, 1.5, 0.0, -0.2, 0.0, 1.5, 0.0])  # reaching down into the floor
    with pytest.raises(InputError, match="--goal .* is in collision"):
        resolve_state(robot, pm, q, "goal", q_hint=robot.home(), branches=True)
