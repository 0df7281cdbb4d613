"""Rolled viewpoints: visibility, travel and route use the pose the arm actually holds."""
from pathlib import Path

import numpy as np
import pytest

from vcpp import testing
from vcpp.model.mission import load_mission
from vcpp.model.viewpoints import Viewpoints
from vcpp.pipeline import run
from vcpp.plugins import load_plugins
from vcpp.stages import StageContext, visibility_matrix
from vcpp_arm.platform import _key
from vcpp_arm.robot import rot_z

MISSION = Path(__file__).resolve().parents[3] / "missions" / "40_arm_fixed_table.toml"


@pytest.fixture(scope="module")
def plugins():
    return load_plugins()


@pytest.fixture(scope="module")
def small(plugins):
    return testing.problem_from_mission(MISSION, plugins.registries)


def _held(small):
    """The sensor poses of each candidate's first configuration (forward kinematics)."""
    ctx = StageContext(mission_dir=MISSION.parent, rng=np.random.default_rng(0))
    platform = small.platform
    clusters = platform.clusters(small.scene, small.candidates, ctx)
    poses = [platform._setup.sensor_world(c[0]) for c in clusters]
    return Viewpoints(positions_m=np.array([p[:3, 3] for p in poses]), rotations=np.array([p[:3, :3] for p in poses]))


def _pinhole(plugins, small, vps):
    model = plugins.visibility_models.get("pinhole")()
    return visibility_matrix(model, small.scene, small.patches, small.camera, vps, testing.context()).toarray()


def test_rolled_views_get_the_visibility_of_the_rolled_pose(plugins, small):
    platform, cands = small.platform, small.candidates
    applied = np.degrees([platform._applied.get(_key(p, r), 0.0) for p, r in zip(cands.positions_m, cands.rotations)])
    quarter = np.flatnonzero(np.abs(np.mod(applied, 180.0) - 90.0) < 60.0 - 1e-6)  # 30..150 deg
    assert len(quarter) >= 1  # the mission has views only reachable rolled
    held = _held(small)
    assert np.allclose(held.positions_m, cands.positions_m, atol=1e-6)
    assert np.allclose(held.rotations, cands.rotations, atol=1e-6)  # candidate = the pose held
    assert np.array_equal(small.visibility.toarray(), _pinhole(plugins, small, held))
    sampled = Viewpoints(positions_m=cands.positions_m[quarter],
                         rotations=cands.rotations[quarter] @ np.array([rot_z(-np.radians(a)) for a in applied[quarter]]))
    unrolled = _pinhole(plugins, small, sampled)
    assert not np.array_equal(unrolled, small.visibility.toarray()[quarter])  # the old credit was wrong


def test_realising_again_keeps_poses_and_clusters(small):
    platform, cands = small.platform, small.candidates
    ctx = StageContext(mission_dir=MISSION.parent, rng=np.random.default_rng(0))
    again = platform.realise(small.scene, cands, ctx)
    assert np.array_equal(again.rotations, cands.rotations) and np.array_equal(again.positions_m, cands.positions_m)
    assert all(platform._clusters[_key(p, r)][1] == 0.0 for p, r in zip(cands.positions_m, cands.rotations))


def test_pipeline_route_scans_at_the_realised_candidates(plugins):
    plan = run(load_mission(MISSION), plugins)
    scans = plan.route.joint_cycle.scan_poses
    chosen = plan.candidates.subset(plan.route.order)
    assert np.allclose(scans[:, :3, :3], chosen.rotations, atol=1e-6)
    assert np.allclose(scans[:, :3, 3], chosen.positions_m, atol=1e-6)
    assert np.allclose(plan.route.platform_json["scan_roll_deg"], 0.0, atol=1e-6)
    assert len(plan.route.platform_json["sampled_roll_deg"]) == len(plan.route.order)
