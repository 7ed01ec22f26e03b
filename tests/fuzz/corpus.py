"""The valid inputs the fuzz cases mutate: a small job run through the real chain.

The screwed block (4 parts, 5 primitives) in a small cell with a sphere robot, so that
every stage runs in well under a second warm: relgraph, mp-plan, simulated detections,
fuse, sequence, voxelize, asd, pathplan, compile-dsl, plus a run config, a batch
dataset and two TSPLIB instances. Built once per test process.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from typer.testing import CliRunner

SAMPLES = Path(__file__).resolve().parents[2] / "sample_assemblies"

SCENE = """\
kind: maintplan.scene
schema_version: 1
data:
  name: fuzz_cell
  robot: sphere:0.01
  base:
    position: [0.0, 0.0, 0.0]
    quaternion: [0.0, 0.0, 0.0, 1.0]
  workspace:
    min: [0.1, -0.2, -0.02]
    max: [0.5, 0.2, 0.3]
  resolution: 0.02
  static:
  - name: table
    box: [0.4, 0.4, 0.02]
    pose:
      position: [0.3, 0.0, -0.01]
      quaternion: [0.0, 0.0, 0.0, 1.0]
  assembly:
    model: assembly.yaml
    pose:
      position: [0.3, 0.0, 0.0]
      quaternion: [0.0, 0.0, 0.0, 1.0]
  cameras:
  - name: cam
    pose:
      position: [0.3, 0.0, 0.4]
      quaternion: [1.0, 0.0, 0.0, 0.0]
    fov_deg: 60.0
    width: 64
    height: 48
    max_range: 2.0
"""

RUNCONFIG = """\
kind: maintplan.runconfig
schema_version: 1
data:
  name: fuzz run
  assembly: assembly.yaml
  target: block
  scene: scene.yaml
  seed: 0
  stages:
    relgraph:
      options: {samples: 300}
    mp-plan: {}
    simulate:
      options: {frames: 2}
    fuse: {}
    sequence: {}
    voxelize:
      enabled: false
    asd:
      enabled: false
    pathplan:
      enabled: false
    compile-dsl:
      enabled: false
  report: {html: false, glb: false}
"""

# a 5-node SOP (node 1 start, node 5 end; -1: the column's node comes first) and a 4-node ATSP
SOP = """\
NAME: fuzz5
TYPE: SOP
COMMENT: hand-made
DIMENSION: 5
EDGE_WEIGHT_TYPE: EXPLICIT
EDGE_WEIGHT_FORMAT: FULL_MATRIX
EDGE_WEIGHT_SECTION
5
0 3 4 2 9
-1 0 6 3 5
-1 2 0 -1 7
-1 4 1 0 3
-1 -1 -1 -1 0
EOF
"""

ATSP = """\
NAME: fuzz4
TYPE: ATSP
COMMENT: hand-made
DIMENSION: 4
EDGE_WEIGHT_TYPE: EXPLICIT
EDGE_WEIGHT_FORMAT: FULL_MATRIX
EDGE_WEIGHT_SECTION
9999 3 5 8
4 9999 2 7
6 3 9999 1
2 8 4 9999
EOF
"""

CHAIN = [
    ["relgraph", "@assembly.yaml", "-o", "@relgraph.json", "-n", "300"],
    ["mp-plan", "@relgraph.json", "--target", "block", "-o", "@mpset.json"],
    ["simulate-detections", "@mpset.json", "--scene", "@scene.yaml", "--frames", "3", "-o", "@detections.json"],
    ["fuse", "@mpset.json", "@detections.json", "--scene", "@scene.yaml", "-o", "@beliefs.json"],
    ["sequence", "@mpset.json", "--beliefs", "@beliefs.json", "--scene", "@scene.yaml", "-o", "@sequence.json"],
    ["voxelize", "--scene", "@scene.yaml", "-o", "@voxelmap.json"],
    ["asd", "@voxelmap.json", "-o", "@asdmap.json"],
    ["pathplan", "@asdmap.json", "--sequence", "@sequence.json", "--scene", "@scene.yaml", "--planner", "greedy",
     "-o", "@paths.json"],
    ["compile-dsl", "@sequence.json", "--paths", "@paths.json", "--scene", "@scene.yaml", "-o", "@program.mpl"],
]


def _abs(arg: str, folder: Path) -> str:
    head, _, tail = arg.partition("@")
    return head + str(folder / tail) if tail else arg


def build(folder: Path) -> Path:
    """Write the base job into ``folder`` (created); returns it."""
    from maintplan_cli.cli.main import app

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    for f in (SAMPLES / "screwed_block").iterdir():
        if f.suffix in (".yaml", ".stl"):
            shutil.copy(f, folder / f.name)
    (folder / "scene.yaml").write_text(SCENE)
    (folder / "run.yaml").write_text(RUNCONFIG)
    (folder / "fuzz5.sop").write_text(SOP)
    (folder / "fuzz4.atsp").write_text(ATSP)
    runner = CliRunner()
    for argv in CHAIN:
        res = runner.invoke(app, [_abs(a, folder) for a in argv] + ["-q"])
        if res.exit_code != 0:
            raise RuntimeError(f"fuzz corpus: {argv[0]} failed (exit {res.exit_code}): {res.stderr} {res.exception}")
    # a batch dataset: two assemblies, one folder each
    data = folder / "dataset"
    for name in ("block", "screwed_block"):
        shutil.copytree(SAMPLES / name, data / name, ignore=shutil.ignore_patterns("*.md"))
    return folder
