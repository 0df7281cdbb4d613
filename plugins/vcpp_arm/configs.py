"""Robot configurations realising a viewpoint: IK branches x rolls about the optical axis x turntable angles."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .collision import CollisionChecker
from .ik import ArmIK
from .robot import homogeneous, rot_z
from .timing import Limits, segment_lower_bound_s


@dataclass(frozen=True, kw_only=True)
class ClusterRule:
    """How a cluster is built. ``cluster_size``: configurations kept per viewpoint;
    ``equal_clusters``: drop viewpoints with fewer; ``roll_step_deg``: rotation about the optical
    axis tried when roll 0 fails (0 and 180 first: a centred rectangular image keeps its footprint);
    ``angle_samples``: turntable angles drawn per roll. On a fixed table the cluster is the
    ``cluster_size`` joint vectors quickest from home among every IK solution (all branches and
    turns); on the turntable it is ``cluster_size`` table angles with ``ik_per_angle`` such joint
    vectors each."""
    cluster_size: int = 1
    equal_clusters: bool = True
    roll_step_deg: float = 30.0
    angle_samples: int = 24
    ik_per_angle: int = 1


def roll_sequence_rad(step_deg: float) -> list[float]:
    """Every multiple of ``step_deg`` once, nearest to 0 or 180 deg first (same footprint first)."""
    if step_deg <= 0:
        return [0.0, np.pi]
    n = max(2, int(round(360.0 / step_deg)))
    angles = np.arange(n) * (360.0 / n)
    off = np.mod(angles, 180.0)
    key = np.minimum(off, 180.0 - off)
    order = np.argsort(key, kind="stable")
    return [float(np.deg2rad(a)) for a in angles[order]]


def realise(pose_base: np.ndarray, ik: ArmIK, checker: CollisionChecker, limits: Limits,
            home: np.ndarray, rule: ClusterRule, rng: np.random.Generator) -> tuple[np.ndarray, float]:
    """((k, nq) configurations, roll_rad): collision-free configurations putting the sensor at
    ``pose_base`` (a viewpoint in the robot base frame, part at turntable angle 0) rolled by
    ``roll_rad`` about its optical axis (the first roll of ``roll_sequence_rad`` that works), at
    most ``cluster_size``; empty (roll 0) if none, or fewer than ``cluster_size`` with
    ``equal_clusters``."""
    arm = checker.arm
    for roll in roll_sequence_rad(rule.roll_step_deg):
        rolled = pose_base @ homogeneous(rot_z(roll), np.zeros(3))
        if arm.turntable is None:
            found = _free(ik.solve_sensor(rolled, rng), checker)
            found = _nearest(found, home, limits, rule.cluster_size)
            count = len(found)
        else:
            found = _turntable(rolled, ik, checker, limits, home, rule, rng)
            count = len(np.unique(found[:, -1]))  # table angles
        if len(found) and count >= (rule.cluster_size if rule.equal_clusters else 1):
            return found, float(roll)
    return np.zeros((0, arm.model.nq)), 0.0


def _turntable(pose: np.ndarray, ik: ArmIK, checker: CollisionChecker, limits: Limits, home: np.ndarray,
               rule: ClusterRule, rng: np.random.Generator) -> np.ndarray:
    """``ik_per_angle`` free joint vectors (quickest from home) at each of up to ``cluster_size``
    sampled table angles (few per angle spread the cluster over the table)."""
    arm = checker.arm
    limit = arm.turntable.limit_rad
    out: list[np.ndarray] = []
    angles = 0
    for theta in rng.uniform(-limit, limit, size=rule.angle_samples):
        world = arm.turntable_pose(theta) @ pose
        sols = ik.solve_sensor(world, rng)
        full = np.array([np.append(q, theta) for q in sols]).reshape(-1, arm.model.nq)
        if not len(full):
            continue
        order = np.argsort(segment_lower_bound_s(home[None, :], full, limits), kind="stable")
        picked = []
        for q in full[order]:
            if checker.free(q):
                picked.append(q)
                if len(picked) >= rule.ik_per_angle:
                    break
        if picked:
            out += picked
            angles += 1
        if angles >= rule.cluster_size:
            break
    return np.array(out).reshape(-1, arm.model.nq)


def _free(sols: np.ndarray, checker: CollisionChecker) -> np.ndarray:
    arm = checker.arm
    full = [arm.full(q) for q in sols]
    keep = [q for q in full if checker.free(q)]
    return np.array(keep).reshape(-1, arm.model.nq)


def _nearest(found: np.ndarray, home: np.ndarray, limits: Limits, k: int) -> np.ndarray:
    """The ``k`` configurations quickest to reach from home (a neutral choice among branches)."""
    if len(found) <= k:
        return found
    t = segment_lower_bound_s(home[None, :], found, limits)
    return found[np.argsort(t, kind="stable")[:k]]
