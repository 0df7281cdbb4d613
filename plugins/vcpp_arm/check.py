"""The `arm-trajectory` checker: replays a plan's exported joint trajectory against its own cell."""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

from vcpp.errors import InputFileError
from vcpp.options import Annotated, Ge, Gt, Options
from vcpp.stages import CheckProblem, CheckReport, StageBase, StageContext

from .cellfile import CELL_FILE, read_cell
from .export import TRAJECTORY_JSON
from .replay import replay


class ArmTrajectoryChecker(StageBase):
    """Passes when no sample (nor the straight pieces between samples) collides, no joint
    exceeds its position, velocity, acceleration or jerk limit, and each scan configuration, put
    through the plan's own kinematics (the calibrated model when arm_cell.json names one),
    places the sensor on its viewpoint (plan.json) within ``pose_tol_mm`` / ``pose_tol_deg``."""

    name: ClassVar[str] = "arm-trajectory"

    @staticmethod
    def conformance_subject(plan_dir: Path, tmp_path: Path) -> Path:
        """The conformance plan is a UAV's; judge a small arm cycle written here instead."""
        from .demo import write_demo_plan

        return write_demo_plan(tmp_path / "arm_demo")

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        step_deg: Annotated[float, Gt(0)] = 1.0
        """joint-space step at which the straight pieces between samples are checked for collisions"""
        rel_tol: Annotated[float, Ge(0)] = 1e-6
        """share by which a velocity, acceleration or jerk may exceed its limit before it counts as a violation"""
        pose_tol_mm: Annotated[float, Gt(0)] = 0.1
        """farthest a scan configuration may place the sensor from its viewpoint's position"""
        pose_tol_deg: Annotated[float, Gt(0)] = 0.01
        """largest angle between the sensor's placed and planned orientation"""

    def check(self, problem: CheckProblem, ctx: StageContext) -> CheckReport:
        subject, plan_dir, out_dir = problem.subject, problem.plan_dir, problem.out_dir
        subject = Path(subject)
        folder = subject.parent if subject.is_file() else subject
        if not (folder / CELL_FILE).is_file() and plan_dir is not None:
            folder = Path(plan_dir)  # the trajectory is judged against the plan's cell
        traj_path = subject if subject.is_file() else subject / TRAJECTORY_JSON
        try:
            doc = json.loads(traj_path.read_text())
        except (OSError, ValueError) as exc:
            raise InputFileError(f"{traj_path}: cannot read the joint trajectory ({exc})") from None
        checker, limits, cell = read_cell(folder)
        arrays = [np.asarray(doc[k], float) for k in ("time_s", "positions", "velocities", "accelerations")]
        res = replay(checker, limits, *arrays, step_rad=math.radians(self.options.step_deg),
                     rel_tol=self.options.rel_tol)
        lines = [f"{res.samples} samples over {arrays[0][-1]:.3f} s, {res.collision_checks} collision checks"]
        if res.first_collision_s is not None:
            pairs = ", ".join(f"{a}/{b}" for a, b in res.colliding_pairs[:3])
            lines.append(f"COLLISION at t={res.first_collision_s:.4f} s ({pairs})")
        if res.min_clearance_m is not None:
            lines.append(f"closest approach {1000 * res.min_clearance_m:.1f} mm at t={res.min_clearance_s:.3f} s "
                         f"({'/'.join(res.min_clearance_pair)})")
        lines += [f"LIMIT {v}" for v in res.violations[:10]]
        poses = scan_pose_errors(folder, checker, cell, doc, arrays[0], arrays[1])
        pose_ok = True
        if poses is not None:
            mm, deg = poses["max_position_mm"], poses["max_rotation_deg"]
            pose_ok = mm <= self.options.pose_tol_mm and deg <= self.options.pose_tol_deg
            lines.append(f"scan poses vs {poses['against']} ({poses['model']} model): worst {mm:.4f} mm, "
                         f"{deg:.5f} deg{'' if pose_ok else ' -- TOO FAR'}")
        passed = res.passed and pose_ok
        lines.append("PASS" if passed else "FAIL")
        metrics = {"samples": res.samples, "collision_checks": res.collision_checks,
                   "first_collision_s": res.first_collision_s,
                   "colliding_pairs": [list(p) for p in res.colliding_pairs],
                   "worst_ratio": res.worst_ratio,
                   "min_clearance_m": res.min_clearance_m, "min_clearance_s": res.min_clearance_s,
                   "min_clearance_pair": list(res.min_clearance_pair or ()), "violations": res.violations, "cycle_s": doc.get("cycle_s"),
                   "scan_poses": poses}
        return CheckReport(checker=self.name, passed=passed, metrics=metrics, lines=tuple(lines))


def scan_pose_errors(folder: Path, checker, cell: dict, doc: dict, t: np.ndarray, q: np.ndarray) -> dict | None:
    """Worst position (mm) / rotation (deg) error of the sensor at each scan, by the cell's
    kinematics, against plan.json's viewpoints (else the trajectory's own scan_poses); also
    that the trajectory is at the scan configuration at each trigger time. None: nothing to compare."""
    from .cellfile import read_kinematics

    configs = np.asarray(doc.get("configurations") or [], float)
    if not len(configs):
        return None
    plan_file = Path(folder) / "plan.json"  # the plan beside the cell the trajectory is judged on
    if plan_file.is_file():
        rows = json.loads(plan_file.read_text())["viewpoints"]
        targets = [_pose(np.array(r["rotation"], float), np.array(r["position_m"], float)) for r in rows]
        against = "plan.json viewpoints"
    elif doc.get("scan_poses"):
        targets, against = [np.array(p, float) for p in doc["scan_poses"]], "recorded scan poses"
    else:
        return None
    if len(targets) != len(configs):
        raise InputFileError(f"{plan_file}: {len(targets)} viewpoints but {len(configs)} scan configurations")
    ik = read_kinematics(folder, checker, cell)
    arm, world = checker.arm, np.array(cell["world_base"], float)
    mm, deg = [], []
    for conf, target in zip(configs, targets):
        reached = world @ arm.sensor_pose_in_part(conf, ik.flange_model(conf[: arm.n_arm]))
        mm.append(1000.0 * float(np.linalg.norm(reached[:3, 3] - target[:3, 3])))
        cos = (np.trace(target[:3, :3].T @ reached[:3, :3]) - 1.0) / 2.0
        deg.append(float(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))))
    at_scan = np.array([[np.interp(ts, t, q[:, j]) for j in range(q.shape[1])] for ts in doc.get("scan_times_s", [])])
    off = float(np.abs(at_scan - configs).max()) if len(at_scan) == len(configs) else float("inf")
    if off > 1e-9:
        mm.append(float("inf"))  # the trajectory does not stop at the configuration it reports
    return {"against": against, "model": "calibrated" if ik.calibrated is not None else "nominal",
            "max_position_mm": max(mm), "max_rotation_deg": max(deg), "position_mm": mm, "rotation_deg": deg,
            "trajectory_off_rad": off}


def _pose(rotation: np.ndarray, position: np.ndarray) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3], out[:3, 3] = rotation, position
    return out
