"""The flown-time model: closed-form S-curves checked against Ruckig, stops, corners, landing."""

from __future__ import annotations

import numpy as np
import pytest
from ruckig import InputParameter, Result, Ruckig, Trajectory

from vcpp_multirotor.timing import ARDUCOPTER, Kinematics, Speeds, rest_to_rest_s

SPEEDS = Speeds(cruise_m_s=5.0, climb_m_s=2.5, descent_m_s=1.5, yaw_rate_deg_s=45.0)


def ruckig_s(length_m, v, a, j) -> float:
    """Time-optimal jerk-limited rest-to-rest duration from Ruckig (a second implementation)."""
    inp = InputParameter(1)
    inp.current_position, inp.target_position = [0.0], [length_m]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a], [j]
    traj = Trajectory(1)
    assert Ruckig(1).calculate(inp, traj) == Result.Working
    return traj.duration


@pytest.mark.parametrize("length_m", [0.3, 2.0, 8.0, 11.0, 22.4, 40.0, 200.0])
@pytest.mark.parametrize("v, a, j", [(5.0, 2.5, 1.0), (3.0, 2.5, 1.0), (10.0, 1.0, 5.0), (2.5, 1.0, 1.0)])
def test_rest_to_rest_matches_ruckig(length_m, v, a, j):
    t, ramp = rest_to_rest_s(length_m, v, a, j)
    assert t == pytest.approx(ruckig_s(length_m, v, a, j), rel=1e-6)
    assert 0 < ramp <= t / 2 + 1e-12


def test_a_straight_pass_through_costs_no_stop():
    k = Kinematics(speeds=SPEEDS, **ARDUCOPTER, stop_s=0.0)
    one = k.path_s(np.array([[0, 0, 10], [60, 0, 10]]))
    two = k.path_s(np.array([[0, 0, 10], [30, 0, 10], [60, 0, 10]]))
    stop = 2 * k.path_s(np.array([[0, 0, 10], [30, 0, 10]]))
    assert two == pytest.approx(one) and stop > one + 4.0


def test_vertical_moves_use_the_vertical_limits_and_wind_slows_horizontal_legs():
    k = Kinematics(speeds=SPEEDS, **ARDUCOPTER, stop_s=0.0)
    up = k.path_s(np.array([[0, 0, 0], [0, 0, 30]]))
    assert up == pytest.approx(rest_to_rest_s(30.0, 2.5, 1.0, 1.0)[0])
    windy = Kinematics(speeds=SPEEDS, **ARDUCOPTER, stop_s=0.0, wind_m_s=2.0)
    leg = np.array([[0, 0, 10], [100, 0, 10]])
    assert windy.path_s(leg) == pytest.approx(rest_to_rest_s(100.0, 3.0, 2.5, 1.0)[0])


def test_landing_is_fast_down_to_land_alt_low_then_slow():
    k = Kinematics(speeds=SPEEDS, **ARDUCOPTER, land_detect_s=1.0)
    assert k.landing_s(5.0, rtl=False) == pytest.approx(5.0 / 0.5 + 1.0)
    assert k.landing_s(5.0) == pytest.approx(5.0 + 5.0 / 0.5 + 1.0)
    high = k.landing_s(30.0, rtl=False)
    assert high == pytest.approx(rest_to_rest_s(20.0, 1.5, 1.0, 1.0)[0] + 10.0 / 0.5 + 1.0)


def test_turns_follow_the_yaw_rate_and_acceleration():
    k = Kinematics(speeds=SPEEDS, **ARDUCOPTER)
    assert k.turn_s(0.0) == 0.0
    assert k.turn_s(180.0) == pytest.approx(180.0 / 45.0 + 45.0 / 270.0)
    assert k.turn_s(1.0) == pytest.approx(2 * np.sqrt(1.0 / 270.0))
