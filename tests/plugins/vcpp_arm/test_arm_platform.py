"""The `arm` platform: filter, clusters (fixed and turntable), routes whose scans happen at the viewpoints."""
import numpy as np
import pytest

from vcpp.errors import MissionError, StageError
from vcpp.model.viewpoints import Viewpoints
from vcpp.options import parse_options
from vcpp.stages import Selection, StageContext
from vcpp_arm.configs import roll_sequence_rad
from vcpp_arm.demo import demo_route
from vcpp_arm.platform import ArmPlatform
from vcpp_arm.timing import sample


@pytest.fixture(scope="module")
def fixed():
    return demo_route()


@pytest.fixture(scope="module")
def turning():
    return demo_route({"turntable": True, "cluster_size": 3, "tool_rpy_deg": [0, -30, 0]}, seed=1)


def _scan_poses(platform, route):
    setup = platform._setup
    cycle = route.joint_cycle.trajectory
    return [setup.sensor_world(q) for q in cycle.configurations], cycle


def test_fixed_route_scans_exactly_at_the_viewpoints(fixed):
    platform, scene, cands, route = fixed
    assert len(cands) == 4 and sorted(route.order.tolist()) == [0, 1, 2, 3]
    assert len(route.legs) == 5
    poses, cycle = _scan_poses(platform, route)
    for k, cand in enumerate(route.order):
        assert np.allclose(poses[k][:3, 3], cands.positions_m[cand], atol=1e-6)
        assert np.allclose(poses[k][:3, 2], cands.directions[cand], atol=1e-6)  # same optical axis
        assert np.allclose(route.legs[k].points_m[-1], cands.positions_m[cand], atol=1e-6)
        # the trajectory is at that configuration, at rest, when the scan triggers
        ts = cycle.scan_times_s[k]
        q, v, _ = sample(list(cycle.segments), np.array([ts, ts + 0.5 * cycle.inspection_s]), cycle.home)
        assert np.allclose(q, cycle.configurations[k], atol=1e-9) and np.allclose(v, 0, atol=1e-9)
    assert np.allclose(route.platform_json["scan_roll_deg"], 0.0, atol=1e-6)  # realised: no further roll
    rolls = np.mod(np.round(route.platform_json["sampled_roll_deg"], 6), 180.0)
    assert np.all((rolls < 1e-6) | (rolls > 180 - 1e-6) | (np.mod(rolls, 30.0) < 1e-6))  # 30-deg steps
    assert route.travel_s == pytest.approx(sum(leg.duration_s for leg in route.legs))
    assert cycle.duration_s == pytest.approx(route.total_s)
    assert route.inspection_s == pytest.approx(4.0)


def test_turntable_clusters_are_equal_sized_and_reproduce_the_view_in_the_part_frame(turning):
    platform, scene, cands, route = turning
    clusters = platform.clusters(scene, cands, StageContext(mission_dir=".", rng=np.random.default_rng(0)))
    assert len(cands) >= 3 and all(len(c) == 3 for c in clusters)
    setup = platform._setup
    for cand, cluster in enumerate(clusters):
        assert len(np.unique(cluster[:, 6])) == 3  # three different table angles
        for q in cluster:
            pose = setup.sensor_world(q)
            assert np.allclose(pose[:3, 3], cands.positions_m[cand], atol=1e-6)
            assert np.allclose(pose[:3, 2], cands.directions[cand], atol=1e-6)
            assert setup.checker.free(q)
    assert route.nodes is not None
    owners = np.asarray(route.joint_cycle.trajectory.configurations)
    assert owners.shape == (len(route.order), 7)


def test_filter_drops_unreachable_and_colliding_views(fixed):
    platform, scene, cands, _ = fixed
    ctx = StageContext(mission_dir=".", rng=np.random.default_rng(0))
    centre = scene.target.bounds.mean(axis=0)
    far = Viewpoints.looking(np.array([[4.0, 0.0, 1.0]]), np.array([[-1.0, 0.0, 0.0]]))
    inside = Viewpoints.looking(centre[None], np.array([[0.0, 0.0, -1.0]]))
    both = Viewpoints.concat([cands.subset([0]), far, inside])
    assert platform.filter(scene, both, ctx).tolist() == [True, False, False]
    assert platform.admissible(scene, both.positions_m).tolist() == [True, False, True]


def test_roll_sequence_tries_the_same_footprint_first():
    rolls = np.degrees(roll_sequence_rad(30.0))
    assert rolls[:2].tolist() == [0.0, 180.0]
    assert len(rolls) == 12 and len(np.unique(np.round(np.mod(rolls, 360), 6))) == 12


def test_bad_options_and_colliding_home_are_reported():
    with pytest.raises(MissionError, match="velocity_scale"):
        parse_options(ArmPlatform.Options, {"velocity_scale": 2.0}, "platform")
    with pytest.raises(MissionError, match="cluster_size"):
        parse_options(ArmPlatform.Options, {"cluster_size": 0}, "platform")
    with pytest.raises(StageError, match="home_deg"):
        demo_route({"home_deg": [0, 70, 0, 0, 0, 0]})  # leaning onto the table
    with pytest.raises(StageError, match="home_deg"):
        demo_route({"home_deg": [0, 0, 0]})


def test_ordered_selection_without_nodes_gets_the_best_configuration_per_cluster(turning):
    platform, scene, cands, _ = turning
    ctx = StageContext(mission_dir=".", rng=np.random.default_rng(0))
    travel = platform.travel_model(scene, cands, ctx)
    order = np.arange(len(cands))[::-1]
    route = platform.route(scene, cands, Selection(chosen=order, status="heuristic", ordered=True), travel, ctx)
    assert route.order.tolist() == order.tolist()
    assert np.array_equal(travel.node_candidate[route.nodes], order)
    # the chosen nodes are the cheapest chain through the fixed order (checked by brute force)
    from itertools import product

    from vcpp.stages import tour_time_s

    groups = [np.flatnonzero(travel.node_candidate == c) for c in order]
    best = min(tour_time_s(travel, np.array(p), exact=False) for p in product(*groups))
    assert tour_time_s(travel, route.nodes, exact=False) == pytest.approx(best)
