"""pathplan: collision-free motions in the voxel map with the ASD stepsizes (paper §III.D.2-3).

Robot models, kinematics and the validity kernels live in :mod:`maintplan_cli.robots`.
API used by other stages (run, dsl, fuse):

- ``world.load_map(path)`` / ``world.build_map(occupied, origin, resolution)`` -> PlanningMap
  (distance field + ASD stepsize grid).
- ``planner.plan_path(pmap, robot, start, goal, PlanOptions(...), rng) -> PlanResult``
  (raises NoSolution with the closest distance reached); ``planner.plan_line`` for a
  primitive's straight motion.
- ``run.run_pathplan(PathplanRequest(...))``: the stage between artifacts.
"""
