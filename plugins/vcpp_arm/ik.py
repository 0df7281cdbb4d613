"""All IK solutions of a sensor pose within joint limits (every turn of multi-turn joints): analytic when
the arm allows, else numeric."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from vcpp.errors import InputFileError

from . import ik_analytic, ik_numeric
from .robot import Arm

TWO_PI = 2.0 * np.pi


class ArmIK:
    """IK of the arm joints (not the turntable). ``calibration``: a file for
    ``vcpp_algorithms.kinematics.CalibratedKinematics``; solutions are then refined numerically so the
    calibrated model (with ``payload_kg``) reaches the pose, seeded by the nominal solutions."""

    def __init__(self, arm: Arm, *, restarts: int = 16, calibration: Path | None = None,
                 payload_kg: float = 0.0, force_numeric: bool = False):
        self.arm = arm
        self.restarts = restarts
        self.geometry = None if force_numeric else ik_analytic.extract_geometry(
            arm.model, arm.flange_id, arm.n_arm)
        self.lower = arm.lower_rad[: arm.n_arm]
        self.upper = arm.upper_rad[: arm.n_arm]
        self.tool_inv = np.linalg.inv(arm.tool)
        self.revolute = np.array([arm.model.joints[i].shortname().startswith("JointModelR")
                                  for i in range(1, arm.n_arm + 1)], bool)
        self.payload_kg = payload_kg
        self.calibration_path = Path(calibration) if calibration else None
        self.calibrated = _load_calibration(calibration, arm) if calibration else None

    @property
    def analytic(self) -> bool:
        return self.geometry is not None

    def flange_model(self, q: np.ndarray) -> np.ndarray:
        """The flange pose the solutions must reach: calibrated model when given, else nominal."""
        if self.calibrated is not None:
            return np.asarray(self.calibrated.pose(np.asarray(q, float), self.payload_kg), float)
        return self.arm.flange_pose(q)

    def solve_sensor(self, sensor_pose: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """(k, n_arm) distinct joint solutions placing the sensor at ``sensor_pose`` (base frame)."""
        return self.solve_flange(sensor_pose @ self.tool_inv, rng)

    def solve_flange(self, flange_pose: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        if self.geometry is not None:
            sols = self.all_turns(ik_analytic.solve(self.geometry, flange_pose))
        else:
            sols = self.all_turns(ik_numeric.solve_restarts(
                self.arm.flange_pose, flange_pose, self.lower, self.upper, rng,
                restarts=self.restarts, jacobian=self._jacobian))
        if self.calibrated is not None and len(sols):
            sols = self._refine(flange_pose, sols)
        return sols

    def _refine(self, flange_pose: np.ndarray, seeds: np.ndarray) -> np.ndarray:
        out = []
        for s in seeds:
            q, err = ik_numeric.refine(self.flange_model, flange_pose, s, self.lower, self.upper)
            if err < 1e-8:
                out.append(q)
        return np.array(out).reshape(-1, self.arm.n_arm)

    def all_turns(self, raw: np.ndarray) -> np.ndarray:
        """(k, n_arm) every joint vector within limits that equals a row of ``raw`` modulo whole
        turns of its revolute joints (joints 4 and 6 of an IRB 4600 reach +-400 deg: up to 3 each),
        without duplicates."""
        out: list[np.ndarray] = []
        for q in np.atleast_2d(raw):
            for cand in self._turns_of(q):
                if not any(np.max(np.abs(cand - f)) < 1e-6 for f in out):
                    out.append(cand)
        return np.array(out).reshape(-1, self.arm.n_arm)

    def _turns_of(self, q: np.ndarray) -> list[np.ndarray]:
        choices = []
        for j, x in enumerate(q):
            if not self.revolute[j]:
                ok = self.lower[j] - 1e-9 <= x <= self.upper[j] + 1e-9
                choices.append([x] if ok else [])
                continue
            k_lo = np.ceil((self.lower[j] - x - 1e-9) / TWO_PI)
            k_hi = np.floor((self.upper[j] - x + 1e-9) / TWO_PI)
            choices.append([x + k * TWO_PI for k in np.arange(k_lo, k_hi + 1)])
        if any(not c for c in choices):
            return []
        grid = np.array(np.meshgrid(*choices, indexing="ij")).reshape(len(q), -1).T
        return list(np.clip(grid, self.lower, self.upper))

    def _jacobian(self, q: np.ndarray) -> np.ndarray:
        import pinocchio as pin

        arm = self.arm
        full = arm.full(q)
        j = pin.computeFrameJacobian(arm.model, arm.data, full, arm.flange_id, pin.LOCAL_WORLD_ALIGNED)
        return j[:, : arm.n_arm]


def _load_calibration(path: Path, arm: Arm):
    """The calibrated model of the flange pose; its joints must be the arm's, in order."""
    from vcpp_algorithms.kinematics import CalibratedKinematics

    model = CalibratedKinematics.load(path)
    names = list(arm.joint_names[: arm.n_arm])
    if list(model.joint_names) != names:
        raise InputFileError(f"{path}: calibrated joints {list(model.joint_names)} are not the arm's {names}")
    if model.tool_frame != arm.flange_frame:
        raise InputFileError(f"{path}: calibrated frame '{model.tool_frame}' is not the flange frame "
                             f"'{arm.flange_frame}' (set platform.flange_frame)")
    return model
