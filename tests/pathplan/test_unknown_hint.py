"""An 'in collision' query end says when unknown voxels (counted as occupied) are the cause."""

from __future__ import annotations

import pytest

from maintplan_cli.errors import InputError
from maintplan_cli.mapping.grid import VoxelGrid
from maintplan_cli.pathplan.planner import resolve_state
from maintplan_cli.pathplan.world import load_map
from maintplan_cli.robots.load import load_robot


@pytest.fixture
def half_known_map(tmp_path):
    g = VoxelGrid.empty([0, 0, 0], [0.4, 0.2, 0.2], 0.02)
    g.set_free(~g.known)
    g.known[10:, :, :] = False  # x >= 0.2 m never seen
    g.log_odds[10:] = 0
    g.set_occupied(_box(g, 2, 4))  # a known obstacle at x 0.04..0.08
    p = tmp_path / "map.json"
    from maintplan_cli.artifacts.io import write_artifact

    write_artifact(p, g.to_artifact())
    return p


def _box(g, a, b):
    import numpy as np

    m = np.zeros(g.shape, bool)
    m[a:b, 3:7, 3:7] = True
    return m


def test_hint_names_unknown_voxels_only_when_they_are_the_cause(half_known_map):
    robot = load_robot("sphere:0.01")
    pm = load_map(half_known_map)
    with pytest.raises(InputError, match=r"not collision-free.*voxels in the way are unknown \(50% of the map is\).*"
                                         r"--unknown free"):
        resolve_state(robot, pm, [0.3, 0.1, 0.1], "start")
    with pytest.raises(InputError, match="not collision-free") as e:  # a known obstacle: no hint
        resolve_state(robot, pm, [0.05, 0.1, 0.1], "start")
    assert "unknown" not in str(e.value)
    free = load_map(half_known_map, unknown="free")
    assert free.unknown is None
    resolve_state(robot, free, [0.3, 0.1, 0.1], "start")  # free when unknown counts as free
