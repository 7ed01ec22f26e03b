"""Pose fusion: the probability-weighted mean of accepted detections replaces the CAD pose.

Position: weighted arithmetic mean. Rotation: the weighted chordal L2 mean on SO(3),
the eigenvector of the largest eigenvalue of sum_i w_i q_i q_i^T (Markley et al.,
2007), which is independent of each quaternion's sign. This is what
``scipy.spatial.transform.Rotation.mean`` computes (the tests check they agree); it is
written out here in numpy because importing ``scipy.spatial`` costs ~0.5 s of CPU, a
quarter of the end-to-end budget of ``maintplan fuse``.

Only detections that speak for the component (p > 0.5) enter the mean, and only for
a component whose belief is accepted; the fused pose is used when it differs from the
CAD pose by more than a position or an angle tolerance, so sensor noise around a
correct CAD pose does not move the plan.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: detections with p above this vote for "the component is here" and enter the mean.
P_SUPPORT = 0.5


@dataclass(frozen=True)
class FusedPose:
    """``matrix``: (4, 4) float mean pose, assembly frame; ``offset``: (position m, angle rad) from CAD."""

    matrix: np.ndarray
    offset: tuple[float, float]
    n: int

    def differs(self, tol_position: float, tol_angle: float) -> bool:
        return self.offset[0] > tol_position or self.offset[1] > tol_angle


def quat_matrix(q: np.ndarray) -> np.ndarray:
    """(3, 3) rotation of a unit quaternion [x, y, z, w]."""
    from maintplan_cli.geometry.poses import pose_matrix

    return pose_matrix((0.0, 0.0, 0.0), q)[:3, :3]


def mean_quaternion(quaternions, weights) -> np.ndarray:
    """(4,) unit [x, y, z, w], w >= 0: weighted chordal L2 mean of (k, 4) quaternions on SO(3)."""
    Q = np.asarray(quaternions, dtype=float)
    Q = Q / np.linalg.norm(Q, axis=1, keepdims=True)
    M = (Q * np.asarray(weights, dtype=float)[:, None]).T @ Q
    _, vecs = np.linalg.eigh(M)
    q = vecs[:, -1]
    return -q if q[3] < 0 else q


def mean_pose(positions, quaternions, weights) -> np.ndarray:
    """Weighted mean pose of k poses.

    Parameters
    ----------
    positions : (k, 3) float, m
    quaternions : (k, 4) float, [x, y, z, w]
    weights : (k,) float, >= 0 (the detection probabilities)

    Returns
    -------
    (4, 4) float transform.
    """
    w = np.asarray(weights, dtype=float)
    T = np.eye(4)
    T[:3, 3] = np.average(np.asarray(positions, dtype=float), axis=0, weights=w)
    T[:3, :3] = quat_matrix(mean_quaternion(quaternions, w))
    return T


def pose_offset(A: np.ndarray, B: np.ndarray) -> tuple[float, float]:
    """(distance m, rotation angle rad) between two (4, 4) poses."""
    d = float(np.linalg.norm(A[:3, 3] - B[:3, 3]))
    R = A[:3, :3].T @ B[:3, :3]
    c = np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0)
    return d, float(np.arccos(c))


def fuse_pose(cad: np.ndarray, detections) -> FusedPose | None:
    """Mean of the supporting detections of one component, or None when there are none.

    ``detections``: (frame index (k,), p (k,), position (k, 3), quaternion (k, 4)) as
    collected by :func:`maintplan_cli.fuse.frames.dense_frames`; ``cad``: (4, 4) CAD pose.
    """
    _, p, pos, quat = detections
    keep = np.asarray(p) > P_SUPPORT
    if not keep.any():
        return None
    T = mean_pose(np.asarray(pos)[keep], np.asarray(quat)[keep], np.asarray(p)[keep])
    return FusedPose(T, pose_offset(np.asarray(cad, dtype=float), T), int(keep.sum()))


def moved_symbolic_pose(pose, delta: np.ndarray):
    """A primitive's symbolic pose carried along by ``delta`` = T_fused @ inv(T_cad) (assembly frame)."""
    from maintplan_cli.geometry.poses import transform_dirs, transform_points

    approach = transform_points(delta, np.atleast_2d(pose.approach))[0]
    direction = transform_dirs(delta, np.atleast_2d(pose.direction))[0]
    target = transform_points(delta, np.atleast_2d(pose.target))[0]
    return pose.model_copy(
        update={
            "approach": [float(x) for x in approach],
            "direction": [float(x) for x in direction],
            "target": [float(x) for x in target],
        }
    )
