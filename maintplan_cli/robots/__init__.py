"""robots: robot models, kinematics, collision bodies and exact validity against voxel maps.

Used by pathplan (planning), fuse (reachability) and dsl (dry runs); it imports no other
stage. Modules and their public API:

- :mod:`.robot`: ``Robot`` (a point sphere or a serial chain in the form
  ``T_i = A_i J(q_i) B_i``, with collision spheres per link, ``link_names``, ``mount_links``),
  ``point_robot(r)``,
  ``rot_x``, ``rot_z``, ``trans``, ``frame_with_x``. ``robot.fk(Q (k, dof)) -> (k, 4, 4)``
  TCP poses, ``robot.frames(Q)`` every frame, ``robot.ik(T (4, 4), q0) -> (dof,)`` (raises
  InputError when unreachable), ``robot.attach(length=..., part_radius=...)`` a tool / a
  held part at the flange, ``robot.home()``, ``robot.lever_arms()``.
- :mod:`.load`: ``load_robot(spec, base=None)``: ``sphere:R`` | ``ur5`` | ``panda`` | a DH
  ``.yaml`` | a ``.urdf``.
- :mod:`.dh`: DH tables (standard / modified), ``chain_from_dh``, ``builtin(name)``,
  ``load_dh_yaml(path)``, ``robot_from_reference(meta)`` (the shared UR5 problem's model).
- :mod:`.urdf`: ``load_urdf(path, tip=None)`` (yourdfpy, the ``urdf`` extra).
- :mod:`.pack`: ``robot_model(robot, mode, ...) -> RobotModel`` and ``env_tuple(pmap,
  clearance=0) -> EnvGrid``, the named records the compiled kernels read (fields documented
  there); modes ``POINT``, ``JOINT``, ``CARTESIAN``.
- :mod:`.collision`: ``CollisionChecker(pmap, robot, clearance=0.0)``: ``.check(Q) -> (n,)
  bool`` (True = free by the exact rule: every body sphere's distance to every occupied voxel's
  box exceeds its radius + clearance; the mount links ignore the surface the base stands on),
  ``.check_motion(Q)`` (a polyline, checked continuously), ``.clearance(Q)`` /
  ``.body_clearance(q)`` (exact distances, m), ``.explain(q)`` (which link touches what,
  where, how deep); ``check_clearance(m)`` validates a --clearance value.
- :mod:`.obstacles`: ``Obstacles.from_scene(static)`` exact obstacles (boxes, cylinders, spheres
  with poses; meshes as triangles under a bounding-volume hierarchy), ``ObstacleChecker(robot,
  obstacles, pmap=None)`` with the same ``check`` / ``check_motion`` / ``clearance`` (the voxel map
  one more, optional, obstacle source); :mod:`.kernels_primitives` its kernels.
- :mod:`.spheres`: ``sphere_model(robot, urdf, srdf)``: a URDF's sphere collision elements (a
  spherized URDF, as VAMP ships for the Panda) as the robot's bodies, fixed links included.
- :mod:`.kernels_robot`, :mod:`.kernels_ik`: the numba kernels (FK, exact validity,
  continuous motion checks, IK and the planners' state realisation).

The map argument ``pmap`` is a :class:`maintplan_cli.pathplan.world.PlanningMap` (occupancy,
distance field, local stepsize), or any object with those fields.
"""
