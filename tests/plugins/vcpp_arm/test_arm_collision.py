"""Collision model: known colliding and free configurations, the safety margin, self-collision pairs."""
import numpy as np
import trimesh

from vcpp_arm.ik import ArmIK
from vcpp_arm.robot import homogeneous

from vcpp_arm.collision import Cell, CollisionChecker

HOME = np.deg2rad([0, 0, 0, 0, 30, 0])
INTO_TABLE = np.array([0.0, 1.2, 0.0, 0.0, 0.0, 0.0])      # upper arm tipped forward onto the table


def test_home_is_free_and_leaning_into_the_table_collides(checker):
    assert checker.free(HOME)
    assert not checker.free(INTO_TABLE)
    pairs = checker.colliding_pairs(INTO_TABLE)
    assert ("link_3_0", "table") in pairs and ("link_3_0", "part") in pairs


def test_sensor_inside_the_part_is_detected(checker):
    # put the sensor centre 5 cm below the box's top face, looking down: IK, then collision
    pose = homogeneous(np.diag([1.0, -1.0, -1.0]), [0.9, 0.0, 0.95])
    sols = ArmIK(checker.arm).solve_sensor(pose, np.random.default_rng(0))
    assert len(sols) >= 1
    for q in sols:
        assert ("sensor_body", "part") in checker.colliding_pairs(q)


def test_margin_counts(cell_arm):
    # a free-standing cylinder placed just beside the forearm at home: 1 cm gap
    flange_x = cell_arm.flange_pose(HOME)[:3, 3]
    post = trimesh.creation.box(extents=(0.1, 0.1, 2.0))
    gap = 0.01
    post.apply_translation([0.6, 0.09 + 0.05 + gap, 1.0])  # forearm tube radius 0.09 along x at z 1.57
    cell = Cell(part=None, obstacles=(post,), ground_z_m=0.0)
    assert flange_x[2] > 1.5
    assert CollisionChecker(cell_arm, cell, margin_m=0.0).free(HOME)
    assert not CollisionChecker(cell_arm, cell, margin_m=0.02).free(HOME)


def test_self_collision_pairs_exclude_neighbours_and_catch_folding(checker):
    names = [(checker.geom.geometryObjects[p.first].name, checker.geom.geometryObjects[p.second].name)
             for p in checker.geom.collisionPairs]
    assert ("link_2_0", "link_3_0") not in names and ("link_5_0", "link_6_0") not in names
    assert ("link_2_0", "sensor_body") in names
    # turned away from the table, forearm down (joint 3 at +75 deg) and wrist folded back:
    # the scanner hits the upper arm, and nothing else is involved
    folded = np.array([1.57, 0.0, 1.3, 0.0, 2.0, 0.0])
    assert checker.colliding_pairs(folded) == [("link_2_0", "sensor_body")]


def test_segment_check_finds_a_collision_between_free_ends(checker, blocked_pair):
    qa, qb = blocked_pair
    assert checker.free(qa) and checker.free(qb)
    assert not checker.segment_free(qa, qb, step_rad=0.01)
    # and the colliding point is really on the segment
    hits = [t for t in np.linspace(0, 1, 401) if not checker.free(qa + t * (qb - qa))]
    assert hits and 0 < hits[0] < 1


def test_sensor_box_is_mounted_tilted_as_declared(checker):
    """The scanner box follows the tool's 30 deg tilt and offset: its long axis is the optical
    axis and its front face is at the optical origin, in the flange frame and in the world."""
    arm = checker.arm
    k = next(i for i, o in enumerate(checker.geom.geometryObjects) if o.name == "sensor_body")
    obj = checker.geom.geometryObjects[k]
    flange_placement = arm.model.frames[arm.flange_id].placement.homogeneous
    in_flange = np.linalg.inv(flange_placement) @ obj.placement.homogeneous
    tilt_deg = np.degrees(np.arccos(np.clip(in_flange[2, 2], -1, 1)))
    assert abs(tilt_deg - 30.0) < 1e-9
    sz = checker.cell.sensor_box_m[2]
    front = in_flange[:3, 3] + in_flange[:3, 2] * sz / 2
    assert np.allclose(front, arm.tool[:3, 3], atol=1e-12)
    q = np.array([0.2, 0.3, -0.2, 0.5, 0.9, -0.4])
    import pinocchio as pin

    pin.framesForwardKinematics(arm.model, checker.data, arm.full(q))
    pin.updateGeometryPlacements(arm.model, checker.data, checker.geom, checker.gdata)
    world_box = checker.gdata.oMg[k].homogeneous
    sensor = arm.sensor_pose(q)
    assert np.allclose(world_box[:3, :3], sensor[:3, :3], atol=1e-12)
    assert np.allclose(world_box[:3, 3], sensor[:3, 3] - sensor[:3, 2] * sz / 2, atol=1e-12)


def test_clearance_is_the_gap_to_the_nearest_obstacle(cell_arm):
    flange_x = cell_arm.flange_pose(HOME)[:3, 3]
    post = trimesh.creation.box(extents=(0.1, 0.1, 2.0))
    post.apply_translation([0.6, 0.09 + 0.05 + 0.03, 1.0])  # 3 cm beside the forearm tube
    cell = Cell(part=None, obstacles=(post,), ground_z_m=None)
    gap, pair = CollisionChecker(cell_arm, cell, margin_m=0.0).clearance(HOME)
    assert flange_x[2] > 1.5
    assert "obstacle_0" in pair
    assert 0.025 < gap < 0.0301
