kind: maintplan.runconfig
schema_version: 1
data:
  name: r
  assembly: assembly.yaml
  target: block
  seed: -5
  stages:
    relgraph:
      options: {samples: 300}
