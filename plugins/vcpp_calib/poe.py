"""Local-POE identification by iterated linearised least squares (thesis sec. 6.2.1).

For each measurement the pose error y = log(T' T(q)^-1)^v (a base-frame twist) is linear in small
right-perturbations P_i <- P_i exp(dp_i^) of the frame transforms: y = sum_i Ad(B_i(q)) dp_i,
where B_i is frame i's pose in the base (B_{n+1} = T). Stacking k measurements gives Y = A x; the
step x = A^+ Y (truncated SVD, or the damped solution (A^T A + lambda I)^-1 A^T Y) updates every
frame and the loop repeats until the step is negligible. The local POE has redundant parameters
(a 6R arm has 42 but only 30 identifiable); the minimum-norm step leaves the redundant directions
untouched, so the model converges to one of the equivalent parameter sets.

Each measurement's six equations are first mapped from the base-frame twist (v, w) to the error
at the tool point, (v + w x p', w) with p' the measured tool position: an invertible per-row
reweighting that leaves exact solutions unchanged but makes the least-squares fit minimise the
tool's position error (the figure calibration is judged by) rather than v, which mixes in
rotation times the distance from the base origin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from threadpoolctl import threadpool_limits

from vcpp_algorithms.kinematics import CalibratedKinematics, adjoint, exp6, log6

from vcpp_calib.measurements import Measurements


@dataclass(frozen=True, kw_only=True)
class Identification:
    """Result: the model, iterations run, whether the step converged, the RMS error history."""

    model: CalibratedKinematics
    iterations: int
    converged: bool
    rms_history: tuple[float, ...]
    rank: int


def pose_errors(model: CalibratedKinematics, meas: Measurements, use_residual: bool = False) -> np.ndarray:
    """(k, 6) twists y_i = log(T'_i T(q_i)^-1) for the model's POE (or full) pose."""
    if use_residual:
        model_poses = model.poses(meas.q_rad, meas.payload_kg)
    else:
        model_poses = [model.poe_pose(q) for q in meas.q_rad]
    return np.stack([log6(tm @ np.linalg.inv(t)) for tm, t in zip(meas.poses, model_poses)])


def regressor(model: CalibratedKinematics, q: np.ndarray, frames: np.ndarray) -> np.ndarray:
    """(6, 6 len(frames)) block row [Ad(B_i)] mapping frame perturbations to the pose error."""
    b, _ = model.frames(q)
    return np.hstack([adjoint(b[i]) for i in frames])


def identify(model: CalibratedKinematics, meas: Measurements, *, frames: str = "all",
             damping: float = 0.0, max_iterations: int = 50, tol: float = 1e-10) -> Identification:
    """Fit the frame transforms of ``model`` to ``meas``.

    frames: "all" (full POE, 6(n+1) parameters) or "base-tool" (only P_1 and P_{n+1}).
    damping: lambda of the damped least-squares step (0: pseudo-inverse step).
    Stops when the step's norm is below ``tol`` or after ``max_iterations``.
    """
    if frames not in ("all", "base-tool"):
        raise ValueError(f"frames: expected 'all' or 'base-tool', got {frames!r}")
    n = model.n_joints
    chosen = np.arange(n + 1) if frames == "all" else np.array([0, n])
    placements = model.placements.copy()
    current = model
    history = [_rms(pose_errors(current, meas))]
    converged, rank, it = False, 0, 0
    to_tool = [_at_point(t[:3, 3]) for t in meas.poses]
    for it in range(1, max_iterations + 1):
        y = np.concatenate([m @ e for m, e in zip(to_tool, pose_errors(current, meas))])
        a = np.vstack([m @ regressor(current, q, chosen) for m, q in zip(to_tool, meas.q_rad)])
        with threadpool_limits(1):  # small matrices: threads only contend on a busy machine
            x, rank = _step(a, y, damping)
        for block, i in enumerate(chosen):
            placements[i] = placements[i] @ exp6(x[6 * block: 6 * block + 6])
        current = current.with_frame_params(np.stack([log6(p) for p in placements]))
        history.append(_rms(pose_errors(current, meas)))
        if np.linalg.norm(x) < tol:
            converged = True
            break
    return Identification(model=current, iterations=it, converged=bool(converged),
                          rms_history=tuple(history), rank=int(rank))


def _at_point(p: np.ndarray) -> np.ndarray:
    """(6, 6) map of a base-frame twist (v, w) to (velocity of the point p, w)."""
    m = np.eye(6)
    m[:3, 3:] = -np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]])
    return m


def _step(a: np.ndarray, y: np.ndarray, damping: float) -> tuple[np.ndarray, int]:
    u, s, vt = np.linalg.svd(a, full_matrices=False)
    keep = s > s[0] * 1e-10
    if damping > 0:
        # damped least squares: x = V diag(s / (s^2 + lambda)) U^T y
        gain = np.where(keep, s / (s * s + damping), 0.0)
    else:
        gain = np.where(keep, 1.0 / np.where(keep, s, 1.0), 0.0)
    return vt.T @ (gain * (u.T @ y)), int(keep.sum())


def _rms(errors: np.ndarray) -> float:
    return float(np.sqrt(np.mean(errors ** 2)))
