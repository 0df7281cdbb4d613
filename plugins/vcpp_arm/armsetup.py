"""Everything the `arm` platform builds once per scene: arm, cell, collision checker, IK, planner."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from vcpp.errors import StageError
from vcpp.model.scene import Scene
from vcpp.stages import JointCycle, StageContext

from .cellscene import base_pose, cell_from_scene, turntable_for
from .collision import Cell, CollisionChecker
from .configs import ClusterRule
from .ik import ArmIK
from .motion import MotionPlanner
from .robot import DEFAULT_URDF, Arm, homogeneous, load_arm, rpy_matrix
from .timing import Limits

BUNDLED_HOME_DEG = (0.0, 0.0, 0.0, 0.0, 30.0, 0.0)


@dataclass(eq=False)
class ArmSetup:
    arm: Arm
    cell: Cell
    checker: CollisionChecker
    ik: ArmIK
    limits: Limits
    planner: MotionPlanner
    home: np.ndarray
    rule: ClusterRule
    rng: np.random.Generator
    world_base: np.ndarray
    options: object
    with_context: bool
    motion_cache: dict = field(default_factory=dict)

    def world_to_base(self, position_m: np.ndarray, rotation: np.ndarray) -> np.ndarray:
        """(4, 4) viewpoint pose in the robot base frame."""
        return np.linalg.solve(self.world_base, homogeneous(rotation, position_m))

    def sensor_world(self, q: np.ndarray) -> np.ndarray:
        """(4, 4) sensor pose in the scene frame (relative to the part when it turns), by the
        model the IK solved with (the calibrated one when the platform has a calibration)."""
        q = self.arm.full(q)
        return self.world_base @ self.arm.sensor_pose_in_part(q, self.ik.flange_model(q[: self.arm.n_arm]))

    def admissible(self, positions_m: np.ndarray) -> np.ndarray:
        """Above the floor, outside the table, and within the stretched reach (for some turntable angle)."""
        p = (np.linalg.inv(self.world_base) @ np.c_[positions_m, np.ones(len(positions_m))].T).T[:, :3]
        ok = np.ones(len(p), bool)
        c = self.cell
        if c.ground_z_m is not None:
            ok &= p[:, 2] > c.ground_z_m + self.checker.margin_m
        if c.table_radius_m > 0:
            r = np.linalg.norm(p[:, :2] - np.asarray(c.table_center_xy_m), axis=1)
            ok &= ~((r < c.table_radius_m + self.checker.margin_m) & (p[:, 2] < c.table_height_m + self.checker.margin_m))
        shoulder, reach = self.arm.shoulder_m(), self.arm.max_reach_m()
        angles = [0.0] if self.arm.turntable is None else np.linspace(-np.pi, np.pi, 36, endpoint=False)
        near = np.zeros(len(p), bool)
        for a in angles:
            q = (self.arm.turntable_pose(a) @ np.c_[p, np.ones(len(p))].T).T[:, :3]
            near |= np.linalg.norm(q - shoulder, axis=1) <= reach
        return ok & near

    def joint_cycle(self, cycle) -> JointCycle:
        """The timed cycle with the sensor poses it reaches and the cell, for the Route."""
        from .cellfile import describe_cell

        return JointCycle(trajectory=cycle, scan_poses=np.array([self.sensor_world(q) for q in cycle.configurations]).reshape(-1, 4, 4),
                          cell_json=describe_cell(self))

    def platform_section(self, cycle) -> dict:
        """What plan.json's platform section records about the cycle and how it was found."""
        return {"cycle_s": cycle.duration_s, "joint_names": list(self.arm.joint_names), "home": self.home.tolist(),
                "configurations": cycle.configurations.tolist(), "scan_times_s": cycle.scan_times_s.tolist(),
                "ik": "analytic" if self.ik.analytic else "numeric", "motions": dict(self.planner.stats),
                "collision_queries": self.checker.queries}


def build_setup(scene: Scene, o, ctx: StageContext | None) -> ArmSetup:
    """Load the robot, place the cell, check the home pose (every error names the option)."""
    resolve = (lambda s: ctx.resolve(s)) if ctx is not None else (lambda s: Path(s).expanduser())
    world_base = base_pose(o.base_xyz_m, o.base_yaw_deg)
    cell = cell_from_scene(scene, world_base, o.sensor_box_m, tuple(o.sensor_box_center_m) or None)
    table = turntable_for(cell, limit_deg=o.turntable_limit_deg, velocity_rad_s=o.turntable_speed_rad_s,
                          acceleration_rad_s2=o.turntable_acceleration_rad_s2,
                          jerk_rad_s3=o.turntable_jerk_rad_s3) if o.turntable else None
    tool = homogeneous(rpy_matrix(np.deg2rad(o.tool_rpy_deg)), np.asarray(o.tool_xyz_m, float))
    urdf = resolve(o.urdf) if o.urdf else DEFAULT_URDF
    arm = load_arm(urdf, flange_frame=o.flange_frame, tool=tool, acceleration_rad_s2=o.acceleration_rad_s2,
                   jerk_rad_s3=o.jerk_rad_s3, turntable=table)
    scale = o.velocity_scale
    limits = Limits(velocity=arm.velocity_rad_s * scale, acceleration=arm.acceleration_rad_s2 * scale,
                    jerk=arm.jerk_rad_s3 * scale)
    checker = CollisionChecker(arm, cell, margin_m=o.margin_m, self_margin_m=o.self_margin_m)
    home = _home(arm, o, urdf == DEFAULT_URDF)
    if not checker.free(home):
        pairs = ", ".join(f"{a}/{b}" for a, b in checker.colliding_pairs(home)[:3])
        raise StageError(f"platform.home_deg: the home pose collides ({pairs})")
    rng = ctx.child_rng() if ctx is not None else np.random.default_rng(0)
    ik = ArmIK(arm, restarts=o.ik_restarts, force_numeric=o.ik == "numeric",
               calibration=resolve(o.calibration) if o.calibration else None, payload_kg=o.payload_kg)
    planner = MotionPlanner(checker, limits, rng, step_rad=np.deg2rad(o.check_step_deg),
                            rrt_timeout_s=o.rrt_timeout_s)
    rule = ClusterRule(cluster_size=o.cluster_size, equal_clusters=o.equal_clusters,
                       roll_step_deg=o.roll_step_deg, angle_samples=o.angle_samples,
                       ik_per_angle=o.ik_per_angle)
    return ArmSetup(arm=arm, cell=cell, checker=checker, ik=ik, limits=limits, planner=planner, home=home,
                    rule=rule, rng=rng, world_base=world_base, options=o, with_context=ctx is not None)


def _home(arm: Arm, o, bundled: bool) -> np.ndarray:
    values = o.home_deg or (BUNDLED_HOME_DEG if bundled else (0.0,) * arm.n_arm)
    if len(values) not in (arm.n_arm, arm.model.nq):
        raise StageError(f"platform.home_deg: the arm has {arm.n_arm} joints"
                         f"{' (+1 turntable)' if arm.turntable else ''}, got {len(values)} values")
    home = arm.full(np.deg2rad(np.asarray(values, float)))
    if not arm.within_limits(home):
        raise StageError(f"platform.home_deg: {list(values)} is outside the joint limits")
    return home
