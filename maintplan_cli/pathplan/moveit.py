"""MoveIt planning scenes and motion-plan requests, read as MoveIt writes them.

A *planning scene* (``moveit_msgs/PlanningScene`` as YAML: ``world.collision_objects``, each
with an ``id``, an optional object ``pose``, ``primitives`` + ``primitive_poses`` and ``meshes`` +
``mesh_poses``) becomes a list of :class:`~maintplan_cli.artifacts.scene.SceneMesh` obstacles in
the planning frame; a *motion-plan request* (``moveit_msgs/MotionPlanRequest``: ``start_state``
and joint ``goal_constraints``) becomes a start and a goal joint vector in the robot's joint order.
MotionBenchMaker's problem files (``sceneNNNN.yaml`` + ``requestNNNN.yaml``) are of these kinds.

Poses come in either spelling ROS tools write: ``position: [x, y, z]`` / ``orientation: [x, y, z,
w]`` or ``{x: .., y: .., z: ..(, w: ..)}``. ``SolidPrimitive`` dimensions: box ``[x, y, z]``, sphere
``[radius]``, cylinder ``[height, radius]``, cone ``[height, radius]`` (read as the cylinder that
contains it). Object poses compose as MoveIt's do: ``pose · primitive_pose`` (a missing object pose is
the identity, as in messages written before MoveIt 2). The frame is the scene's planning frame,
the robot's base: ``header.frame_id`` is not resolved against a TF tree (a scene whose objects name
a frame other than the robot's root is read as if they did).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError


@dataclass
class MotionRequest:
    """The start and goal of a ``MotionPlanRequest``, by joint name (rad / m)."""

    start: dict[str, float]
    goal: dict[str, float]
    group: str = ""
    allowed_time: float | None = None
    workspace: tuple[list[float], list[float]] | None = None

    def vectors(self, joint_names: list[str], where: str = "request") -> tuple[np.ndarray, np.ndarray]:
        """(start (dof,), goal (dof,)) in ``joint_names`` order; InputError naming a missing joint."""
        out = []
        for role, d in (("start_state", self.start), ("goal_constraints", self.goal)):
            missing = [j for j in joint_names if j not in d]
            if missing:
                raise InputError(f"{where}: {role} gives no position for joint {missing[0]} "
                                 f"(the robot's joints: {', '.join(joint_names)})")
            out.append(np.array([d[j] for j in joint_names], float))
        return out[0], out[1]


@dataclass
class PlanningScene:
    name: str
    obstacles: list = field(default_factory=list)  # SceneMesh
    robot_state: dict[str, float] = field(default_factory=dict)


def _load_yaml(path: Path, what: str) -> dict:
    import yaml

    p = Path(path)
    if not p.exists():
        raise InputError(f"{p}: {what} file not found")
    try:
        doc = yaml.load(p.read_text(), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f":{mark.line + 1}" if mark is not None else ""
        raise InputError(f"{p}{line}: not valid YAML ({getattr(exc, 'problem', None) or exc})") from None
    if not isinstance(doc, dict):
        raise InputError(f"{p}: expected a MoveIt {what} (a mapping), got {type(doc).__name__}")
    return doc


def _vec(v, n: int, keys: str, where: str) -> list[float]:
    if isinstance(v, dict):
        try:
            v = [v[k] for k in keys[:n]]
        except KeyError as exc:
            raise InputError(f"{where}: needs {', '.join(keys[:n])} (missing {exc.args[0]})") from None
    try:
        out = [float(x) for x in v]
    except (TypeError, ValueError):
        raise InputError(f"{where}: expected {n} numbers, got {v!r}") from None
    if len(out) != n or not np.all(np.isfinite(out)):
        raise InputError(f"{where}: expected {n} finite numbers, got {v!r}")
    return out


def _pose_matrix(p, where: str) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    if p is None:
        return np.eye(4)
    if not isinstance(p, dict):
        raise InputError(f"{where}: a pose is a mapping with position and orientation")
    T = np.eye(4)
    T[:3, 3] = _vec(p.get("position", [0, 0, 0]), 3, "xyz", f"{where}.position")
    q = np.asarray(_vec(p.get("orientation", [0, 0, 0, 1]), 4, "xyzw", f"{where}.orientation"))
    n = float(np.linalg.norm(q))
    if abs(n - 1.0) > 1e-3:
        raise InputError(f"{where}.orientation: quaternion norm is {n:.4g}, not 1 (normalise it)")
    T[:3, :3] = Rotation.from_quat(q / n).as_matrix()
    return T


def _obstacle(name: str, shape: dict, T: np.ndarray, where: str):
    from maintplan_cli.artifacts.common import Pose
    from maintplan_cli.artifacts.scene import SceneMesh

    pose = Pose.from_matrix(T)
    kind = shape.get("type")
    if isinstance(kind, int):  # the message's constants: BOX=1, SPHERE=2, CYLINDER=3, CONE=4
        kind = {1: "box", 2: "sphere", 3: "cylinder", 4: "cone"}.get(kind, kind)
    kind = str(kind).lower()
    dims = shape.get("dimensions")
    try:
        dims = [float(x) for x in dims]
    except (TypeError, ValueError):
        raise InputError(f"{where}.dimensions: expected a list of numbers, got {dims!r}") from None
    need = {"box": 3, "sphere": 1, "cylinder": 2, "cone": 2}
    if kind not in need:
        raise InputError(f"{where}.type: {kind!r} is not a primitive read here (box, sphere, cylinder, cone)")
    if len(dims) < need[kind] or min(dims[:need[kind]]) <= 0:
        raise InputError(f"{where}.dimensions: a {kind} needs {need[kind]} positive numbers, got {dims}")
    if kind == "box":
        return SceneMesh(name=name, box=dims[:3], pose=pose)
    if kind == "sphere":
        return SceneMesh(name=name, sphere=dims[0], pose=pose)
    # cylinder and cone: [height, radius] (a cone inside the cylinder of its base)
    return SceneMesh(name=name, cylinder=[dims[1], dims[0]], pose=pose)


def _mesh(name: str, m: dict, T: np.ndarray, where: str):
    from maintplan_cli.artifacts.common import Pose
    from maintplan_cli.artifacts.scene import SceneMesh

    V = [_vec(v, 3, "xyz", f"{where}.vertices[{i}]") for i, v in enumerate(m.get("vertices") or [])]
    F = []
    for i, t in enumerate(m.get("triangles") or []):
        idx = t.get("vertex_indices") if isinstance(t, dict) else t
        F.append([int(x) for x in _vec(idx, 3, "abc", f"{where}.triangles[{i}]")])
    if not V or not F:
        raise InputError(f"{where}: a mesh needs vertices and triangles")
    try:
        return SceneMesh(name=name, vertices=V, triangles=F, pose=Pose.from_matrix(T))
    except ValueError as exc:
        raise InputError(f"{where}: {str(exc).splitlines()[-1]}") from None


def read_planning_scene(path: str | Path) -> PlanningScene:
    """A MoveIt planning scene YAML -> its collision objects as scene obstacles (world frame)."""
    p = Path(path)
    doc = _load_yaml(p, "planning scene")
    world = doc.get("world") or {}
    if not isinstance(world, dict):
        raise InputError(f"{p}: world: expected a mapping with collision_objects")
    octo = world.get("octomap") or {}
    if isinstance(octo, dict) and (octo.get("octomap") or {}).get("data"):
        raise InputError(f"{p}: world.octomap: an octomap in a planning scene is not read; convert it to a "
                         f"voxel map (maintplan voxelize) and pass it with --map")
    attached = (doc.get("robot_state") or {}).get("attached_collision_objects") or []
    if attached:
        raise InputError(f"{p}: robot_state.attached_collision_objects: objects held by the robot are not read "
                         f"from a scene; give the held part with --part-radius / --tool-length")
    out = []
    for i, obj in enumerate(world.get("collision_objects") or []):
        where = f"{p}: world.collision_objects[{i}]"
        if not isinstance(obj, dict):
            raise InputError(f"{where}: expected a mapping (id, primitives, primitive_poses, ...)")
        op = obj.get("operation", 0)
        if op not in (0, "ADD", "add", b"\x00"):
            raise InputError(f"{where}.operation: only ADD (0) objects are read, got {op!r}")
        oid = str(obj.get("id") or f"object_{i}")
        T0 = _pose_matrix(obj.get("pose"), f"{where}.pose")
        for key, poses_key, make in (("primitives", "primitive_poses", _obstacle), ("meshes", "mesh_poses", _mesh)):
            shapes, poses = obj.get(key) or [], obj.get(poses_key) or []
            if len(poses) != len(shapes):
                raise InputError(f"{where}: {len(shapes)} {key} but {len(poses)} {poses_key} (one pose per shape)")
            for k, (sh, ps) in enumerate(zip(shapes, poses)):
                T = T0 @ _pose_matrix(ps, f"{where}.{poses_key}[{k}]")
                name = oid if len(shapes) == 1 else f"{oid}/{k}"
                out.append(make(name, sh, T, f"{where}.{key}[{k}]"))
    js = (doc.get("robot_state") or {}).get("joint_state") or {}
    state = dict(zip(js.get("name") or [], (float(v) for v in js.get("position") or [])))
    return PlanningScene(name=str(doc.get("name") or p.stem), obstacles=out, robot_state=state)


def read_motion_request(path: str | Path) -> MotionRequest:
    """A MoveIt ``MotionPlanRequest`` YAML -> start and (joint-constraint) goal by joint name."""
    p = Path(path)
    doc = _load_yaml(p, "motion plan request")
    js = (doc.get("start_state") or {}).get("joint_state") or {}
    names, pos = js.get("name") or [], js.get("position") or []
    if len(names) != len(pos):
        raise InputError(f"{p}: start_state.joint_state: {len(names)} names but {len(pos)} positions")
    start = {str(n): float(v) for n, v in zip(names, pos)}
    gcs = doc.get("goal_constraints") or []
    if not gcs:
        raise InputError(f"{p}: goal_constraints: none given (a joint-space goal is read: joint_constraints)")
    jc = gcs[0].get("joint_constraints") or []
    if not jc:
        kinds = [k for k in ("position_constraints", "orientation_constraints") if gcs[0].get(k)]
        raise InputError(f"{p}: goal_constraints[0]: no joint_constraints (a pose goal by {', '.join(kinds) or 'nothing'} "
                         f"is not read; give the goal as joint positions)")
    goal = {}
    for k, c in enumerate(jc):
        if "joint_name" not in c or "position" not in c:
            raise InputError(f"{p}: goal_constraints[0].joint_constraints[{k}]: needs joint_name and position")
        goal[str(c["joint_name"])] = float(c["position"])
    ws = doc.get("workspace_parameters") or {}
    box = None
    if ws.get("min_corner") is not None and ws.get("max_corner") is not None:
        box = (_vec(ws["min_corner"], 3, "xyz", f"{p}: workspace_parameters.min_corner"),
               _vec(ws["max_corner"], 3, "xyz", f"{p}: workspace_parameters.max_corner"))
    t = doc.get("allowed_planning_time")
    return MotionRequest(start=start, goal=goal, group=str(doc.get("group_name") or ""),
                         allowed_time=float(t) if t else None, workspace=box)
