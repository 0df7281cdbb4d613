"""From the pipeline's Scene (world ENU) to the robot-base-frame Cell the collision checker uses."""
from __future__ import annotations

import numpy as np
import trimesh

from vcpp.model.scene import Scene

from .collision import Cell
from .robot import Turntable, homogeneous, rot_z

def base_pose(xyz_m: tuple[float, float, float], yaw_deg: float) -> np.ndarray:
    """(4, 4) robot base in the world."""
    return homogeneous(rot_z(np.deg2rad(yaw_deg)), np.asarray(xyz_m, float))


def cell_from_scene(scene: Scene, world_base: np.ndarray, sensor_box_m: tuple[float, float, float],
                    sensor_box_center_m: tuple[float, float, float] | None = None) -> Cell:
    """Part = all targets; table = the scene's round table (else every obstacle as a hull)."""
    to_base = np.linalg.inv(world_base)
    part = scene.target.copy()
    part.apply_transform(to_base)
    table = scene.table
    obstacles = []
    for name, mesh in zip(_names(scene), scene.obstacles):
        if table is not None and name == "table":
            continue
        m = mesh.copy()
        m.apply_transform(to_base)
        obstacles.append(m)
    ground = None if scene.ground_z_m is None else scene.ground_z_m - world_base[2, 3]
    if table is None:
        return Cell(part=part, obstacles=tuple(obstacles), ground_z_m=ground, sensor_box_m=sensor_box_m,
                    sensor_box_center_m=sensor_box_center_m)
    centre = (to_base @ np.array([*table.center_xy_m, 0.0, 1.0]))[:2]
    return Cell(part=part, table_center_xy_m=(float(centre[0]), float(centre[1])),
                table_radius_m=table.radius_m, table_height_m=table.height_m - world_base[2, 3],
                obstacles=tuple(obstacles), ground_z_m=ground, sensor_box_m=sensor_box_m,
                    sensor_box_center_m=sensor_box_center_m)


def turntable_for(cell: Cell, *, limit_deg: float, velocity_rad_s: float, acceleration_rad_s2: float,
                  jerk_rad_s3: float) -> Turntable:
    """The turntable axis: the table's centre when known, else under the part's centre."""
    if cell.table_radius_m > 0:
        xy, top = cell.table_center_xy_m, cell.table_height_m
    else:
        lo, hi = cell.part.bounds
        xy, top = tuple((lo[:2] + hi[:2]) / 2), float(lo[2])
    return Turntable(axis_xy_m=(float(xy[0]), float(xy[1])), top_z_m=float(top),
                     limit_rad=float(np.deg2rad(limit_deg)), velocity_rad_s=velocity_rad_s,
                     acceleration_rad_s2=acceleration_rad_s2, jerk_rad_s3=jerk_rad_s3)


def _names(scene: Scene) -> list[str]:
    names = list(scene.obstacle_names)
    return names + [f"obstacle{i}" for i in range(len(names), len(scene.obstacles))]


def table_mesh(center_xy_m: tuple[float, float], radius_m: float, height_m: float) -> trimesh.Trimesh:
    cyl = trimesh.creation.cylinder(radius=radius_m, height=height_m, sections=48)
    cyl.apply_translation([center_xy_m[0], center_xy_m[1], height_m / 2.0])
    return cyl
