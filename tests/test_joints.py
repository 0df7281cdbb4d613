"""The joint-space results a platform hands its exporters: JointCycle and the R8 conformance rule."""

from dataclasses import dataclass

import numpy as np
import pytest

from vcpp import testing
from vcpp.stages import JointCycle, Leg, Route


@dataclass
class Limits:
    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray


@dataclass
class LinearCycle:
    """home -> each configuration -> home at constant speed, 1 s per move, dwelling ``inspection_s``."""

    configurations: np.ndarray
    home: np.ndarray
    inspection_s: float = 0.5
    joint_names: tuple = ("j1", "j2")
    back_home: bool = True

    @property
    def limits(self):
        ones = np.ones(len(self.home))
        return Limits(ones, ones, ones)

    @property
    def stops(self):
        end = self.home if self.back_home else self.home + 0.1
        return np.vstack([self.home, self.configurations, end])

    @property
    def scan_times_s(self):
        return np.array([1.0 + k * (1.0 + self.inspection_s) for k in range(len(self.configurations))])

    @property
    def duration_s(self):
        return len(self.configurations) * (1.0 + self.inspection_s) + 1.0

    def sample(self, rate_hz, knots=False, stamp_ns=False):
        t = np.append(np.arange(0.0, self.duration_s, 1.0 / rate_hz), self.duration_s)
        marks = np.concatenate([[0.0], *[[s, s + self.inspection_s] for s in self.scan_times_s], [self.duration_s]])
        values = np.vstack([self.home, np.repeat(self.configurations, 2, axis=0), self.stops[-1]])
        q = np.column_stack([np.interp(t, marks, values[:, j]) for j in range(values.shape[1])])
        return t, q, np.zeros_like(q), np.zeros_like(q)


def route_with(cycle):
    k = len(cycle.configurations)
    legs = tuple(Leg(points_m=np.zeros((2, 3)), duration_s=1.0) for _ in range(k + 1))
    poses = np.repeat(np.eye(4)[None], k, axis=0)
    return Route(order=np.arange(k), legs=legs, home_m=np.zeros(3), travel_s=k + 1.0, inspection_s=k * 0.5,
                 joint_cycle=JointCycle(trajectory=cycle, scan_poses=poses, cell_json={}))


class Platform:
    name = "demo"


def test_a_joint_cycle_needs_one_scan_pose_per_configuration():
    cycle = LinearCycle(configurations=np.array([[0.5, 0.2], [0.1, -0.4]]), home=np.zeros(2))
    with pytest.raises(ValueError, match=r"scan_poses: expected \(2, 4, 4\)"):
        JointCycle(trajectory=cycle, scan_poses=np.eye(4)[None], cell_json={})


def test_r8_accepts_a_cycle_that_returns_home():
    cycle = LinearCycle(configurations=np.array([[0.5, 0.2], [0.1, -0.4]]), home=np.zeros(2))
    testing.check_joint_cycle(Platform, route_with(cycle))


def test_r8_refuses_a_cycle_that_ends_away_from_home():
    cycle = LinearCycle(configurations=np.array([[0.5, 0.2]]), home=np.zeros(2), back_home=False)
    with pytest.raises(testing.ConformanceError, match=r"R8.5 \[demo\]"):
        testing.check_joint_cycle(Platform, route_with(cycle))


def test_r8_refuses_configurations_of_the_wrong_width():
    cycle = LinearCycle(configurations=np.array([[0.5, 0.2]]), home=np.zeros(2), joint_names=("j1", "j2", "j3"))
    with pytest.raises(testing.ConformanceError, match=r"R8.1"):
        testing.check_joint_cycle(Platform, route_with(cycle))
