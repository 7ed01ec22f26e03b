"""Robots for planning: a point sphere, or a serial chain from DH parameters or a URDF.

Every chain is stored in one general form, ``T_i = A_i · J(q_i) · B_i``, that covers
standard DH (``A = I``, ``B = Rz(θ0) Tz(d) Tx(a) Rx(α)``), modified DH (``A = Rx(α) Tx(a)``,
``B = Rz(θ0) Tz(d)``) and URDF joints (``A = origin``, ``B = I``); the compiled kernels
(:mod:`kernels_robot`) see only this form. Collision geometry per link: spheres for
stage 1 and an oriented box for stage 2 (the spheres enclose the box).

The loaders live beside it (:mod:`maintplan_cli.robots.load`: ``load_robot(spec)``).

- ``robot.fk(q)``: (k, dof) -> (k, 4, 4) TCP poses in the world.
- ``robot.ik(T, q0)``: DLS IK warm-started at q0 -> (dof,) or raises InputError.
- ``robot.attach(length=..., pose=...)``: mount a tool / held part at the flange.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from maintplan_cli.errors import InputError


def rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def trans(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


@dataclass
class Robot:
    """A point robot (``dof == 0`` chain, ``radius``) or a serial chain.

    Collision bodies: spheres, rows ``[kind, frame, t, x, y, z, link]`` with radii
    ``sphere_r`` (see :class:`maintplan_cli.robots.pack.RobotModel`); link 0 is the base,
    1..n the moving links, n+1 the tool, n+2 a held part. ``link_names[link]`` names them
    (URDF link names, or the published ones of the built-in arms). ``mount_links``: the
    links the mount carries (allowed to touch the surface the base stands on, up to
    ``mount_clearance`` m above the base origin).
    """

    name: str
    A: np.ndarray = field(default_factory=lambda: np.zeros((0, 4, 4)))
    B: np.ndarray = field(default_factory=lambda: np.zeros((0, 4, 4)))
    axis: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    jtype: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    limits: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    base: np.ndarray = field(default_factory=lambda: np.eye(4))
    tool: np.ndarray = field(default_factory=lambda: np.eye(4))
    spheres: np.ndarray = field(default_factory=lambda: np.zeros((0, 7)))
    sphere_r: np.ndarray = field(default_factory=lambda: np.zeros(0))
    joint_names: list[str] = field(default_factory=list)
    link_names: list[str] = field(default_factory=list)
    mount_links: tuple = (1,)
    mount_clearance: float = 0.0
    radius: float = 0.0
    max_velocity: np.ndarray | None = None
    max_acceleration: np.ndarray | None = None
    self_pairs: np.ndarray | None = None

    # ------------------------------------------------------------------ basics
    @property
    def is_point(self) -> bool:
        return self.A.shape[0] == 0

    @property
    def dof(self) -> int:
        return 3 if self.is_point else self.A.shape[0]

    def link_label(self, k: int) -> str:
        """Words for body sphere k's link: ``link wrist_3_link``, ``the tool``, ``the held part``."""
        if self.is_point:
            return "the robot"
        link = int(self.spheres[k, 6])
        n = self.A.shape[0]
        if link == n + 1:
            return "the tool"
        if link == n + 2:
            return "the held part"
        if link < len(self.link_names) and self.link_names[link]:
            return f"link {self.link_names[link]}"
        return f"link {link}"

    def lever_arms(self) -> np.ndarray:
        """w_j >= |dp| / |dq_j| for every robot point (sphere centre or TCP), m."""
        if self.is_point:
            return np.ones(3)
        n = self.dof
        seg = np.array([np.linalg.norm(self.A[i][:3, 3]) + np.linalg.norm(self.B[i][:3, 3]) for i in range(n)])
        extra = np.linalg.norm(self.tool[:3, 3])
        if len(self.spheres):
            extra = max(extra, float(np.max(np.linalg.norm(self.spheres[:, 3:6], axis=1))))
        w = np.array([seg[i + 1 :].sum() + np.linalg.norm(self.B[i][:3, 3]) + extra for i in range(n)])
        return np.maximum(w, 1e-3)

    # ------------------------------------------------------------------ kinematics
    def frames(self, q) -> np.ndarray:
        """(k, n) -> (k, n+2, 4, 4): base, every joint frame, TCP (vectorised, compiled)."""
        from maintplan_cli.robots.kernels_robot import fk_batch
        from maintplan_cli.robots.pack import robot_model

        Q = np.atleast_2d(np.asarray(q, dtype=float))
        if self.is_point:
            out = np.tile(np.eye(4), (Q.shape[0], 2, 1, 1))
            out[:, :, :3, 3] = Q[:, None, :3]
            return out
        return fk_batch(Q, robot_model(self, mode=1))

    def fk(self, q) -> np.ndarray:
        """(k, dof) configurations -> (k, 4, 4) TCP poses (world frame)."""
        return self.frames(q)[:, -1]

    def ik(self, target, q0=None, *, orientation: bool = True, iters: int = 200, tol: float = 1e-4) -> np.ndarray:
        """Damped-least-squares IK for one TCP pose (4, 4), warm-started at q0.

        Raises InputError when no solution within the joint limits is found.
        """
        from maintplan_cli.robots.kernels_ik import ik_batch
        from maintplan_cli.robots.pack import robot_model

        T = np.asarray(target, dtype=float).reshape(1, 4, 4)
        if self.is_point:
            return T[0, :3, 3].copy()
        q0 = self.home() if q0 is None else np.asarray(q0, dtype=float)
        Q, ok = ik_batch(T, q0, robot_model(self, mode=1), iters, tol, 0.05, orientation)
        if not ok[0]:
            # restarts from a few spread seeds (deterministic) before giving up
            seeds = np.linspace(self.limits[:, 0], self.limits[:, 1], 7)[1:-1]
            for s in seeds:
                Q, ok = ik_batch(T, s, robot_model(self, mode=1), iters, tol, 0.05, orientation)
                if ok[0]:
                    break
        if not ok[0]:
            p = np.round(T[0, :3, 3], 4).tolist()
            raise InputError(f"robot {self.name}: no IK solution reaches TCP {p} within the joint limits")
        return Q[0]

    def home(self) -> np.ndarray:
        if self.is_point:
            return np.zeros(3)
        lo, hi = self.limits[:, 0], self.limits[:, 1]
        return np.clip(np.zeros(self.dof), lo, hi) if np.all((lo <= 0) & (hi >= 0)) else 0.5 * (lo + hi)

    def attach(self, *, length: float | None = None, pose: np.ndarray | None = None, radius: float = 0.03,
               part_radius: float | None = None) -> Robot:
        """A copy with a tool (and the part it holds) mounted at the flange.

        The tool is a cylinder of ``length`` along the flange z axis, covered with
        spheres of ``radius`` every radius metres; the new TCP is at its tip. A held
        part adds one sphere of ``part_radius`` at the tip.
        """
        if self.is_point:
            return self
        T = np.eye(4) if pose is None else np.asarray(pose, dtype=float)
        if length is not None:
            T = T @ trans(z=length)
        n = self.dof
        L = float(np.linalg.norm(T[:3, 3]))
        rows, radii = [list(r) for r in self.spheres], list(self.sphere_r)
        k = max(int(np.ceil(L / max(radius, 1e-3))), 1)
        for t in np.linspace(L / k, L, k):
            p = T[:3, 3] * (t / L) if L > 0 else np.zeros(3)
            rows.append([0, n, 0, *p, n + 1])
            radii.append(radius)
        if part_radius:
            rows.append([0, n, 0, *T[:3, 3], n + 2])
            radii.append(part_radius)
        r = replace(self, tool=self.tool @ T, spheres=np.array(rows, float), sphere_r=np.array(radii, float))
        r.self_pairs = None
        return r


def point_robot(radius: float) -> Robot:
    if not radius >= 0:
        raise InputError(f"--robot sphere:{radius}: the radius must be >= 0 m")
    return Robot(name=f"sphere:{radius:g}", radius=float(radius), sphere_r=np.array([float(radius)]),
                 spheres=np.zeros((1, 7)))


def frame_with_x(u) -> np.ndarray:
    """Rotation whose x axis is along u (any x when u is zero)."""
    u = np.asarray(u, float)
    nu = np.linalg.norm(u)
    x = u / nu if nu > 1e-12 else np.array([1.0, 0, 0])
    t = np.array([0, 0, 1.0]) if abs(x[2]) < 0.9 else np.array([1.0, 0, 0])
    y = np.cross(t, x)
    y /= np.linalg.norm(y)
    return np.column_stack([x, y, np.cross(x, y)])
