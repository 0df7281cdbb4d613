"""The four calibration methods of thesis ch. 6, their error metrics and k-fold cross-validation."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vcpp.errors import InputFileError
from vcpp_algorithms.kinematics import CalibratedKinematics

from vcpp_calib.gp import fit_residual
from vcpp_calib.measurements import Measurements
from vcpp_calib.poe import Identification, identify

METHODS = ("base-tool", "poe", "poe+gp-nopayload", "poe+gp")
"""base-tool: base and tool transforms only; poe: all 6(n+1) frame parameters; poe+gp(-nopayload):
poe plus a GP residual on [q, m] (or on q only)."""


@dataclass(frozen=True, kw_only=True)
class FitSettings:
    damping: float = 0.0
    max_iterations: int = 50
    gp_restarts: int = 0
    kernel: str = "thesis"
    shared: bool = True


@dataclass(frozen=True, kw_only=True)
class Fitted:
    """A calibrated model and the identification that produced its POE part."""

    method: str
    model: CalibratedKinematics
    identification: Identification


def minimum_measurements(method: str, n_joints: int) -> int:
    """Fewest poses whose 6 k equations reach the method's parameter count."""
    params = 12 if method == "base-tool" else 6 * (n_joints + 1)
    return -(-params // 6)


GP_RECOMMENDED_POSES = 100
"""Below this, POE + GP was worse than POE alone on held-out poses in our IRB 4400 simulations
(tools/results/calib/min_poses.json: with payload it is worse at 7-45 poses and at 70 in one of
two seeds, better at 120); the GP also interpolates its training data (training error ~0)."""


def recommended_measurements(method: str, n_joints: int) -> int:
    """Poses from which the method's held-out error has settled: three times the identifiable
    minimum for base-tool/POE (POE's held-out error stops falling at ~20 poses for 6 joints),
    ``GP_RECOMMENDED_POSES`` with a GP residual."""
    if method.startswith("poe+gp"):
        return max(GP_RECOMMENDED_POSES, 3 * minimum_measurements("poe", n_joints))
    return 3 * minimum_measurements(method, n_joints)


def payload_folds(meas: Measurements) -> list[np.ndarray] | None:
    """Leave-one-payload-out test sets (one per distinct payload), None with a single payload."""
    values = np.unique(np.round(meas.payload_kg, 9))
    if len(values) < 2:
        return None
    return [np.flatnonzero(np.isclose(meas.payload_kg, v)) for v in values]


def check_enough(meas: Measurements, nominal: CalibratedKinematics, method: str, where: str) -> None:
    """One clear error when the data cannot identify the method's parameters."""
    if method not in METHODS:
        raise InputFileError(f"method: unknown '{method}' (choose from {', '.join(METHODS)})")
    if meas.n_joints != nominal.n_joints:
        raise InputFileError(f"{where}: {meas.n_joints} joint columns, but the arm has "
                             f"{nominal.n_joints} joints ({', '.join(nominal.joint_names)})")
    need = minimum_measurements(method, nominal.n_joints)
    params = 12 if method == "base-tool" else 6 * (nominal.n_joints + 1)
    if len(meas) < need:
        raise InputFileError(f"{where}: {len(meas)} measurements are too few for the {params} "
                             f"parameters of method '{method}' (need at least {need})")


def fit(method: str, nominal: CalibratedKinematics, meas: Measurements, rng: np.random.Generator,
        settings: FitSettings = FitSettings()) -> Fitted:
    """Calibrate ``nominal`` to ``meas`` with one of METHODS."""
    frames = "base-tool" if method == "base-tool" else "all"
    ident = identify(nominal.with_residual(None), meas, frames=frames, damping=settings.damping,
                     max_iterations=settings.max_iterations)
    model = ident.model
    if method.startswith("poe+gp"):
        gp = fit_residual(model, meas, use_payload=(method == "poe+gp"), kernel=settings.kernel,
                          shared=settings.shared, restarts=settings.gp_restarts, rng=rng)
        model = model.with_residual(gp)
    model = model.with_residual(model.residual, method=method, measurements=len(meas),
                                iterations=ident.iterations, converged=ident.converged,
                                kernel=settings.kernel if model.residual is not None else None)
    return Fitted(method=method, model=model, identification=ident)


def position_errors_mm(model: CalibratedKinematics, meas: Measurements) -> np.ndarray:
    """(k,) |p_measured - p_model| in mm, the model's full pose (GP included)."""
    poses = model.poses(meas.q_rad, meas.payload_kg)
    return 1e3 * np.linalg.norm(meas.poses[:, :3, 3] - poses[:, :3, 3], axis=1)


def rotation_errors_deg(model: CalibratedKinematics, meas: Measurements) -> np.ndarray:
    """(k,) angle of R_measured R_model^T in degrees."""
    poses = model.poses(meas.q_rad, meas.payload_kg)
    rel = np.einsum("kij,klj->kil", meas.poses[:, :3, :3], poses[:, :3, :3])
    cos = np.clip((np.trace(rel, axis1=1, axis2=2) - 1) / 2, -1.0, 1.0)
    return np.degrees(np.arccos(cos))


def folds(k: int, n_folds: int, rng: np.random.Generator) -> list[np.ndarray]:
    """A random partition of range(k) into n_folds test index sets."""
    return np.array_split(rng.permutation(k), n_folds)


def cross_validate(method: str, nominal: CalibratedKinematics, meas: Measurements, n_folds: int,
                   rng: np.random.Generator, settings: FitSettings = FitSettings(),
                   split: list[np.ndarray] | None = None, on_fold=None) -> np.ndarray:
    """(n_folds,) mean position error (mm) on each held-out fold; ``on_fold()`` after each."""
    split = split if split is not None else folds(len(meas), n_folds, rng)
    out = []
    for test in split:
        train = np.setdiff1d(np.arange(len(meas)), test)
        model = fit(method, nominal, meas.subset(train), rng, settings).model
        out.append(float(position_errors_mm(model, meas.subset(test)).mean()))
        if on_fold is not None:
            on_fold()
    return np.array(out)
