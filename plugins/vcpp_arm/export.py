"""The `arm-trajectory` exporter: the timed joint trajectory as CSV, JSON and ROS JointTrajectory YAML."""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

from vcpp.atomic import atomic_open
from vcpp.errors import UnsafePlanError
from vcpp.model.plan import Plan
from vcpp.options import Annotated, Gt, Options
from vcpp.stages import ExportProblem, StageBase, StageContext
from vcpp.planfile import viewpoint_id

from .cellfile import write_cell
from .interpolation import CONTROLLER_RATE_HZ, worst_ratios

TRAJECTORY_JSON = "joint_trajectory.json"
TRAJECTORY_CSV = "joint_trajectory.csv"
TRAJECTORY_YAML = "joint_trajectory.yaml"
TRIGGERS_CSV = "scan_triggers.csv"


class ArmTrajectoryExporter(StageBase):
    """Samples the cycle at ``rate_hz`` (the ROS YAML at ``ros_rate_hz``), plus every switch of a
    joint's jerk, so that a controller interpolating the points by cubic (positions + velocities)
    or quintic (+ accelerations) polynomials at any rate reproduces the motion and its limits
    (re-checked at ``CONTROLLER_RATE_HZ`` = 1 kHz before writing, exactly up to float64 rounding;
    the result is in the JSON, whose ``jerk_allowance`` says how exactly jerk could be checked: not
    at all on a ~12 us span between jerk switches, see interpolation.py);
    writes joint_trajectory.{csv,json,yaml}, scan_triggers.csv, arm_cell.json and robot.urdf."""

    name: ClassVar[str] = "arm-trajectory"
    # conformance runs exporters on this mission's plan (a UAV plan has no joint trajectory)
    conformance_mission: ClassVar[Path] = Path(__file__).resolve().parents[2] / "missions" / "40_arm_fixed_table.toml"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        rate_hz: Annotated[float, Gt(0)] = 100.0
        """sample rate of joint_trajectory.csv/.json (every jerk switch is added as well)"""
        ros_rate_hz: Annotated[float, Gt(0)] = 20.0
        """sample rate of the ROS joint_trajectory.yaml (every jerk switch is added as well)"""

    def export(self, problem: ExportProblem, ctx: StageContext) -> list[Path]:
        plan, out_dir = problem.plan, problem.out_dir
        if plan.route.joint_cycle is None:
            raise UnsafePlanError("arm-trajectory: the plan has no joint trajectory (use platform 'arm')")
        return write_trajectory_files(plan.route, out_dir, self.options.rate_hz, self.options.ros_rate_hz,
                                      covered_ratio=plan.coverage.covered_ratio)


def write_trajectory_files(route, out_dir: Path, rate_hz: float, ros_rate_hz: float,
                           covered_ratio: float | None = None) -> list[Path]:
    """The four trajectory files plus arm_cell.json and the URDF copy, for an arm Route."""
    cycle = route.joint_cycle.trajectory
    t, q, v, a = cycle.sample(rate_hz, knots=True)
    ros = cycle.sample(ros_rate_hz, knots=True, stamp_ns=True)
    names = list(cycle.joint_names)
    cell = route.joint_cycle.cell_json
    lower, upper = np.array(cell["lower_rad"]), np.array(cell["upper_rad"])
    checks = {"points": worst_ratios(t, q, v, a, lower, upper, cycle.limits),
              "ros_points": worst_ratios(*ros, lower, upper, cycle.limits, stamp_s=ROS_STAMP_S)}
    _refuse_violations(checks)
    doc = _document(route, cycle, rate_hz, t, q, v, a, covered_ratio)
    doc |= {"controller_rate_hz": CONTROLLER_RATE_HZ, "ros_rate_hz": ros_rate_hz, "interpolation_check": checks}
    files = [
        _write(out_dir / TRAJECTORY_CSV, _csv(names, t, q, v, a)),
        _write(out_dir / TRAJECTORY_JSON, json.dumps(doc)),
        _write(out_dir / TRAJECTORY_YAML, ros_yaml(names, *ros)),
        _write(out_dir / TRIGGERS_CSV, _triggers(route.order, cycle)),
    ]
    return files + write_cell(dict(cell), out_dir)


ROS_STAMP_S = 0.5e-9
"""A ROS time stamp holds whole nanoseconds: a jerk switch may sit up to this far inside a span."""


def _refuse_violations(checks: dict) -> None:
    """Refuse unless every interpolation holds every limit (exactly, up to ``float_allowance``)."""
    for points, methods in checks.items():
        for method, ratios in methods.items():
            if not ratios["held"]:
                worst = {k: r for k, r in ratios.items() if k != "held"}
                raise UnsafePlanError(f"arm-trajectory: {method} interpolation of the {points} at "
                                      f"{CONTROLLER_RATE_HZ:g} Hz exceeds limits: {worst}")


def ros_yaml(names: list[str], t: np.ndarray, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> str:
    """trajectory_msgs/JointTrajectory as YAML (what ``rostopic pub -f`` / ros2 accept)."""
    lines = [f"# points at every jerk switch: cubic or quintic interpolation at {CONTROLLER_RATE_HZ:g} Hz "
             "holds the limits", "header:", "  frame_id: base_link", "joint_names: [" + ", ".join(names) + "]", "points:"]
    for k in range(len(t)):
        secs = int(np.floor(t[k]))
        nsecs = int(round((t[k] - secs) * 1e9))
        if nsecs >= 1_000_000_000:
            secs, nsecs = secs + 1, nsecs - 1_000_000_000
        lines += [f"  - positions: [{_nums(q[k])}]", f"    velocities: [{_nums(v[k])}]",
                  f"    accelerations: [{_nums(a[k])}]", "    effort: []",
                  f"    time_from_start: {{sec: {secs}, nanosec: {nsecs}}}"]
    return "\n".join(lines) + "\n"


def _document(route, cycle, rate_hz, t, q, v, a, covered_ratio) -> dict:
    section = route.platform_json or {}  # plan.json's platform section: how the cycle was found
    return {"joint_names": list(cycle.joint_names), "rate_hz": rate_hz, "cycle_s": cycle.duration_s,
            "travel_s": route.travel_s, "inspection_s": route.inspection_s,
            "n_viewpoints": int(len(route.order)), "covered_ratio": covered_ratio,
            "scan_times_s": cycle.scan_times_s.tolist(), "dwell_s": cycle.inspection_s,
            "configurations": cycle.configurations.tolist(), "home": cycle.home.tolist(),
            "scan_poses": route.joint_cycle.scan_poses.tolist(), "scan_roll_deg": section.get("scan_roll_deg"),
            "candidates": np.asarray(route.order).tolist(),
            "time_s": t.tolist(), "positions": q.tolist(), "velocities": v.tolist(), "accelerations": a.tolist(),
            "motions": section.get("motions", {}), "ik": section.get("ik")}


def _csv(names, t, q, v, a) -> str:
    head = ["time_s"] + [f"{n}_rad" for n in names] + [f"{n}_rad_s" for n in names] + [f"{n}_rad_s2" for n in names]
    rows = [",".join(head)]
    for k in range(len(t)):
        rows.append(",".join(f"{x:.17g}" for x in np.concatenate([[t[k]], q[k], v[k], a[k]])))
    return "\n".join(rows) + "\n"


def _triggers(order, cycle) -> str:
    names = list(cycle.joint_names)
    rows = ["viewpoint,candidate,trigger_s,dwell_s," + ",".join(f"{n}_rad" for n in names)]
    for k, (cand, ts) in enumerate(zip(order, cycle.scan_times_s)):
        conf = ",".join(f"{x:.9g}" for x in cycle.configurations[k])
        rows.append(f"{viewpoint_id(k)},{int(cand)},{ts:.6f},{cycle.inspection_s:.6f},{conf}")
    return "\n".join(rows) + "\n"


def _nums(values) -> str:
    return ", ".join(f"{float(x):.17g}" for x in values)


def _write(path: Path, text: str) -> Path:
    with atomic_open(path) as fh:
        fh.write(text)
    return path
