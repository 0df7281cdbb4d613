"""The pinhole camera: intrinsics in pixels, depth range and maximum incidence angle."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Any, Mapping

import numpy as np

from vcpp.errors import MissionError
from vcpp.constraints import OptionValueError, check_value
from vcpp.options import Ge, Gt, Interval, check_table

FULL_FRAME_WIDTH_MM = 36.0
FULL_FRAME_DIAGONAL_MM = math.hypot(36.0, 24.0)

Pixels = Annotated[int, Gt(0)]
FocalPx = Annotated[float, Gt(0)]
FovDeg = Annotated[float, Interval(gt=0, lt=180)]
Focal35mm = Annotated[float, Gt(0)]
"""Ranges shared by the camera and its [camera] table (``vcpp.model.camera_table``)."""


@dataclass(frozen=True, kw_only=True)
class Camera:
    """Pinhole intrinsics (OpenCV axes: x right, y down, z forward) plus the sensor's limits;
    ranges declared on the fields, checked by ``check_table``."""

    width_px: Pixels
    height_px: Pixels
    fx_px: FocalPx
    fy_px: FocalPx
    cx_px: float
    cy_px: float
    depth_min_m: Annotated[float, Ge(0)]
    depth_max_m: float
    max_incidence_rad: Annotated[float, Interval(gt=0, le=math.pi / 2)]

    def __post_init__(self) -> None:
        check_table(self, "camera")
        if not self.depth_min_m < self.depth_max_m:  # across fields
            raise MissionError("camera.depth_min_m",
                               f"must be below depth_max_m ({self.depth_min_m} >= {self.depth_max_m})")

    @property
    def K(self) -> np.ndarray:
        """(3, 3) intrinsic matrix."""
        return np.array(
            [[self.fx_px, 0.0, self.cx_px], [0.0, self.fy_px, self.cy_px], [0.0, 0.0, 1.0]]
        )

    @property
    def hfov_rad(self) -> float:
        """Horizontal field of view."""
        return 2.0 * math.atan(self.width_px / (2.0 * self.fx_px))

    @property
    def vfov_rad(self) -> float:
        """Vertical field of view."""
        return 2.0 * math.atan(self.height_px / (2.0 * self.fy_px))

    @classmethod
    def from_fov(cls, *, width_px: int, height_px: int, hfov_deg: float, vfov_deg: float | None = None, **limits: float) -> "Camera":
        """Square pixels unless both FOVs are given; principal point at the image centre."""
        _declared(FovDeg, hfov_deg, "hfov_deg")
        fx = width_px / (2.0 * math.tan(math.radians(hfov_deg) / 2.0))
        fy = fx
        if vfov_deg is not None:
            _declared(FovDeg, vfov_deg, "vfov_deg")
            fy = height_px / (2.0 * math.tan(math.radians(vfov_deg) / 2.0))
        return cls(width_px=width_px, height_px=height_px, fx_px=fx, fy_px=fy,
                   cx_px=width_px / 2.0, cy_px=height_px / 2.0, **limits)

    @classmethod
    def from_35mm(cls, *, width_px: int, height_px: int, focal_35mm_mm: float, **limits: float) -> "Camera":
        """35 mm-equivalent focal length, matched on the diagonal as the standard defines."""
        _declared(Focal35mm, focal_35mm_mm, "focal_35mm_mm")
        diagonal_px = math.hypot(width_px, height_px)
        f_px = focal_35mm_mm * diagonal_px / FULL_FRAME_DIAGONAL_MM
        return cls(width_px=width_px, height_px=height_px, fx_px=f_px, fy_px=f_px,
                   cx_px=width_px / 2.0, cy_px=height_px / 2.0, **limits)

    @classmethod
    def from_table(cls, table: Mapping[str, Any]) -> "Camera":
        """Parse a mission's [camera] table (one of three intrinsics forms)."""
        from vcpp.model.camera_table import camera_from_table

        return camera_from_table(table)

    def to_dict(self) -> dict[str, Any]:
        """As plan.json's ``camera`` section (incidence in degrees)."""
        return {
            "width_px": self.width_px, "height_px": self.height_px,
            "fx_px": self.fx_px, "fy_px": self.fy_px, "cx_px": self.cx_px, "cy_px": self.cy_px,
            "depth_min_m": self.depth_min_m, "depth_max_m": self.depth_max_m,
            "max_incidence_deg": math.degrees(self.max_incidence_rad),
        }


def _declared(tp: Any, value: Any, key: str) -> None:
    """A constructor argument checked against its declared range (``Pixels``, ``FovDeg``, ...)."""
    try:
        check_value(tp, value, key)
    except OptionValueError as exc:
        raise MissionError(f"camera.{exc.key}", exc.reason) from None
