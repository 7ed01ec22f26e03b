# The valve demo (`make demo`): the paper's valve example, target valve, in its cell with a UR5.
# `maintplan run sample_assemblies/valve/run.yaml -o demo_out` runs every stage; paths are
# relative to this file. Each stage's options are its command's long options.
kind: maintplan.runconfig
schema_version: 1
data:
  name: valve demo
  assembly: assembly.yaml
  target: valve
  scene: scene.yaml
  robot: ur5
  seed: 0
  stages:
    relgraph:
      options: {samples: 10000}
    simulate:
      options: {frames: 10}
    sequence:
      options: {solver: auto}
    # pathplan stops at the first approach pose (it lies on the part it grasps, inside the voxel
    # map's occupied voxels); until it plans from contact poses the program keeps its motions
    # symbolic and the report shows them. Set enabled: true (or delete these lines) to try it.
    pathplan:
      enabled: false
