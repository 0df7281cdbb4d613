"""Nominal arm models for calibration: a shipped robot by name or any URDF, via pinocchio."""

from __future__ import annotations

from pathlib import Path

import pinocchio as pin

from vcpp.errors import InputFileError
from vcpp_algorithms.kinematics import CalibratedKinematics

DATA = Path(__file__).parent / "data"
ROBOTS = {"irb4400": DATA / "abb_irb4400.urdf"}
"""Robots shipped with the plugin: name -> URDF (ABB IRB 4400/60, the thesis's robot)."""


def robot_urdf(robot: str | None, urdf: str | Path | None) -> Path:
    """The URDF of ``robot`` (a shipped name) or the file ``urdf``; exactly one must be given."""
    if (robot is None) == (urdf is None):
        raise InputFileError("give either a shipped robot name or a URDF file, not both or neither")
    if urdf is not None:
        path = Path(urdf)
        if not path.is_file():
            raise InputFileError(f"{path}: URDF file not found")
        return path
    if robot not in ROBOTS:
        raise InputFileError(f"unknown robot '{robot}' (shipped: {', '.join(sorted(ROBOTS))}; "
                             "or pass a URDF file)")
    return ROBOTS[robot]


def load_arm(urdf: Path, tool_frame: str) -> tuple[pin.Model, CalibratedKinematics]:
    """(pinocchio model with inertias, nominal POE model of the chain to ``tool_frame``)."""
    try:
        model = pin.buildModelFromUrdf(str(urdf))
    except (RuntimeError, ValueError, OSError) as exc:
        raise InputFileError(f"{urdf}: cannot read URDF ({exc})") from None
    try:
        return model, CalibratedKinematics.from_pinocchio(model, tool_frame)
    except ValueError as exc:
        raise InputFileError(f"{urdf}: {exc}") from None
