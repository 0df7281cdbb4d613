"""The `arm` platform: a 6-axis arm (optionally with a turntable) realising viewpoints by IK clusters."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np

from vcpp.errors import InputFileError, StageError
from vcpp.model.scene import Scene
from vcpp.model.viewpoints import Viewpoints
from vcpp.options import Annotated, Check, Ge, Gt, Interval, Options
from vcpp.stages import Leg, Route, Selection, StageBase, StageContext, cluster_nodes

from .armsetup import ArmSetup, build_setup
from .configs import realise
from .ordering import order_and_pick, pick_nodes
from .robot import rot_z
from .trajectory import build_cycle
from .travel import ArmTravel


def is_empty_or_xyz(values: tuple) -> bool:
    return len(values) in (0, 3)


class ArmPlatform(StageBase):
    """IK + collision filter, configuration clusters, lazy motion-planned travel times, and the
    ruckig-timed cycle home -> viewpoints -> home (``Route.joint_cycle``)."""

    name: ClassVar[str] = "arm"
    # the shared conformance scene is a 12 x 16 x 9 m building around the origin: stand beside it
    conformance_options: ClassVar[dict] = {"tool_rpy_deg": [0.0, -30.0, 0.0]}
    # the shared box problem is a house the arm cannot reach: its own cell is used instead
    conformance_mission: ClassVar[Path] = Path(__file__).resolve().parents[2] / "missions" / "40_arm_fixed_table.toml"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        urdf: str = ""
        """URDF of the serial arm; a relative path starts at the mission file's folder (empty: the bundled ABB IRB 4600-60/2.05)"""
        flange_frame: str = "tool0"
        """URDF frame the tool is mounted on"""
        base_xyz_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
        """robot base position in the world (scene) frame"""
        base_yaw_deg: float = 0.0
        """robot base rotation about the vertical axis"""
        tool_xyz_m: tuple[float, float, float] = (0.0, 0.0, 0.26)
        """sensor (camera) centre in the flange frame"""
        tool_rpy_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
        """sensor orientation in the flange frame as roll, pitch, yaw"""
        sensor_box_m: tuple[Annotated[float, Ge(0)], Annotated[float, Ge(0)], Annotated[float, Ge(0)]] = (0.16, 0.10, 0.26)
        """sizes of the collision box around the sensor, in the sensor frame's x, y, z"""
        sensor_box_center_m: Annotated[tuple[float, ...], Check(is_empty_or_xyz, "empty or x, y, z")] = ()
        """centre of that box in the sensor frame (empty: behind the optics)"""
        home_deg: tuple[float, ...] = ()
        """joint angles where every cycle starts and ends (empty: (0, 0, 0, 0, 30, 0) for the bundled arm, else zeros)"""
        acceleration_rad_s2: tuple[Annotated[float, Gt(0)], ...] = ()
        """joint acceleration limits, one for all joints or one per joint (empty: 2 x each velocity limit)"""
        jerk_rad_s3: tuple[Annotated[float, Gt(0)], ...] = ()
        """joint jerk limits, one for all joints or one per joint (empty: 10 x each acceleration limit)"""
        velocity_scale: Annotated[float, Interval(gt=0, le=1)] = 1.0
        """share of the URDF's velocity (and the acceleration, jerk) limits the timed trajectory uses"""
        margin_m: Annotated[float, Ge(0)] = 0.02
        """least distance kept between the arm or sensor and the part, table and other obstacles"""
        self_margin_m: Annotated[float, Ge(0)] = 0.005
        """least distance kept between the arm's own links"""
        check_step_deg: Annotated[float, Gt(0)] = 1.0
        """joint-space step at which a motion is checked for collisions"""
        rrt_timeout_s: Annotated[float, Gt(0)] = 60.0
        """safety stop (s) for one RRT-connect attempt; its budget is 5000 iterations (motion.RRT_ITERATIONS), so a motion does not depend on load; an attempt stopped by this clock is counted in motions.timeouts"""
        ik: Literal["auto", "numeric"] = "auto"
        """inverse kinematics: analytic when the arm's geometry allows it ("auto"), or always numeric"""
        ik_restarts: Annotated[int, Ge(1)] = 16
        """random starts of the numeric IK per pose"""
        roll_step_deg: Annotated[float, Ge(0)] = 30.0
        """rotation about the optical axis tried when roll 0 has no collision-free IK (0 and 180 first; 0: only those two)"""
        cluster_size: Annotated[int, Ge(1)] = 1
        """configurations kept per viewpoint: joint vectors quickest from home (fixed table) or table angles (turntable)"""
        ik_per_angle: Annotated[int, Ge(1)] = 1
        """turntable: joint vectors kept per table angle"""
        equal_clusters: bool = True
        """drop viewpoints with fewer than cluster_size configurations"""
        turntable: bool = False
        """the table turns the part: a rotary axis under the table's centre joins the arm"""
        turntable_speed_rad_s: Annotated[float, Gt(0)] = 6.98
        """turntable velocity limit"""
        turntable_acceleration_rad_s2: Annotated[float, Gt(0)] = 10.0
        """turntable acceleration limit"""
        turntable_jerk_rad_s3: Annotated[float, Gt(0)] = 100.0
        """turntable jerk limit"""
        turntable_limit_deg: Annotated[float, Gt(0)] = 180.0
        """the turntable turns within plus or minus this angle"""
        angle_samples: Annotated[int, Ge(1)] = 24
        """turntable: table angles drawn per roll when looking for configurations"""
        inspection_s: Annotated[float, Ge(0)] = 1.0
        """time the arm holds still at each viewpoint for the measurement"""
        calibration: str = ""
        """calibration.json written by `vcpp calibrate`, used by the IK (empty: the nominal URDF kinematics)"""
        payload_kg: Annotated[float, Ge(0)] = 0.0
        """payload the calibration's GP residual is evaluated at"""

    def __init__(self, options=None):
        super().__init__(options)
        self._setup: ArmSetup | None = None
        self._scene_id: int | None = None
        self._clusters: dict[bytes, tuple[np.ndarray, float]] = {}  # pose -> (configurations, roll_rad)
        self._applied: dict[bytes, float] = {}  # realised pose -> roll applied to the sampled one

    # -- stage API --------------------------------------------------------------------------
    def prepare(self, scene: Scene, ctx: StageContext) -> None:
        self.setup(scene, ctx)  # the mission's relative URDF/calibration paths resolve here

    def admissible(self, scene: Scene, positions_m: np.ndarray) -> np.ndarray:
        # without prepare() (a caller outside the pipeline) paths resolve against the working
        # folder; a file found only relative to the mission is then checked by filter() instead
        points = np.asarray(positions_m, float).reshape(-1, 3)
        try:
            setup = self.setup(scene, None)
        except InputFileError:
            return np.ones(len(points), bool)
        return setup.admissible(points)

    def filter(self, scene: Scene, candidates: Viewpoints, ctx: StageContext) -> np.ndarray:
        return np.array([len(c) > 0 for c in self.clusters(scene, candidates, ctx)], bool)

    def realise(self, scene: Scene, candidates: Viewpoints, ctx: StageContext) -> Viewpoints:
        """The kept candidates with the roll about the optical axis their configurations use
        (registered under the rolled pose too, with roll 0, so later stages find them)."""
        keep = np.flatnonzero(self.filter(scene, candidates, ctx))
        kept = candidates.subset(keep)
        rotations = kept.rotations.copy()
        for i, (p, r) in enumerate(zip(kept.positions_m, kept.rotations)):
            configs, roll = self._clusters[_key(p, r)]
            if roll != 0.0:
                rotations[i] = r @ rot_z(roll)
                rolled = _key(p, rotations[i])
                self._clusters.setdefault(rolled, (configs, 0.0))
                self._applied[rolled] = self._applied.get(_key(p, r), 0.0) + roll
        return Viewpoints(positions_m=kept.positions_m.copy(), rotations=rotations)

    def travel_model(self, scene: Scene, candidates: Viewpoints, ctx: StageContext) -> ArmTravel:
        setup = self.setup(scene, ctx)
        clusters = self.clusters(scene, candidates, ctx)
        empty = [i for i, c in enumerate(clusters) if len(c) == 0]
        if empty:
            raise StageError(f"arm: candidate {empty[0]} has no collision-free configuration (run filter first)")
        nodes = np.vstack(clusters)
        owner = np.concatenate([np.full(len(c), i) for i, c in enumerate(clusters)])
        return ArmTravel(nodes, owner, setup.home, setup.limits, setup.planner,
                         inspection_s=self.options.inspection_s, cache=setup.motion_cache)

    def route(self, scene: Scene, candidates: Viewpoints, selection: Selection, travel: ArmTravel,
              ctx: StageContext) -> Route:
        setup = self.setup(scene, ctx)
        chosen = np.asarray(selection.chosen, int)
        if selection.ordered and selection.nodes is not None:
            order, nodes = chosen, np.asarray(selection.nodes, int)
        elif selection.ordered:
            groups = cluster_nodes(travel)
            order, nodes = chosen, pick_nodes(travel, [groups[int(c)] for c in chosen])
        else:
            order, nodes = order_and_pick(travel, chosen)
        bad = [int(c) for c, n in zip(order, nodes) if travel.node_candidate[n] != c]
        if bad:
            raise StageError(f"arm: the solver's node for candidate {bad[0]} belongs to another cluster")
        try:
            cycle = build_cycle(travel, nodes, setup.arm.joint_names, setup.limits)
        except RuntimeError as exc:
            raise StageError(f"arm: {exc}") from None
        legs = tuple(self._legs(setup, cycle))
        joint_cycle = setup.joint_cycle(cycle)
        section = setup.platform_section(cycle)
        # roll of the reached pose about the route's candidate (0 for realised candidates), and
        # the roll realise() applied to the sampled viewpoint before that
        section["scan_roll_deg"] = [_roll_deg(p[:3, :3], candidates.rotations[c])
                                    for p, c in zip(joint_cycle.scan_poses, order)]
        section["sampled_roll_deg"] = [_wrap_deg(r + np.degrees(self._applied.get(
            _key(candidates.positions_m[c], candidates.rotations[c]), 0.0)))
            for r, c in zip(section["scan_roll_deg"], order)]
        section = {key: section[key] for key in SECTION_KEYS}
        return Route(order=order, legs=legs, home_m=setup.sensor_world(setup.home)[:3, 3],
                     travel_s=float(sum(cycle.leg_durations_s)), inspection_s=cycle.inspection_s * len(order),
                     nodes=nodes, platform_json=section, joint_cycle=joint_cycle)

    # -- helpers ----------------------------------------------------------------------------
    def setup(self, scene: Scene, ctx: StageContext | None) -> ArmSetup:
        stale = self._setup is not None and ctx is not None and not self._setup.with_context
        if self._setup is None or self._scene_id != id(scene) or stale:
            self._setup = build_setup(scene, self.options, ctx)
            self._scene_id = id(scene)
            self._clusters, self._applied = {}, {}
        return self._setup

    def clusters(self, scene: Scene, candidates: Viewpoints, ctx: StageContext) -> list[np.ndarray]:
        """Per candidate its (k, nq) configurations (cached by pose, so filter's work is reused)."""
        setup = self.setup(scene, ctx)
        out = []
        with ctx.progress.bar(len(candidates), "arm IK") as bar:
            for p, r in zip(candidates.positions_m, candidates.rotations):
                key = _key(p, r)
                if key not in self._clusters:
                    pose = setup.world_to_base(p, r)
                    self._clusters[key] = realise(pose, setup.ik, setup.checker, setup.limits,
                                                  setup.home, setup.rule, setup.rng)
                out.append(self._clusters[key][0])
                bar.update()
        return out

    def _legs(self, setup: ArmSetup, cycle) -> list[Leg]:
        legs = []
        for (first, last), duration in zip(cycle.leg_bounds, cycle.leg_durations_s):
            segs = cycle.segments[first:last]
            qs = [setup.home if not segs else segs[0].qa]
            for seg in segs:
                for t in np.linspace(0.0, seg.duration_s, 9)[1:]:
                    qs.append(np.asarray(seg.trajectory.at_time(t)[0]))
            if len(qs) == 1:
                qs.append(qs[0])
            pts = np.array([setup.sensor_world(q)[:3, 3] for q in qs])
            legs.append(Leg(points_m=pts, duration_s=float(duration)))
        return legs


SECTION_KEYS = ("cycle_s", "joint_names", "home", "configurations", "scan_times_s", "scan_roll_deg",
                "sampled_roll_deg", "ik", "motions", "collision_queries")
"""plan.json's platform section of an arm plan, in its order."""


def _key(position_m: np.ndarray, rotation: np.ndarray) -> bytes:
    return np.ascontiguousarray(position_m, float).tobytes() + np.ascontiguousarray(rotation, float).tobytes()


def _wrap_deg(angle_deg: float) -> float:
    return float((angle_deg + 180.0) % 360.0 - 180.0)


def _roll_deg(reached: np.ndarray, planned: np.ndarray) -> float:
    """Rotation about the optical axis from the planned to the reached camera (degrees)."""
    x = planned.T @ reached[:, 0]
    return float(np.degrees(np.arctan2(x[1], x[0])))
