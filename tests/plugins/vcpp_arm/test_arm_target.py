"""The `arm-cell` target describes its table as a typed Scene.table, which the arm's cell is built from."""
from pathlib import Path

import numpy as np

from vcpp.model.scene import RoundTable
from vcpp.options import parse_options
from vcpp.stages import StageContext
from vcpp_arm.cellscene import base_pose, cell_from_scene
from vcpp_arm.target import ArmCellTarget


def build(**options):
    target = ArmCellTarget(parse_options(ArmCellTarget.Options, {"size_m": [0.3, 0.4, 0.25], **options}, "target"))
    return target.build(StageContext(mission_dir=Path.cwd(), rng=np.random.default_rng(0)))


def test_the_scene_carries_the_table_and_a_summary_line():
    scene = build(table_xy_m=[1.0, 0.2], table_radius_m=0.35, table_height_m=0.6)
    assert scene.table == RoundTable(center_xy_m=(1.0, 0.2), radius_m=0.35, height_m=0.6)
    assert scene.summary.lines == ("arm cell: part 0.300 x 0.400 x 0.250 m (12 faces) on a round table of "
                                   "radius 0.35 m, top 0.6 m above the floor",)


def test_the_cell_takes_the_table_in_the_base_frame_and_leaves_its_mesh_out():
    scene = build(table_xy_m=[1.0, 0.2], table_radius_m=0.35, table_height_m=0.6)
    cell = cell_from_scene(scene, base_pose((0.1, 0.0, 0.05), 90.0), (0.1, 0.1, 0.1))
    # base at (0.1, 0, 0.05) turned 90 deg: world (1.0, 0.2) is (0.2, -0.9) in the base frame
    assert np.allclose(cell.table_center_xy_m, (0.2, -0.9))
    assert cell.table_radius_m == 0.35 and np.isclose(cell.table_height_m, 0.55)
    assert cell.obstacles == ()  # the table mesh is the cylinder, not an extra hull


def test_without_a_table_every_obstacle_is_kept():
    scene = build()
    bare = type(scene)(targets=scene.targets, obstacles=scene.obstacles, obstacle_names=scene.obstacle_names)
    cell = cell_from_scene(bare, base_pose((0.0, 0.0, 0.0), 0.0), (0.1, 0.1, 0.1))
    assert cell.table_radius_m == 0 and len(cell.obstacles) == 1
