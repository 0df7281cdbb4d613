"""arm_cell.json: the robot, tool, limits and collision world of a plan, so it can be re-checked."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import trimesh

from vcpp.errors import InputFileError

from .collision import Cell, CollisionChecker
from .robot import Turntable, load_arm
from .timing import Limits

CELL_FILE = "arm_cell.json"
URDF_COPY = "robot.urdf"
CALIBRATION_COPY = "arm_calibration.json"


def describe_cell(setup) -> dict:
    """JSON-able description of ``setup`` (an ArmSetup); meshes as convex-hull vertices/faces."""
    arm, cell, lim = setup.arm, setup.cell, setup.limits
    tt = arm.turntable
    return {
        "urdf": str(arm.urdf_path), "flange_frame": arm.flange_frame, "tool": arm.tool.tolist(),
        "world_base": setup.world_base.tolist(), "joint_names": list(arm.joint_names),
        "lower_rad": arm.lower_rad.tolist(), "upper_rad": arm.upper_rad.tolist(),
        "velocity_rad_s": lim.velocity.tolist(), "acceleration_rad_s2": lim.acceleration.tolist(),
        "jerk_rad_s3": lim.jerk.tolist(),
        "margin_m": setup.checker.margin_m, "self_margin_m": setup.options.self_margin_m,
        "check_step_rad": float(setup.planner.step_rad),
        "part": _hull(cell.part), "obstacles": [_hull(m) for m in cell.obstacles],
        "table": {"center_xy_m": list(cell.table_center_xy_m), "radius_m": cell.table_radius_m,
                  "height_m": cell.table_height_m},
        "calibration": None if setup.ik.calibration_path is None else str(setup.ik.calibration_path),
        "payload_kg": setup.ik.payload_kg,
        "ground_z_m": cell.ground_z_m, "sensor_box_m": list(cell.sensor_box_m),
        "sensor_box_center_m": None if cell.sensor_box_center_m is None else list(cell.sensor_box_center_m),
        "turntable": None if tt is None else {
            "axis_xy_m": list(tt.axis_xy_m), "top_z_m": tt.top_z_m, "limit_rad": tt.limit_rad,
            "velocity_rad_s": tt.velocity_rad_s, "acceleration_rad_s2": tt.acceleration_rad_s2,
            "jerk_rad_s3": tt.jerk_rad_s3},
    }


def write_cell(description: dict, out_dir: Path) -> list[Path]:
    """arm_cell.json plus copies of the URDF and of the calibration (the plan folder then stands
    alone)."""
    urdf_src = Path(description["urdf"])
    urdf_dst = out_dir / URDF_COPY
    urdf_dst.write_text(urdf_src.read_text())
    doc = dict(description, urdf=URDF_COPY)
    written = [urdf_dst]
    if description.get("calibration"):
        cal_dst = out_dir / CALIBRATION_COPY
        cal_dst.write_text(Path(description["calibration"]).read_text())
        doc["calibration"] = CALIBRATION_COPY
        written.append(cal_dst)
    path = out_dir / CELL_FILE
    path.write_text(json.dumps(doc, indent=1))
    return [path] + written


def read_kinematics(plan_dir: Path, checker: CollisionChecker, doc: dict):
    """The ArmIK (and so the flange model) the plan was made with: calibrated when the cell says so."""
    from .ik import ArmIK

    cal = doc.get("calibration")
    return ArmIK(checker.arm, calibration=Path(plan_dir) / cal if cal else None,
                 payload_kg=float(doc.get("payload_kg") or 0.0))


def read_cell(plan_dir: Path) -> tuple[CollisionChecker, Limits, dict]:
    """Rebuild the collision checker and limits from a plan folder's arm_cell.json."""
    path = plan_dir / CELL_FILE
    try:
        doc = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise InputFileError(f"{path}: cannot read the arm cell ({exc})") from None
    tt = doc["turntable"]
    table = None if tt is None else Turntable(
        axis_xy_m=tuple(tt["axis_xy_m"]), top_z_m=tt["top_z_m"], limit_rad=tt["limit_rad"],
        velocity_rad_s=tt["velocity_rad_s"], acceleration_rad_s2=tt["acceleration_rad_s2"],
        jerk_rad_s3=tt["jerk_rad_s3"])
    n_arm = len(doc["joint_names"]) - (1 if tt else 0)
    arm = load_arm(plan_dir / doc["urdf"], flange_frame=doc["flange_frame"], tool=np.array(doc["tool"]),
                   acceleration_rad_s2=tuple(doc["acceleration_rad_s2"][:n_arm]),
                   jerk_rad_s3=tuple(doc["jerk_rad_s3"][:n_arm]), turntable=table)
    cell = Cell(part=_mesh(doc["part"]), table_center_xy_m=tuple(doc["table"]["center_xy_m"]),
                table_radius_m=doc["table"]["radius_m"], table_height_m=doc["table"]["height_m"],
                obstacles=tuple(_mesh(m) for m in doc["obstacles"]), ground_z_m=doc["ground_z_m"],
                sensor_box_m=tuple(doc["sensor_box_m"]),
                sensor_box_center_m=_triple(doc.get("sensor_box_center_m")))
    checker = CollisionChecker(arm, cell, margin_m=doc["margin_m"], self_margin_m=doc["self_margin_m"])
    limits = Limits(velocity=np.array(doc["velocity_rad_s"]), acceleration=np.array(doc["acceleration_rad_s2"]),
                    jerk=np.array(doc["jerk_rad_s3"]))
    return checker, limits, doc


def _triple(values) -> tuple[float, float, float] | None:
    return None if values is None else tuple(float(v) for v in values)


def _hull(mesh: trimesh.Trimesh | None) -> dict | None:
    if mesh is None:
        return None
    hull = mesh.convex_hull
    return {"vertices": hull.vertices.tolist(), "faces": hull.faces.tolist()}


def _mesh(doc: dict | None) -> trimesh.Trimesh | None:
    if doc is None:
        return None
    return trimesh.Trimesh(np.array(doc["vertices"]), np.array(doc["faces"]), process=False)
