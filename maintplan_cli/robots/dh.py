"""DH parameter tables: standard and modified convention, built-in UR5 and Panda, YAML.

A DH YAML file::

    name: my_arm
    convention: standard          # or modified (Craig)
    # one row per joint: a (m), alpha (rad), d (m), theta_offset (rad), q_min, q_max
    # and optionally a 7th column, the link's collision radius (m)
    dh:
      - [0.0, 1.5708, 0.089, 0.0, -3.14, 3.14, 0.06]
    tool_length: 0.15             # optional: a tool along the flange z axis
    max_velocity: [3.1, ...]      # optional, rad/s
    max_acceleration: [8, ...]    # optional, rad/s^2

Errors name the file and line (``arm.yaml:7: dh row 3 has 5 columns ...``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from maintplan_cli.errors import InputError
from maintplan_cli.robots.robot import Robot, rot_x, rot_z, trans

_COLS = "a, alpha, d, theta_offset, q_min, q_max"

# UR5 (Universal Robots' published DH, standard convention) and Franka Panda (Franka's
# published DH, modified/Craig convention, flange 0.107 m beyond joint 7).
UR5_DH = [
    [0.0, np.pi / 2, 0.089159, 0.0], [-0.425, 0.0, 0.0, 0.0], [-0.39225, 0.0, 0.0, 0.0],
    [0.0, np.pi / 2, 0.10915, 0.0], [0.0, -np.pi / 2, 0.09465, 0.0], [0.0, 0.0, 0.0823, 0.0],
]
UR5_RADII = [0.06, 0.06, 0.05, 0.045, 0.045, 0.04]
PANDA_DH = [
    [0.0, 0.0, 0.333, 0.0], [0.0, -np.pi / 2, 0.0, 0.0], [0.0, np.pi / 2, 0.316, 0.0],
    [0.0825, np.pi / 2, 0.0, 0.0], [-0.0825, -np.pi / 2, 0.384, 0.0], [0.0, np.pi / 2, 0.0, 0.0],
    [0.088, np.pi / 2, 0.0, 0.0],
]
PANDA_LIMITS = [[-2.8973, 2.8973], [-1.7628, 1.7628], [-2.8973, 2.8973], [-3.0718, -0.0698],
                [-2.8973, 2.8973], [-0.0175, 3.7525], [-2.8973, 2.8973]]
PANDA_RADII = [0.08, 0.08, 0.07, 0.07, 0.07, 0.06, 0.05]
BUILTIN = ("ur5", "panda")


def chain_from_dh(rows, *, convention: str = "standard", limits=None, radii=None, name: str = "dh",
                  flange: float = 0.0, max_velocity=None, max_acceleration=None) -> Robot:
    """A chain from (n, 4) rows ``[a, alpha, d, theta_offset]``, with link geometry.

    Standard: ``T_i = Rz(q + θ0) Tz(d) Tx(a) Rx(α)``; modified: ``Rx(α) Tx(a) Rz(q + θ0) Tz(d)``.
    ``flange`` adds a fixed offset along the last z axis (Panda: 0.107 m).
    """
    rows = np.asarray(rows, dtype=float)
    n = rows.shape[0]
    A = np.zeros((n, 4, 4))
    B = np.zeros((n, 4, 4))
    for i, (a, al, d, th) in enumerate(rows):
        if convention == "standard":
            A[i] = np.eye(4)
            B[i] = rot_z(th) @ trans(z=d) @ trans(x=a) @ rot_x(al)
        elif convention == "modified":
            A[i] = rot_x(al) @ trans(x=a)
            B[i] = rot_z(th) @ trans(z=d)
        else:
            raise InputError(f"DH convention {convention!r}: use standard or modified")
    if flange:
        B[-1] = B[-1] @ trans(z=flange)
    lim = np.tile([-2 * np.pi, 2 * np.pi], (n, 1)) if limits is None else np.asarray(limits, dtype=float)
    r = Robot(name=name, A=A, B=B, axis=np.tile([0.0, 0.0, 1.0], (n, 1)), jtype=np.zeros(n, np.int64), limits=lim,
              joint_names=[f"joint_{i + 1}" for i in range(n)],
              max_velocity=None if max_velocity is None else np.asarray(max_velocity, float),
              max_acceleration=None if max_acceleration is None else np.asarray(max_acceleration, float))
    add_link_geometry(r, [0.05] * n if radii is None else radii)
    return r


#: a DH link's declared body: a cylinder of LINK_CYLINDER * r along its segment, covered by
#: spheres of LINK_SPHERE * r at most LINK_SPACING * r apart (sqrt(0.85^2 - 0.4^2) = 0.75)
LINK_CYLINDER, LINK_SPHERE, LINK_SPACING = 0.75, 0.85, 0.8


def add_link_geometry(r: Robot, radii) -> None:
    """The declared geometry of a DH link of radius r_i: a cylinder of radius 0.75 r_i along its
    segment (origin i-1 -> origin i), covered by spheres of radius 0.85 r_i at most 0.8 r_i
    apart, ends included (between two spheres the union's cross-section keeps a radius of
    sqrt(0.85^2 - 0.4^2) r_i = 0.75 r_i).

    The first link stands on the robot's mount: only its top (the shoulder) gets a sphere.
    """
    n = r.A.shape[0]
    Fa = r.frames(np.zeros(n))[0]
    rows, rad = [], []
    for i in range(1, n + 1):
        ri = float(radii[i - 1])
        L = float(np.linalg.norm(Fa[i][:3, 3] - Fa[i - 1][:3, 3]))
        k = max(int(np.ceil(L / (LINK_SPACING * ri))), 1)
        for t in ([1.0] if i == 1 else np.linspace(0.0, 1.0, k + 1)):
            rows.append([1, i, t, 0, 0, 0, i])
            rad.append(LINK_SPHERE * ri)
    r.spheres, r.sphere_r = np.array(rows, float), np.array(rad, float)
    r.self_pairs = None


# joint and link names of the published URDFs (ur_description, franka_description), so that
# trajectories drop into ROS tools
UR5_JOINTS = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint",
              "wrist_3_joint"]
UR5_LINKS = ["base_link", "shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link",
             "wrist_3_link", "tool0"]
PANDA_JOINTS = [f"panda_joint{i}" for i in range(1, 8)]
PANDA_LINKS = [f"panda_link{i}" for i in range(8)] + ["panda_link8"]


def builtin(name: str) -> Robot:
    if name == "ur5":
        r = chain_from_dh(UR5_DH, convention="standard", radii=UR5_RADII, name="ur5",
                          max_velocity=[3.15] * 6, max_acceleration=[8.0] * 6)
        r.joint_names, r.link_names = list(UR5_JOINTS), list(UR5_LINKS)
        return r
    if name == "panda":
        r = chain_from_dh(PANDA_DH, convention="modified", limits=PANDA_LIMITS, radii=PANDA_RADII,
                          name="panda", flange=0.107, max_velocity=[2.175] * 4 + [2.61] * 3,
                          max_acceleration=[15, 7.5, 10, 12.5, 15, 20, 20])
        r.joint_names, r.link_names = list(PANDA_JOINTS), list(PANDA_LINKS)
        return r
    raise InputError(f"unknown built-in robot {name!r} (use one of {', '.join(BUILTIN)})")


def load_dh_yaml(path: str | Path) -> Robot:
    """Read a DH table; errors carry ``file:line``."""
    p = Path(path)
    try:
        text = p.read_text()
        root = yaml.compose(text)
    except OSError as exc:
        raise InputError(f"{p}: cannot read the DH table ({exc.strerror})") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{p}:{mark.line + 1}" if mark else str(p)
        raise InputError(f"{where}: not valid YAML ({getattr(exc, 'problem', exc)})") from None
    if not isinstance(root, yaml.MappingNode):
        raise InputError(f"{p}:1: a DH table is a mapping with a 'dh' list of rows ({_COLS})")
    nodes = {k.value: v for k, v in root.value}
    doc = yaml.safe_load(text)
    if "dh" not in nodes or not isinstance(nodes["dh"], yaml.SequenceNode) or not nodes["dh"].value:
        raise InputError(f"{p}:{root.start_mark.line + 1}: missing 'dh': a list of rows [{_COLS}]")
    rows, lims, radii = [], [], []
    for i, item in enumerate(nodes["dh"].value):
        line = item.start_mark.line + 1
        if not isinstance(item, yaml.SequenceNode):
            raise InputError(f"{p}:{line}: dh row {i + 1} must be a list [{_COLS}]")
        k = len(item.value)
        if k not in (6, 7):
            raise InputError(f"{p}:{line}: dh row {i + 1} has {k} columns; expected 6 ({_COLS}) or 7 (+ link radius)")
        try:
            vals = [float(yaml.safe_load(yaml.serialize(v))) for v in item.value]
        except (TypeError, ValueError):
            raise InputError(f"{p}:{line}: dh row {i + 1}: every column must be a number") from None
        if vals[4] >= vals[5]:
            raise InputError(f"{p}:{line}: dh row {i + 1}: q_min {vals[4]} must be below q_max {vals[5]}")
        rows.append(vals[:4])
        lims.append(vals[4:6])
        radii.append(vals[6] if k == 7 else 0.05)
    conv = str(doc.get("convention", "standard"))
    if conv not in ("standard", "modified"):
        line = nodes["convention"].start_mark.line + 1
        raise InputError(f"{p}:{line}: convention {conv!r}: use standard or modified")
    n = len(rows)
    for key in ("max_velocity", "max_acceleration"):
        if key in doc and (not isinstance(doc[key], list) or len(doc[key]) != n):
            raise InputError(f"{p}:{nodes[key].start_mark.line + 1}: {key} needs {n} numbers (one per joint)")
    r = chain_from_dh(rows, convention=conv, limits=lims, radii=radii, name=str(doc.get("name", p.stem)),
                      max_velocity=doc.get("max_velocity"), max_acceleration=doc.get("max_acceleration"))
    if doc.get("tool_length"):
        r = r.attach(length=float(doc["tool_length"]))
    return r


def robot_from_reference(meta: dict) -> Robot:
    """The UR5 of ../shared/data/scenes/bin_1cm_ur5_problem.json with its sphere model.

    Spheres: ``["o", i, 0, r]`` at the origin of DH frame i; ``["seg", i, t, r]`` at
    fraction t of a link segment; ``["tool", 6, s, r]`` s m along the tool axis. No
    boxes (the reference validity rule is spheres only), joint bounds as given.

    Notes
    -----
    The README says a "seg i" sphere lies between the origins of frames i-1 and i; read
    that way, q_start and q_goal of the problem collide with the table (the "seg 1"
    spheres sit 3 cm above z = 0 with r = 6 cm). Between frames i and i+1 (shoulder ->
    elbow for i = 1, elbow -> wrist for i = 2: the upper arm and forearm, radii 6 and
    5 cm) both are valid with clearance, so that is the reading used here.

    """
    u, pr = meta["ur5"], meta["problem"]
    rows = [[a, al, d, 0.0] for a, al, d in zip(u["dh_a"], u["dh_alpha"], u["dh_d"])]
    lo, hi = pr.get("joint_bounds", [-np.pi, np.pi])
    r = chain_from_dh(rows, convention="standard", limits=[[lo, hi]] * len(rows), name="ur5-reference",
                      max_velocity=[3.15] * 6, max_acceleration=[8.0] * 6)
    r.base = trans(*u.get("base", [0, 0, 0]))
    r.tool = trans(z=float(pr.get("tool_length", u.get("tool_length", 0.0))))
    sph, rad = [], []
    n = len(rows)
    for kind, i, t, radius in pr["spheres"]:
        if kind == "o":
            sph.append([0, i, 0, 0, 0, 0, i])
        elif kind == "seg":
            sph.append([1, i + 1, t, 0, 0, 0, i + 1])
        elif kind == "tool":
            sph.append([0, n, 0, 0, 0, t, n + 1])
        else:
            raise InputError(f"reference problem: unknown sphere kind {kind!r} (o, seg or tool)")
        rad.append(radius)
    r.spheres, r.sphere_r = np.array(sph, float), np.array(rad, float)
    r.self_pairs = None
    return r
