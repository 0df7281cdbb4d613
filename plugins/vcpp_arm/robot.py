"""The arm model: a serial URDF in pinocchio, its limits, the sensor on the flange, an optional turntable."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from vcpp.errors import InputFileError, StageError

DATA_DIR = Path(__file__).parent / "data"
DEFAULT_URDF = DATA_DIR / "irb4600_60_205.urdf"
TURNTABLE = "turntable"


def se3(matrix: np.ndarray) -> pin.SE3:
    """(4, 4) homogeneous matrix -> pinocchio SE3."""
    return pin.SE3(np.asarray(matrix[:3, :3], float), np.asarray(matrix[:3, 3], float))


def homogeneous(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    """(4, 4) matrix from a (3, 3) rotation and a (3,) translation."""
    out = np.eye(4)
    out[:3, :3] = rotation
    out[:3, 3] = translation
    return out


def rot_z(angle_rad: float) -> np.ndarray:
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rpy_matrix(rpy_rad: tuple[float, float, float]) -> np.ndarray:
    """Roll-pitch-yaw (URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll))."""
    return pin.rpy.rpyToMatrix(*[float(a) for a in rpy_rad])


@dataclass(frozen=True, kw_only=True)
class Turntable:
    """A 1-DOF table under the part: vertical axis through ``axis_xy_m`` (robot base frame),
    top surface at ``top_z_m``; limits in rad, rad/s, rad/s^2, rad/s^3."""
    axis_xy_m: tuple[float, float]
    top_z_m: float
    limit_rad: float = np.pi
    velocity_rad_s: float = 6.98
    acceleration_rad_s2: float = 10.0
    jerk_rad_s3: float = 100.0


@dataclass(eq=False)
class Arm:
    """A serial arm (revolute joints only) with the sensor frame ``tool`` on ``flange_frame``;
    joint order is the URDF's, then the turntable (when present) as the last coordinate.
    All poses are in the robot base frame."""
    model: pin.Model
    collision_model: pin.GeometryModel
    urdf_path: Path
    flange_frame: str
    tool: np.ndarray  # (4, 4) flange -> sensor (OpenCV axes)
    acceleration_rad_s2: np.ndarray
    jerk_rad_s3: np.ndarray
    turntable: Turntable | None = None
    data: pin.Data = field(init=False)

    def __post_init__(self) -> None:
        self.data = self.model.createData()
        self.flange_id = self.model.getFrameId(self.flange_frame)
        self.n_arm = self.model.nq - (1 if self.turntable else 0)

    # -- limits -----------------------------------------------------------------------------
    @property
    def joint_names(self) -> list[str]:
        return [self.model.names[i] for i in range(1, self.model.njoints)]

    @property
    def lower_rad(self) -> np.ndarray:
        return np.asarray(self.model.lowerPositionLimit, float)

    @property
    def upper_rad(self) -> np.ndarray:
        return np.asarray(self.model.upperPositionLimit, float)

    @property
    def velocity_rad_s(self) -> np.ndarray:
        return np.asarray(self.model.velocityLimit, float)

    def within_limits(self, q: np.ndarray, tol: float = 1e-9) -> bool:
        return bool(np.all(q >= self.lower_rad - tol) and np.all(q <= self.upper_rad + tol))

    # -- kinematics -------------------------------------------------------------------------
    def flange_pose(self, q: np.ndarray) -> np.ndarray:
        """(4, 4) flange pose in the base frame for the arm joints ``q[:n_arm]``."""
        full = self.full(q)
        pin.framesForwardKinematics(self.model, self.data, full)
        return self.data.oMf[self.flange_id].homogeneous.copy()

    def sensor_pose(self, q: np.ndarray) -> np.ndarray:
        """(4, 4) sensor pose in the base frame."""
        return self.flange_pose(q) @ self.tool

    def sensor_pose_in_part(self, q: np.ndarray, flange_pose: np.ndarray | None = None) -> np.ndarray:
        """(4, 4) sensor pose in the part frame (the base frame at turntable angle 0); with
        ``flange_pose`` (e.g. a calibrated model's), that flange pose instead of the URDF's."""
        pose = (self.flange_pose(q) if flange_pose is None else flange_pose) @ self.tool
        if self.turntable is None:
            return pose
        return self.turntable_pose(-float(q[self.n_arm])) @ pose

    def turntable_pose(self, angle_rad: float) -> np.ndarray:
        """(4, 4) rotation by ``angle_rad`` about the turntable axis (identity without one)."""
        if self.turntable is None:
            return np.eye(4)
        c = np.array([*self.turntable.axis_xy_m, 0.0])
        return homogeneous(rot_z(angle_rad), c - rot_z(angle_rad) @ c)

    def full(self, q: np.ndarray) -> np.ndarray:
        """Pad arm-only joint vectors with a zero turntable angle."""
        q = np.asarray(q, float)
        if len(q) == self.model.nq:
            return q
        if len(q) == self.n_arm:
            return np.concatenate([q, np.zeros(self.model.nq - self.n_arm)])
        raise ValueError(f"expected {self.n_arm} or {self.model.nq} joint values, got {len(q)}")

    def max_reach_m(self) -> float:
        """Distance from joint 2's axis point to the sensor centre, stretched (upper bound)."""
        pin.forwardKinematics(self.model, self.data, pin.neutral(self.model))
        pts = [self.data.oMi[j].translation for j in range(2, self.n_arm + 1)]
        sensor = self.sensor_pose(np.zeros(self.n_arm))[:3, 3]
        chain = np.vstack(pts + [sensor])
        return float(np.sum(np.linalg.norm(np.diff(chain, axis=0), axis=1)))

    def shoulder_m(self) -> np.ndarray:
        pin.forwardKinematics(self.model, self.data, pin.neutral(self.model))
        return self.data.oMi[min(2, self.n_arm)].translation.copy()


def load_arm(
    urdf_path: Path | None = None, *, flange_frame: str = "tool0", tool: np.ndarray | None = None,
    acceleration_rad_s2: tuple[float, ...] = (), jerk_rad_s3: tuple[float, ...] = (),
    turntable: Turntable | None = None,
) -> Arm:
    """Read a serial-arm URDF (revolute joints only); append the turntable joint if given."""
    path = Path(urdf_path) if urdf_path is not None else DEFAULT_URDF
    if not path.is_file():
        raise InputFileError(f"{path}: robot URDF not found")
    try:
        model = pin.buildModelFromUrdf(str(path))
        geom = pin.buildGeomFromUrdf(model, str(path), pin.GeometryType.COLLISION)
    except (RuntimeError, ValueError) as exc:
        raise InputFileError(f"{path}: cannot read URDF ({exc})") from None
    bad = [model.names[i] for i in range(1, model.njoints) if model.joints[i].nq != 1]
    if bad:
        raise StageError(f"{path}: joint '{bad[0]}' is not a revolute/prismatic joint with limits")
    if not model.existFrame(flange_frame):
        frames = ", ".join(f.name for f in model.frames)
        raise StageError(f"{path}: no frame '{flange_frame}' (frames: {frames})")
    n = model.nq
    acc = _per_joint(acceleration_rad_s2, n, 2.0 * np.asarray(model.velocityLimit), "acceleration_rad_s2")
    jerk = _per_joint(jerk_rad_s3, n, 10.0 * acc, "jerk_rad_s3")
    if turntable is not None:
        _add_turntable(model, turntable)
        acc = np.append(acc, turntable.acceleration_rad_s2)
        jerk = np.append(jerk, turntable.jerk_rad_s3)
    return Arm(model=model, collision_model=geom, urdf_path=path, flange_frame=flange_frame,
               tool=np.eye(4) if tool is None else np.asarray(tool, float),
               acceleration_rad_s2=acc, jerk_rad_s3=jerk, turntable=turntable)


def _per_joint(values: tuple[float, ...], n: int, default: np.ndarray, key: str) -> np.ndarray:
    if not values:
        return np.asarray(default, float).copy()
    if len(values) == 1:
        return np.full(n, float(values[0]))
    if len(values) != n:
        raise StageError(f"platform.{key}: the robot has {n} joints, got {len(values)} values")
    return np.asarray(values, float)


def _add_turntable(model: pin.Model, table: Turntable) -> None:
    placement = pin.SE3(np.eye(3), np.array([*table.axis_xy_m, table.top_z_m], float))
    one = np.ones(1)
    model.addJoint(0, pin.JointModelRZ(), placement, TURNTABLE, 1000.0 * one,
                   table.velocity_rad_s * one, -table.limit_rad * one, table.limit_rad * one)
