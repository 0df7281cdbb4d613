"""A joint-space platform's timed cycle (an arm's), as its exporters and checkers read it from the Route."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Protocol

import numpy as np


class JointLimits(Protocol):
    """Per-joint limits, each (n,) in joint order."""

    velocity: np.ndarray  # rad/s
    acceleration: np.ndarray  # rad/s^2
    jerk: np.ndarray  # rad/s^3


class JointTrajectory(Protocol):
    """A timed joint-space motion home -> scan 1 -> ... -> scan k -> home on one clock. The
    platform plugin implements it (how it times the motion is its own); the core names what a
    reader may use.

    joint_names    : the n joints, in the order of every array (a turntable is a joint too)
    home           : (n,) rad, where the cycle starts and ends
    configurations : (k, n) rad, the configuration of each scan in visiting order
    scan_times_s   : (k,) when the robot, at rest in configuration i, triggers scan i
    inspection_s   : how long it dwells at each scan
    limits         : the limits the motion was timed with
    """

    joint_names: tuple[str, ...]
    home: np.ndarray
    configurations: np.ndarray
    scan_times_s: np.ndarray
    inspection_s: float
    limits: JointLimits

    @property
    def duration_s(self) -> float:
        """From leaving home to being back at rest there."""
        ...

    def sample(self, rate_hz: float, knots: bool = False, stamp_ns: bool = False
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Times (m,) and positions, velocities, accelerations (m, n) at ``rate_hz``, the end
        time included; ``knots`` adds every time a joint's jerk switches; ``stamp_ns`` rounds
        every time to whole nanoseconds before sampling (what a ROS stamp holds)."""
        ...


@dataclass(frozen=True, kw_only=True, eq=False)
class JointCycle:
    """What a joint-space platform's Route carries for its exporters and checkers.

    trajectory : the timed cycle (``JointTrajectory``)
    scan_poses : (k, 4, 4) the sensor pose in the scene frame reached at each scan, visiting
                 order (a viewpoint may have been rolled about its optical axis)
    cell_json  : the robot cell it was planned in (robot, tool, limits, collision world), a
                 JSON-ready document written beside the trajectory so the plan can be re-checked
    """

    trajectory: JointTrajectory
    scan_poses: np.ndarray
    cell_json: Mapping[str, Any]

    def __post_init__(self) -> None:
        poses = np.asarray(self.scan_poses, float)
        k = len(self.trajectory.configurations)
        if poses.shape != (k, 4, 4):
            raise ValueError(f"JointCycle.scan_poses: expected ({k}, 4, 4) (one per scan), got {poses.shape}")
        if len(self.trajectory.scan_times_s) != k:
            raise ValueError(f"JointCycle.trajectory: {len(self.trajectory.scan_times_s)} scan times for {k} configurations")
        object.__setattr__(self, "scan_poses", poses)
