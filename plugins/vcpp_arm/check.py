"""The `arm-trajectory` checker: replays a plan's exported joint trajectory against its own cell."""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

from vcpp.errors import InputFileError
from vcpp.options import Options
from vcpp.stages import CheckReport, StageBase, StageContext

from .cellfile import CELL_FILE, read_cell
from .export import TRAJECTORY_JSON
from .replay import replay


class ArmTrajectoryChecker(StageBase):
    """Passes when no sample (nor the straight pieces between samples) collides and no joint
    exceeds its position, velocity, acceleration or jerk limit."""

    name: ClassVar[str] = "arm-trajectory"

    @staticmethod
    def conformance_subject(plan_dir: Path, tmp_path: Path) -> Path:
        """The conformance plan is a UAV's; judge a small arm cycle written here instead."""
        from .demo import write_demo_plan

        return write_demo_plan(tmp_path / "arm_demo")

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        step_deg: float = 1.0
        rel_tol: float = 1e-6

        def __post_init__(self) -> None:
            if self.step_deg <= 0 or self.rel_tol < 0:
                raise ValueError("step_deg must be positive and rel_tol >= 0")

    def check(self, subject: Path, plan_dir: Path | None, out_dir: Path, ctx: StageContext) -> CheckReport:
        subject = Path(subject)
        folder = subject.parent if subject.is_file() else subject
        if not (folder / CELL_FILE).is_file() and plan_dir is not None:
            folder = Path(plan_dir)  # the trajectory is judged against the plan's cell
        traj_path = subject if subject.is_file() else subject / TRAJECTORY_JSON
        try:
            doc = json.loads(traj_path.read_text())
        except (OSError, ValueError) as exc:
            raise InputFileError(f"{traj_path}: cannot read the joint trajectory ({exc})") from None
        checker, limits, _ = read_cell(folder)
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
        lines.append("PASS" if res.passed else "FAIL")
        metrics = {"samples": res.samples, "collision_checks": res.collision_checks,
                   "first_collision_s": res.first_collision_s,
                   "colliding_pairs": [list(p) for p in res.colliding_pairs],
                   "worst_ratio": res.worst_ratio,
                   "min_clearance_m": res.min_clearance_m, "min_clearance_s": res.min_clearance_s,
                   "min_clearance_pair": list(res.min_clearance_pair or ()), "violations": res.violations, "cycle_s": doc.get("cycle_s")}
        return CheckReport(checker=self.name, passed=res.passed, metrics=metrics, lines=tuple(lines))
