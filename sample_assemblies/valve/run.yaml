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
    pathplan: {}
