"""A seeded detection simulator: what a camera at a given pose would report, frame by frame.

Ground truth is the CAD assembly, except components declared ``absent`` (not there)
or ``displaced`` (there, but moved by a given offset). Which CAD locations the camera
sees is decided once by ray casting (:mod:`.visibility`) against the components that
are really there; an absent component's location can be seen, so its non-detection
is evidence of absence. Per frame:

* a visible component that is there is detected with probability ``1 - miss_rate``,
  reporting p ~ N(p_hit, p_jitter) (clipped into (0, 1)) and its true pose with
  Gaussian position noise and a random rotation of Gaussian angle;
* otherwise it is missed (no detection: fuse applies ``p_miss``);
* any other component (hidden, out of view or absent) is falsely detected with
  probability ``false_positive_rate``, at its CAD pose with the same noise.

All randomness comes from the one ``numpy.random.Generator`` passed in.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from maintplan_cli.artifacts.common import Pose
from maintplan_cli.artifacts.detections import DetectionsData
from maintplan_cli.fuse.visibility import CameraModel, visibility_table


@dataclass(frozen=True)
class SimOptions:
    """Simulator parameters (probabilities, s, m, rad)."""

    frames: int = 30
    dt: float = 0.1
    p_hit: float = 0.85
    p_jitter: float = 0.05
    miss_rate: float = 0.1
    false_positive_rate: float = 0.02
    p_miss: float = 0.3
    position_noise: float = 1e-3
    angle_noise: float = float(np.radians(0.5))
    min_visible: float = 0.1
    absent: frozenset[str] = frozenset()
    displaced: dict[str, np.ndarray] = field(default_factory=dict)


def default_camera(meshes: dict[str, object], fov_deg: float = 60.0) -> CameraModel:
    """A camera above and to the side of the assembly, looking at its bounding-box centre.

    From the direction (1, -1, 2) at 2.5 bounding-box diagonals, so the whole assembly
    fits in a 60 degree cone and the top faces are seen obliquely.
    """
    bounds = np.array([np.asarray(m.bounds) for m in meshes.values()]) if meshes else np.array([[[-0.1] * 3, [0.1] * 3]])
    lo, hi = bounds[:, 0].min(axis=0), bounds[:, 1].max(axis=0)
    centre = 0.5 * (lo + hi)
    diag = max(float(np.linalg.norm(hi - lo)), 1e-3)
    view = np.array([1.0, -1.0, 2.0]) / np.sqrt(6.0)
    return look_at(centre + 2.5 * diag * view, centre, fov_deg)


def look_at(eye, target, fov_deg: float | None = 60.0, max_range: float | None = None) -> CameraModel:
    """Camera at ``eye`` whose +z axis points at ``target`` (assembly frame), image y roughly down."""
    eye, target = np.asarray(eye, dtype=float), np.asarray(target, dtype=float)
    z = target - eye
    n = np.linalg.norm(z)
    if n == 0:
        raise ValueError("camera eye and target coincide")
    z /= n
    up = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.99 else np.array([0.0, 1.0, 0.0])
    x = np.cross(z, up)
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    T[:3, 3] = eye
    return CameraModel(T, fov_deg, max_range)


def _noisy(T: np.ndarray, rng: np.random.Generator, sigma_p: float, sigma_a: float) -> Pose:
    from scipy.spatial.transform import Rotation

    axis = rng.normal(size=3)
    axis /= max(np.linalg.norm(axis), 1e-12)
    dR = Rotation.from_rotvec(axis * rng.normal(0.0, sigma_a)).as_matrix() if sigma_a > 0 else np.eye(3)
    out = np.eye(4)
    out[:3, :3] = dR @ T[:3, :3]
    out[:3, 3] = T[:3, 3] + (rng.normal(0.0, sigma_p, size=3) if sigma_p > 0 else 0.0)
    pose = Pose.from_matrix(out)
    return pose.model_copy(update={"position": [round(v, 9) for v in pose.position],
                                   "quaternion": [round(v, 12) for v in pose.quaternion]})


def simulate_detections(
    meshes: dict[str, object],
    components: list[str],
    camera: CameraModel,
    rng: np.random.Generator,
    options: SimOptions | None = None,
    cad_poses: dict[str, np.ndarray] | None = None,
    occluders: dict[str, object] | None = None,
) -> tuple[DetectionsData, list[str]]:
    """Simulate detection frames (see module notes).

    Parameters
    ----------
    meshes : id -> mesh (TriMesh or trimesh.Trimesh) in the assembly frame at the CAD pose
    components : all component ids (those without a mesh are always "visible")
    camera : camera in the assembly frame
    rng : the run's generator (from --seed)
    options : simulator parameters
    cad_poses : id -> (4, 4) CAD pose (identity when absent), the poses reported
    occluders : static scene meshes (assembly frame) that can hide components

    Returns
    -------
    (DetectionsData, ids of the components the camera sees)
    """
    o = options or SimOptions()
    cad = {c: np.asarray((cad_poses or {}).get(c, np.eye(4)), dtype=float) for c in components}
    truth = {c: o.displaced[c] @ cad[c] if c in o.displaced else cad[c] for c in components}
    from maintplan_cli.fuse.meshes import TriMesh

    placed = {}
    for c, m in meshes.items():
        placed[c] = TriMesh.of(m)
        if c in o.displaced:
            placed[c] = placed[c].transformed(o.displaced[c])
    table = visibility_table(placed, camera, occluders=occluders)
    there = {c for c in components if c not in o.absent} | set(occluders or {})
    seen = []
    for c in components:
        if c not in table.counted:
            seen.append(c)
        elif table.judge(c, there - {c}, o.min_visible)[0]:
            seen.append(c)
    seen_set = set(seen)
    frames = []
    for k in range(o.frames):
        dets = []
        for c in components:
            if c in seen_set and c in there:
                if rng.random() < o.miss_rate:
                    continue
                T = truth[c]
            elif rng.random() < o.false_positive_rate:
                T = cad[c]
            else:
                continue
            p = float(np.clip(rng.normal(o.p_hit, o.p_jitter), 0.01, 0.99))
            dets.append({"component": c, "p": round(p, 6), "pose": _noisy(T, rng, o.position_noise, o.angle_noise)})
        frames.append({"t": round(k * o.dt, 9), "detections": dets, "visible": list(seen)})
    cam = Pose.from_matrix(camera.pose)
    data = DetectionsData.model_validate(
        {"camera": cam, "fov_deg": camera.fov_deg, "max_range": camera.max_range, "p_miss": o.p_miss, "frames": frames}
    )
    return data, seen
