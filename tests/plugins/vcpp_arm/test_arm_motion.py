"""Pose-to-pose motions: straight when free, RRT-connect (OMPL) + shortcuts otherwise; all checked."""
import numpy as np
import pytest

from vcpp_arm.motion import MotionPlanner
from vcpp_arm.travel import ArmTravel


def test_free_straight_segment_is_used_as_is(checker, limits):
    planner = MotionPlanner(checker, limits, np.random.default_rng(0))
    qa = np.deg2rad([0, 0, 0, 0, 30, 0])
    qb = np.deg2rad([20, 10, -10, 0, 40, 0])
    path = planner.connect(qa, qb)
    assert path.shape == (2, 6) and planner.stats["straight"] == 1 and planner.stats["rrt"] == 0


def test_rrt_connect_path_is_valid_when_the_straight_one_collides(checker, limits, blocked_pair):
    qa, qb = blocked_pair
    planner = MotionPlanner(checker, limits, np.random.default_rng(1), step_rad=0.01)
    path = planner.connect(qa, qb)
    assert path is not None and planner.stats["rrt"] == 1
    assert np.allclose(path[0], qa) and np.allclose(path[-1], qb) and len(path) >= 3
    for a, b in zip(path[:-1], path[1:]):  # re-check densely, independently of the planner
        for t in np.linspace(0.0, 1.0, int(np.ceil(np.abs(b - a).max() / 0.005)) + 1):
            assert checker.free(a + t * (b - a))
    assert np.all(path >= checker.arm.lower_rad - 1e-9) and np.all(path <= checker.arm.upper_rad + 1e-9)


def test_shortcutting_never_lengthens_and_keeps_validity(checker, limits, blocked_pair):
    qa, qb = blocked_pair
    planner = MotionPlanner(checker, limits, np.random.default_rng(2), step_rad=0.01, shortcut_rounds=0)
    raw = planner.rrt_connect(qa, qb, seed=3)
    assert raw is not None and planner.valid(raw)
    short = planner.shortcut(raw, np.random.default_rng(4))
    assert len(short) <= len(raw) and planner.valid(short)
    assert planner.path_time_s(short) <= planner.path_time_s(raw) + 1e-9


def test_travel_model_is_lazy_cached_and_bounded(checker, limits, blocked_pair):
    qa, qb = blocked_pair
    home = np.deg2rad([0, 0, 0, 0, 30, 0])
    planner = MotionPlanner(checker, limits, np.random.default_rng(3), step_rad=0.01)
    travel = ArmTravel(np.array([qa, qb]), np.array([0, 1]), home, limits, planner)
    lb = travel.lower_bound_s(np.array([-1, 0, 1]), np.array([0, 1, -1]))
    assert travel.planned_pairs == 0  # lower bounds plan nothing
    exact = travel.travel_s(np.array([-1, 0, 1, 1]), np.array([0, 1, 0, 1]))
    assert travel.planned_pairs == 3  # (0,1) and (1,0) share one motion; (1,1) is free
    assert exact[3] == 0.0 and exact[1] == exact[2]
    assert exact[1] > lb[1] + 1e-6  # the detour costs more than the straight bound
    queries = checker.queries
    travel.travel_s(np.array([0, 1]), np.array([1, 0]))
    assert checker.queries == queries  # cached
    path = travel.path(1, 0)
    assert np.allclose(path[0], qb) and np.allclose(path[-1], qa)


def test_detours_are_timed_through_their_waypoints_when_that_stays_free(checker, limits, blocked_pair):
    from vcpp_arm.timing import plan_blended, plan_path, sample

    qa, qb = blocked_pair
    planner = MotionPlanner(checker, limits, np.random.default_rng(1), step_rad=0.01, shortcut_rounds=0)
    path = planner.rrt_connect(qa, qb, seed=1)
    assert path is not None and len(path) >= 3
    free = lambda a, b: checker.segment_free(a, b, 0.01)  # noqa: E731
    blended = plan_blended(path, limits, free)
    rest = plan_path(path, limits)
    timed = planner.timed(path)
    assert planner.path_time_s(path) == sum(s.duration_s for s in timed)
    assert sum(s.duration_s for s in timed) <= sum(s.duration_s for s in rest) + 1e-12
    if blended is not None:  # then it is continuous, within limits and collision-free
        end_v = [np.asarray(s.trajectory.at_time(s.duration_s)[1]) for s in blended[:-1]]
        start_v = [np.asarray(s.trajectory.at_time(0.0)[1]) for s in blended[1:]]
        assert all(np.allclose(a, b, atol=1e-9) for a, b in zip(end_v, start_v))
        t = np.linspace(0.0, blended[-1].start_s + blended[-1].duration_s, 3000)
        q, v, a = sample(blended, t, qa)
        assert np.all(np.abs(v) <= limits.velocity * (1 + 1e-6))
        assert np.all(np.abs(a) <= limits.acceleration * (1 + 1e-6))
        assert all(checker.free(x) for x in q[::10])
    assert plan_blended(path, limits, lambda a, b: False) is None  # refused when it would collide


def test_a_cycle_with_a_detour_replays_clean(checker, limits, blocked_pair):
    from vcpp_arm.replay import replay
    from vcpp_arm.trajectory import build_cycle

    qa, qb = blocked_pair
    home = np.deg2rad([0, 0, 0, 0, 30, 0])
    planner = MotionPlanner(checker, limits, np.random.default_rng(5), step_rad=0.01)
    travel = ArmTravel(np.array([qa, qb]), np.array([0, 1]), home, limits, planner)
    cycle = build_cycle(travel, np.array([0, 1]), checker.arm.joint_names, limits)
    assert planner.stats["rrt"] >= 1
    assert sum(cycle.leg_durations_s) == pytest.approx(float(travel.travel_s(np.array([-1, 0, 1]), np.array([0, 1, -1])).sum()))
    result = replay(checker, limits, *cycle.sample(200.0), step_rad=0.01)
    assert result.passed, (result.violations, result.first_collision_s)


def test_dense_bound_queries_match_the_pairwise_formula(checker, limits):
    from vcpp_arm.timing import segment_lower_bound_s

    rng = np.random.default_rng(4)
    nodes = rng.uniform(-2.0, 2.0, (30, 6))
    home = np.deg2rad([0, 0, 0, 0, 30, 0])
    travel = ArmTravel(nodes, np.arange(30), home, limits, MotionPlanner(checker, limits, rng))
    a, b = rng.integers(-1, 30, 500), rng.integers(-1, 30, 500)
    every = np.vstack([nodes, home])
    direct = segment_lower_bound_s(every[a], every[b], limits)
    assert np.array_equal(travel.lower_bound_s(a, b), direct)  # the cached all-pairs table
    assert travel.all_bounds_s().shape == (31, 31)
    assert np.array_equal(travel.lower_bound_s(a[:3], b[:3]), direct[:3])


def test_a_motion_depends_only_on_its_ends_not_on_what_ran_before(checker, limits, blocked_pair):
    """OMPL's generator is process-wide: re-seeded per pair, an RRT-connect motion is the same
    whether or not other motions were planned first in the process."""
    qa, qb = blocked_pair
    first = MotionPlanner(checker, limits, np.random.default_rng(7), step_rad=0.01).connect(qa, qb)
    other = MotionPlanner(checker, limits, np.random.default_rng(8), step_rad=0.01)
    assert other.connect(qb, qa) is not None and other.stats["rrt"] == 1  # OMPL used in between
    again = MotionPlanner(checker, limits, np.random.default_rng(7), step_rad=0.01)
    assert np.array_equal(again.connect(qa, qb), first) and again.stats["timeouts"] == 0


def test_blended_timing_that_backs_up_past_a_joint_limit_is_refused():
    """ruckig may back a joint up to gain speed for a through-velocity: the exact extrema are
    checked (turntable tours of mission 41 left the +-180 deg limit by 0.41 rad this way)."""
    from vcpp_arm.timing import Limits, plan_blended, time_path

    lim = Limits(velocity=np.array([6.98]), acceleration=np.array([10.0]), jerk=np.array([100.0]))
    path = np.array([[0.0], [0.3], [0.6]])
    free = lambda a, b: True  # noqa: E731
    loose = plan_blended(path, lim, free)
    assert loose is not None and loose[0].trajectory.position_extrema[0].min < -0.1  # it does back up
    assert plan_blended(path, lim, free, lower=np.array([-0.1]), upper=np.array([1.0])) is None
    rest = time_path(path, lim, free, lower=np.array([-0.1]), upper=np.array([1.0]))
    assert all(s.trajectory.position_extrema[0].min >= -1e-12 for s in rest)
