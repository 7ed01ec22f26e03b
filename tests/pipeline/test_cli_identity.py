"""The run config and the command line give byte-identical artifacts for the same options, stage by stage.

A small cell (the block assembly, a sphere robot, a coarse map, one camera) runs through
the chain as ``maintplan run`` does (fuse beside it, not feeding sequence): each stage's request comes from the config (the
chain's files, the seed, non-default options) and goes to the stage's runner. Then the
stage's command is run with the equivalent command line (``--print-commands``' line)
into a file beside it; the two files must be equal apart from ``timing``.
"""

from __future__ import annotations

import shutil

import pytest
import yaml
from typer.testing import CliRunner

from maintplan_cli.cli.main import app
from maintplan_cli.pipeline.config import prepare
from maintplan_cli.pipeline.run import command_line, execute
from maintplan_cli.pipeline.stages import CHAIN, stage_request
from tests.conftest import SAMPLES
from tests.pipeline.artifact_diff import without_timing

OPTIONS = {
    "relgraph": {"samples": 600},
    "mp-plan": {"fcl": False},
    "simulate": {"frames": 4, "p_hit": 0.8, "table": True},
    "fuse": {"p_trust": 0.85, "latch": False, "allow_excluded": True},
    "sequence": {"solver": "dp", "speed": 0.3},
    "voxelize": {"occupancy_threshold": 0.55, "cad_free": False},
    "asd": {"max_depth": 2, "unknown": "free"},
    "pathplan": {"planner": "astar", "smooth": False, "unknown": "free", "time_limit": 20},
    "compile-dsl": {"guard": 0.8, "retry": 1},
}

SCENE = {
    "kind": "maintplan.scene", "schema_version": 1,
    "data": {
        "name": "block_cell", "robot": "sphere:0.01",
        "base": {"position": [0, 0, 0], "quaternion": [0, 0, 0, 1]},
        "workspace": {"min": [-0.2, -0.2, -0.02], "max": [0.2, 0.2, 0.3]}, "resolution": 0.02,
        "static": [{"name": "table", "box": [0.4, 0.4, 0.02],
                    "pose": {"position": [0, 0, -0.01], "quaternion": [0, 0, 0, 1]}}],
        "assembly": {"model": "assembly.yaml", "pose": {"position": [0, 0, 0], "quaternion": [0, 0, 0, 1]}},
        "home": [0.15, 0.0, 0.1],
        "cameras": [{"name": "cam", "pose": {"position": [0.3, 0.0, 0.02], "quaternion": [0.0, -0.7071068, 0.0, 0.7071068]},
                     "fov_deg": 60.0, "width": 64, "height": 48, "max_range": 2.0}],
    },
}


@pytest.fixture(scope="module")
def chain(tmp_path_factory):
    """The run folder after every stage ran from the config; (context, folder)."""
    root = tmp_path_factory.mktemp("identity")
    asm = root / "block"
    shutil.copytree(SAMPLES / "block", asm)
    (asm / "scene.yaml").write_text(yaml.safe_dump(SCENE, sort_keys=False))
    cfg = root / "run.yaml"
    cfg.write_text(yaml.safe_dump({
        "kind": "maintplan.runconfig", "schema_version": 1,
        "data": {"assembly": "block/assembly.yaml", "target": "block", "scene": "block/scene.yaml", "seed": 3,
                 "stages": {k: {"options": v, "enabled": k != "fuse"} for k, v in OPTIONS.items()}},
    }, sort_keys=False))
    out = root / "out"
    ctx = prepare(cfg, out)
    # fuse runs on its own: in this small cell it excludes the one primitive (the gripper's envelope meets
    # the guide), which would leave sequence and pathplan nothing to do
    assert ctx.enabled == {s.name for s in CHAIN} - {"fuse"}, ctx.enabled
    for st in CHAIN:
        done = execute(st.name, stage_request(ctx, st.name))
        assert done.code == 0, f"{st.name}: {done.message}\n{done.log}"
    return ctx, out


@pytest.mark.parametrize("name", [s.name for s in CHAIN])
def test_cli_writes_what_the_run_config_wrote(chain, name):
    ctx, out = chain
    request = stage_request(ctx, name)
    ran = request.output
    beside = ran.with_name(ran.stem + ".cli" + ran.suffix)
    argv = command_line(name, request)
    argv[argv.index("--output") + 1] = str(beside)
    for key, value in OPTIONS[name].items():  # the options reach the command line, not just the defaults
        flag = type(request).flag(key)
        assert flag in argv or (value is False and any(a.startswith("--") and a in argv for a in argv)), (flag, argv)
    res = CliRunner().invoke(app, argv)
    assert res.exit_code == 0, res.output
    if ran.suffix == ".json":
        assert without_timing(beside.read_text()) == without_timing(ran.read_text())
    else:
        assert beside.read_bytes() == ran.read_bytes()
