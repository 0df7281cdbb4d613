"""Calibrated serial-arm kinematics as data: local POE model plus an optional GP pose residual.

The model (thesis ch. 6, eq. 6.3 and 6.9) for an arm with n one-DoF joints is

    T(q, m) = exp(g(q, m)^) · prod_i( P_i · exp(s_i^ q_i) ) · P_{n+1}

* ``P_i = exp(p_i^)`` is the pose of joint frame i in frame i-1 at q = 0 (P_1: joint 1 in the base /
  measurement frame; P_{n+1}: the tool frame in the last joint frame); ``frame_params`` stores the
  six-vectors ``p_i = log(P_i)``.
* ``s_i`` is joint i's unit twist in its own frame (revolute about z: (0,0,0, 0,0,1)).
* ``g(q, m)`` is the mean of a Gaussian-process model of the residual twist (``ResidualGP``), or 0.

Twists and six-vectors use pinocchio's order: (linear v_x, v_y, v_z, angular w_x, w_y, w_z), in
metres and radians; q is one angle (rad) or displacement (m) per joint, in ``joint_names`` order;
payload m is in kg. ``pose`` returns the 4x4 tool pose in the frame the arm was measured in.

The file written by ``save`` is JSON (``"format": "vcpp-kinematics"``, ``"version": 1``) holding
exactly these arrays, so any program can re-evaluate it.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import pinocchio as pin

from vcpp.atomic import atomic_open
from vcpp.errors import InputFileError

FORMAT = "vcpp-kinematics"
VERSION = 1


def exp6(twist: np.ndarray) -> np.ndarray:
    """(6,) twist (v, w) -> (4, 4) homogeneous transform."""
    return pin.exp6(np.asarray(twist, dtype=float)).homogeneous


def log6(transform: np.ndarray) -> np.ndarray:
    """(4, 4) homogeneous transform -> (6,) twist (v, w)."""
    return pin.log6(np.asarray(transform, dtype=float)).vector


def adjoint(transform: np.ndarray) -> np.ndarray:
    """(4, 4) transform -> (6, 6) adjoint acting on (v, w) twists."""
    return pin.SE3(np.asarray(transform, dtype=float)).action


@dataclass(frozen=True, kw_only=True, eq=False)
class ResidualGP:
    """Mean of six independent GPs for the residual twist g(x), x = [q, m] (or [q]).

    Kernel per output j (thesis eq. 6.5) on standardised inputs z = (x - input_mean) / input_scale:
    k(a, b) = theta[j,0] exp(-theta[j,1] sum_c relevance[j,c] (a_c - b_c)^2 / 2)
              + theta[j,2] + theta[j,3] a.b
    g_j(x) = output_mean[j] + output_scale[j] * k(z, train_inputs) @ alpha[:, j]
    (relevance is all ones for the thesis's isotropic kernel; per-input weights for an ARD one.)

    train_inputs : (k, d) standardised training inputs      alpha : (k, 6)
    theta : (6, 4)    relevance : (6, d)    output_mean, output_scale : (6,)
    input_mean, input_scale : (d,)
    """

    uses_payload: bool
    input_mean: np.ndarray
    input_scale: np.ndarray
    train_inputs: np.ndarray
    theta: np.ndarray
    alpha: np.ndarray
    output_mean: np.ndarray
    output_scale: np.ndarray
    relevance: np.ndarray | None = None

    def __post_init__(self) -> None:
        k, d = self.train_inputs.shape
        if self.relevance is None:
            object.__setattr__(self, "relevance", np.ones((6, d)))
        shapes = {"input_mean": (d,), "input_scale": (d,), "theta": (6, 4), "alpha": (k, 6),
                  "output_mean": (6,), "output_scale": (6,), "relevance": (6, d)}
        for name, shape in shapes.items():
            if np.shape(getattr(self, name)) != shape:
                raise ValueError(f"{name}: expected shape {shape}, got {np.shape(getattr(self, name))}")

    def inputs(self, q: np.ndarray, payload_kg: np.ndarray) -> np.ndarray:
        """(k, n) joints, (k,) payloads -> (k, d) standardised GP inputs."""
        q = np.atleast_2d(np.asarray(q, dtype=float))
        x = np.column_stack([q, np.broadcast_to(payload_kg, len(q))]) if self.uses_payload else q
        return (x - self.input_mean) / self.input_scale

    def predict(self, q: np.ndarray, payload_kg: np.ndarray | float = 0.0) -> np.ndarray:
        """(k, n) joints, (k,) payloads -> (k, 6) predicted residual twists."""
        z = self.inputs(q, payload_kg)
        diff2 = (z[:, None, :] - self.train_inputs[None, :, :]) ** 2
        dot = z @ self.train_inputs.T
        out = np.empty((len(z), 6))
        for j, (t0, t1, t2, t3) in enumerate(self.theta):
            kern = t0 * np.exp(-0.5 * t1 * (diff2 @ self.relevance[j])) + t2 + t3 * dot
            out[:, j] = self.output_mean[j] + self.output_scale[j] * (kern @ self.alpha[:, j])
        return out

    def to_dict(self) -> dict[str, Any]:
        return {name: _floats(getattr(self, name)) if name != "uses_payload" else self.uses_payload
                for name in self.__dataclass_fields__}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "ResidualGP":
        arrays = {k: np.asarray(v, dtype=float) for k, v in data.items() if k != "uses_payload"}
        return cls(uses_payload=bool(data["uses_payload"]), **arrays)


@dataclass(frozen=True, kw_only=True, eq=False)
class CalibratedKinematics:
    """A serial arm's local-POE kinematics, optionally with a GP residual (see module docstring).

    joint_names  : n names, the order of q
    joint_twists : (n, 6) unit joint twists s_i in their own frames
    frame_params : (n+1, 6) p_i = log(P_i)
    tool_frame   : name of the frame the pose is of (e.g. "tool0")
    residual     : GP residual model or None (then ``pose`` is the POE pose)
    info         : free-form provenance (method, errors), kept in the file
    """

    joint_names: tuple[str, ...]
    joint_twists: np.ndarray
    frame_params: np.ndarray
    tool_frame: str = "tool"
    residual: ResidualGP | None = None
    info: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        n = len(self.joint_names)
        if np.shape(self.joint_twists) != (n, 6):
            raise ValueError(f"joint_twists: expected shape ({n}, 6), got {np.shape(self.joint_twists)}")
        if np.shape(self.frame_params) != (n + 1, 6):
            raise ValueError(f"frame_params: expected shape ({n + 1}, 6), got {np.shape(self.frame_params)}")
        if not (np.all(np.isfinite(self.joint_twists)) and np.all(np.isfinite(self.frame_params))):
            raise ValueError("joint_twists/frame_params: values must be finite")

    @property
    def n_joints(self) -> int:
        return len(self.joint_names)

    @cached_property
    def placements(self) -> np.ndarray:
        """(n+1, 4, 4) the frame transforms P_i = exp(p_i^)."""
        return np.stack([exp6(p) for p in self.frame_params])

    # -- evaluation --------------------------------------------------------------------------

    def frames(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """B (n+1, 4, 4): pose of joint frame i (and, last, the tool) in the base at q; and T."""
        q = self._joints(q)
        out = np.empty((self.n_joints + 1, 4, 4))
        t = np.eye(4)
        for i in range(self.n_joints):
            t = t @ self.placements[i]
            out[i] = t
            t = t @ exp6(self.joint_twists[i] * q[i])
        out[-1] = t @ self.placements[-1]
        return out, out[-1]

    def poe_pose(self, q: np.ndarray) -> np.ndarray:
        """(n,) joints -> (4, 4) tool pose of the POE part alone."""
        return self.frames(q)[1]

    def pose(self, q: np.ndarray, payload_kg: float = 0.0) -> np.ndarray:
        """(n,) joints, payload (kg) -> (4, 4) tool pose, GP residual included when present."""
        t = self.poe_pose(q)
        if self.residual is None:
            return t
        return exp6(self.residual.predict(self._joints(q)[None], payload_kg)[0]) @ t

    def poses(self, q: np.ndarray, payload_kg: np.ndarray | float = 0.0) -> np.ndarray:
        """(k, n) joints, (k,) payloads -> (k, 4, 4) tool poses (GP evaluated in one batch)."""
        q = np.atleast_2d(np.asarray(q, dtype=float))
        out = np.stack([self.poe_pose(qi) for qi in q])
        if self.residual is not None:
            g = self.residual.predict(q, np.broadcast_to(payload_kg, len(q)))
            out = np.stack([exp6(gi) @ ti for gi, ti in zip(g, out)])
        return out

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        """(n,) joints -> (6, n) spatial (base-frame) Jacobian of the POE part, rows (v, w).

        A joint velocity dq gives the tool's spatial twist J dq, i.e. dT T^-1 = (J dq)^.
        """
        b, _ = self.frames(q)
        return np.column_stack([adjoint(b[i]) @ self.joint_twists[i] for i in range(self.n_joints)])

    def _joints(self, q: np.ndarray) -> np.ndarray:
        q = np.asarray(q, dtype=float).reshape(-1)
        if q.shape != (self.n_joints,):
            raise ValueError(f"q: expected {self.n_joints} joint values, got {q.size}")
        return q

    # -- derived models ----------------------------------------------------------------------

    def with_frame_params(self, frame_params: np.ndarray, **info: Any) -> "CalibratedKinematics":
        return replace(self, frame_params=np.asarray(frame_params, float), info={**self.info, **info})

    def with_residual(self, residual: ResidualGP | None, **info: Any) -> "CalibratedKinematics":
        return replace(self, residual=residual, info={**self.info, **info})

    # -- files -------------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        return {
            "format": FORMAT, "version": VERSION, "units": "m, rad, kg; twists (vx,vy,vz,wx,wy,wz)",
            "joint_names": list(self.joint_names), "tool_frame": self.tool_frame,
            "joint_twists": _floats(self.joint_twists), "frame_params": _floats(self.frame_params),
            "residual": None if self.residual is None else self.residual.to_dict(),
            "info": _jsonable(dict(self.info)),
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "CalibratedKinematics":
        if data.get("format") != FORMAT:
            raise ValueError(f"format: expected '{FORMAT}', got {data.get('format')!r}")
        if data.get("version") != VERSION:
            raise ValueError(f"version: expected {VERSION}, got {data.get('version')!r}")
        gp = data.get("residual")
        return cls(joint_names=tuple(data["joint_names"]), tool_frame=str(data["tool_frame"]),
                   joint_twists=np.asarray(data["joint_twists"], float),
                   frame_params=np.asarray(data["frame_params"], float),
                   residual=None if gp is None else ResidualGP.from_dict(gp),
                   info=dict(data.get("info", {})))

    def save(self, path: str | Path) -> Path:
        """Write the JSON file atomically (temporary name, then rename)."""
        path = Path(path)
        with atomic_open(path) as fh:
            json.dump(self.to_dict(), fh, indent=1)
        return path

    @classmethod
    def load(cls, path: str | Path) -> "CalibratedKinematics":
        """Read a file written by ``save``; a bad file raises InputFileError naming it."""
        path = Path(path)
        try:
            data = json.loads(path.read_text())
            return cls.from_dict(data)
        except FileNotFoundError:
            raise InputFileError(f"{path}: calibration file not found") from None
        except (OSError, json.JSONDecodeError) as exc:
            raise InputFileError(f"{path}: not a readable calibration file ({exc})") from None
        except (KeyError, TypeError, ValueError) as exc:
            raise InputFileError(f"{path}: invalid calibration file ({exc})") from None

    # -- nominal models ----------------------------------------------------------------------

    @classmethod
    def from_pinocchio(cls, model: "pin.Model", tool_frame: str) -> "CalibratedKinematics":
        """The nominal POE model of the chain from the root to ``tool_frame`` of a pinocchio model.

        Every joint on the chain must have one degree of freedom (revolute, prismatic, continuous,
        any axis); joints off the chain (e.g. gripper fingers) are not part of q.
        """
        if not model.existFrame(tool_frame):
            names = ", ".join(f.name for f in model.frames)
            raise ValueError(f"tool_frame: no frame '{tool_frame}' in the model (frames: {names})")
        frame = model.frames[model.getFrameId(tool_frame)]
        chain = []
        j = frame.parentJoint
        while j > 0:
            chain.append(j)
            j = model.parents[j]
        chain.reverse()
        data = model.createData()
        pin.forwardKinematics(model, data, pin.neutral(model))
        names, twists, params = [], [], []
        for j in chain:
            if model.joints[j].nv != 1:
                raise ValueError(f"joint '{model.names[j]}' has {model.joints[j].nv} DoF; "
                                 "only 1-DoF joints are supported")
            names.append(model.names[j])
            twists.append(np.asarray(data.joints[j].S).reshape(6))
            params.append(log6(model.jointPlacements[j].homogeneous))
        params.append(log6(frame.placement.homogeneous))
        return cls(joint_names=tuple(names), joint_twists=np.array(twists),
                   frame_params=np.array(params), tool_frame=tool_frame)

    @classmethod
    def from_urdf(cls, path: str | Path, tool_frame: str) -> "CalibratedKinematics":
        """The nominal POE model of a URDF arm (see ``from_pinocchio``)."""
        try:
            model = pin.buildModelFromUrdf(str(path))
        except (RuntimeError, ValueError, OSError) as exc:
            raise InputFileError(f"{path}: cannot read URDF ({exc})") from None
        try:
            return cls.from_pinocchio(model, tool_frame)
        except ValueError as exc:
            raise InputFileError(f"{path}: {exc}") from None


def _floats(a: Any) -> Any:
    return np.asarray(a, dtype=float).tolist()


def _jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
