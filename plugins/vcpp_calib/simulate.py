"""Simulated calibration data: perturbed 'true' kinematics, payload-dependent joint deflection, noise.

The true arm differs from the nominal one by a random right-perturbation of every frame transform
(about ``frame_sigma_m`` per axis in translation and ``frame_sigma_deg`` per axis in rotation). Under
load each joint twists by its compliance times the static gravity torque of the links and of the
payload (a point mass at the tool frame's origin): q_true = q - C g(q, m), g from pinocchio's
generalized gravity of the URDF's inertias plus m * 9.81 * J_z(q)^T. A share of each joint's link
torque can be balanced (the IRB 4400 balances axis 2 with a spring device), not the payload's. A measurement is the true
tool pose at q_true with the tracker's noise: its position moved by N(0, position_noise_m) per base
axis and its orientation turned by N(0, rotation_noise_rad) per base axis about the tool point (so
the position noise is the stated one: mean error norm sqrt(8 / pi) sigma, 0.048 mm at 30 um).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from vcpp_algorithms.kinematics import CalibratedKinematics, exp6, log6

from vcpp_calib.measurements import Measurements

THESIS_PAYLOADS_KG = (1.0, 2.5, 3.5, 5.0, 7.5)
GRAVITY_M_S2 = 9.81


@dataclass(frozen=True, kw_only=True)
class SimulationSettings:
    """Error model of the simulated arm (SI units; compliance in rad per N m, one per joint)."""

    frame_sigma_m: float = 1e-3
    frame_sigma_deg: float = 0.1
    compliance_rad_per_nm: tuple[float, ...] = (2e-6, 2e-6, 3e-6, 5e-6, 5e-6, 5e-6)
    balanced_fraction: tuple[float, ...] = (0.0, 0.9, 0.0, 0.0, 0.0, 0.0)
    position_noise_m: float = 30e-6
    rotation_noise_rad: float = 2e-5
    joint_range_fraction: float = 0.8
    min_tool_height_m: float = 0.2


class Simulator:
    """A 'true' arm built from a nominal model; measures tool poses at commanded joints."""

    def __init__(self, model: pin.Model, nominal: CalibratedKinematics, rng: np.random.Generator,
                 settings: SimulationSettings = SimulationSettings()):
        self.model, self.nominal, self.settings = model, nominal, settings
        self.data = model.createData()
        self.tool_id = model.getFrameId(nominal.tool_frame)
        self.truth = perturbed(nominal, rng, settings.frame_sigma_m, settings.frame_sigma_deg)
        self.compliance = _per_joint(settings.compliance_rad_per_nm, nominal.n_joints)
        self.unbalanced = 1.0 - _per_joint(settings.balanced_fraction, nominal.n_joints)
        idx = [model.joints[model.getJointId(n)].idx_v for n in nominal.joint_names]
        self._v_index = np.array(idx)

    def gravity_torque(self, q: np.ndarray, payload_kg: float) -> np.ndarray:
        """(n,) static joint torques (N m) holding the links and the payload at q."""
        qp = self._pin_q(q)
        links = pin.computeGeneralizedGravity(self.model, self.data, qp)[self._v_index]
        jac = pin.computeFrameJacobian(self.model, self.data, qp, self.tool_id, pin.LOCAL_WORLD_ALIGNED)
        return self.unbalanced * links + payload_kg * GRAVITY_M_S2 * jac[2, self._v_index]

    def deflected(self, q: np.ndarray, payload_kg: float) -> np.ndarray:
        """Joint values the arm actually reaches when commanded to q with payload_kg."""
        return np.asarray(q, float) - self.compliance * self.gravity_torque(q, payload_kg)

    def true_pose(self, q: np.ndarray, payload_kg: float) -> np.ndarray:
        return self.truth.poe_pose(self.deflected(q, payload_kg))

    def measure(self, q: np.ndarray, payload_kg: np.ndarray, rng: np.random.Generator) -> Measurements:
        """(k, n) commanded joints, (k,) payloads -> measurements with tracker noise."""
        q = np.atleast_2d(q)
        payload_kg = np.broadcast_to(np.asarray(payload_kg, float), len(q)).copy()
        s = self.settings
        noise = np.column_stack([rng.normal(0, s.position_noise_m, (len(q), 3)),
                                 rng.normal(0, s.rotation_noise_rad, (len(q), 3))])
        poses = np.stack([_noisy(self.true_pose(qi, mi), e) for qi, mi, e in zip(q, payload_kg, noise)])
        return Measurements(q_rad=q.copy(), payload_kg=payload_kg, poses=poses)

    def sample_joints(self, k: int, rng: np.random.Generator) -> np.ndarray:
        """(k, n) random joints inside the central fraction of the limits, tool above the floor."""
        lo, hi = self._limits()
        out = []
        while len(out) < k:
            q = rng.uniform(lo, hi)
            if self.nominal.poe_pose(q)[2, 3] >= self.settings.min_tool_height_m:
                out.append(q)
        return np.array(out)

    def dataset(self, k: int, rng: np.random.Generator,
                payloads_kg: tuple[float, ...] = THESIS_PAYLOADS_KG) -> Measurements:
        """k measurements at random joints, each with a payload drawn from ``payloads_kg``."""
        q = self.sample_joints(k, rng)
        m = rng.choice(np.asarray(payloads_kg, float), size=k)
        return self.measure(q, m, rng)

    def _limits(self) -> tuple[np.ndarray, np.ndarray]:
        ids = [self.model.joints[self.model.getJointId(n)].idx_q for n in self.nominal.joint_names]
        lo = np.maximum(self.model.lowerPositionLimit[ids], -np.pi)
        hi = np.minimum(self.model.upperPositionLimit[ids], np.pi)
        mid, half = (lo + hi) / 2, (hi - lo) / 2 * self.settings.joint_range_fraction
        return mid - half, mid + half

    def _pin_q(self, q: np.ndarray) -> np.ndarray:
        qp = pin.neutral(self.model)
        for name, value in zip(self.nominal.joint_names, q):
            j = self.model.joints[self.model.getJointId(name)]
            if j.nq == 2:  # continuous joint: (cos, sin)
                qp[j.idx_q: j.idx_q + 2] = np.cos(value), np.sin(value)
            else:
                qp[j.idx_q] = value
        return qp


def _noisy(pose: np.ndarray, noise: np.ndarray) -> np.ndarray:
    """``pose`` with (dp, dw) noise: position + dp, orientation rotated by exp(dw) about the tool point."""
    out = pose.copy()
    out[:3, 3] += noise[:3]
    out[:3, :3] = exp6(np.r_[0.0, 0.0, 0.0, noise[3:]])[:3, :3] @ pose[:3, :3]
    return out


def _per_joint(values: tuple[float, ...], n: int) -> np.ndarray:
    """Per-joint values; a shorter tuple repeats its last value (an empty one means zeros)."""
    v = np.asarray(values, float)
    return np.zeros(n) if v.size == 0 else np.r_[v, np.full(max(0, n - v.size), v[-1])][:n]


def perturbed(model: CalibratedKinematics, rng: np.random.Generator, sigma_m: float,
              sigma_deg: float) -> CalibratedKinematics:
    """``model`` with every frame transform right-multiplied by a random small twist."""
    sig = np.r_[np.full(3, sigma_m), np.full(3, np.radians(sigma_deg))]
    params = [log6(p @ exp6(rng.normal(0.0, sig))) for p in model.placements]
    return model.with_frame_params(np.stack(params), source="simulated truth")
