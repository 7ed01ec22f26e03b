"""pathplan: collision-free motions in the voxel map with the ASD stepsizes (paper §III.D.2-3).

API used by other stages (fuse, compile-dsl dry runs, run):

- ``robots.load_robot(spec) -> Robot``: ``sphere:R`` | ``ur5`` | ``panda`` | DH ``.yaml`` | ``.urdf``;
  ``robot.fk(q (k, dof)) -> (k, 4, 4)`` TCP poses, ``robot.ik(T (4, 4), q0) -> (dof,)``
  (InputError when unreachable), ``robot.attach(length=..., part_radius=...)`` for the tool.
- ``world.load_map(path)`` / ``world.build_map(occupied, origin, resolution)`` -> PlanningMap
  (distance field + ASD stepsize grid).
- ``collision.CollisionChecker(pmap, robot).check(qs) -> (n,) bool`` (True = free),
  ``.check_motion(qs)`` for a polyline, ``.clearance(qs)``.
- ``planner.plan_path(pmap, robot, start, goal, PlanOptions(...), rng) -> PlanResult``
  (raises NoSolution with the closest distance reached).
"""
