"""The mission's [camera] table: its keys, types and ranges declared (``CameraTable``), and the
camera it describes in any of its three intrinsics forms."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Any, Mapping

from vcpp.constraints import OptionValueError
from vcpp.model.camera import Camera, Focal35mm, FocalPx, FovDeg, Pixels
from vcpp.options import Ge, Gt, Interval, check_table, parse_options

PIXEL_FORM = ("fx_px", "fy_px", "cx_px", "cy_px")
FOV_FORM = ("hfov_deg", "vfov_deg")
LENS_FORM = ("focal_35mm_mm",)
FORMS = "give exactly one of: fx_px/fy_px/cx_px/cy_px, hfov_deg[/vfov_deg], focal_35mm_mm"


@dataclass(frozen=True, kw_only=True)
class CameraTable:
    """The image size, the depth range and incidence limit, and the intrinsics in
    exactly one of three forms: pixels (fx_px, fy_px, cx_px, cy_px), field of view (hfov_deg,
    optionally vfov_deg; square pixels otherwise) or a 35 mm-equivalent focal length."""

    width_px: Pixels
    """image width"""
    height_px: Pixels
    """image height"""
    depth_min_m: Annotated[float, Ge(0)]
    """nearest distance from the camera at which a patch counts as seen"""
    depth_max_m: Annotated[float, Gt(0)]
    """farthest distance from the camera at which a patch counts as seen"""
    max_incidence_deg: Annotated[float, Interval(gt=0, le=90)] = 90.0
    """largest angle between a patch's normal and the ray to the camera"""
    fx_px: FocalPx | None = None
    """pixel form: horizontal focal length"""
    fy_px: FocalPx | None = None
    """pixel form: vertical focal length"""
    cx_px: float | None = None
    """pixel form: principal point, x"""
    cy_px: float | None = None
    """pixel form: principal point, y"""
    hfov_deg: FovDeg | None = None
    """field-of-view form: horizontal field of view"""
    vfov_deg: FovDeg | None = None
    """field-of-view form: vertical field of view (default: from hfov_deg with square pixels)"""
    focal_35mm_mm: Focal35mm | None = None
    """lens form: 35 mm-equivalent focal length (matched on the diagonal)"""

    def __post_init__(self) -> None:
        check_table(self, "camera")
        forms = [f for f in (PIXEL_FORM, FOV_FORM, LENS_FORM) if any(getattr(self, k) is not None for k in f)]
        if len(forms) != 1:
            raise ValueError(FORMS)
        missing = [k for k in PIXEL_FORM if getattr(self, k) is None] if forms[0] is PIXEL_FORM else \
            ["hfov_deg"] if forms[0] is FOV_FORM and self.hfov_deg is None else []
        if missing:
            raise OptionValueError(missing[0], "missing required key"
                                   + (" (pixel intrinsics need all four)" if forms[0] is PIXEL_FORM else ""))

    def camera(self) -> Camera:
        """The camera this table describes."""
        size = {"width_px": self.width_px, "height_px": self.height_px}
        limits = {"depth_min_m": self.depth_min_m, "depth_max_m": self.depth_max_m,
                  "max_incidence_rad": math.radians(self.max_incidence_deg)}
        if self.fx_px is not None:
            return Camera(**size, fx_px=self.fx_px, fy_px=self.fy_px, cx_px=self.cx_px, cy_px=self.cy_px, **limits)
        if self.hfov_deg is not None:
            return Camera.from_fov(**size, hfov_deg=self.hfov_deg, vfov_deg=self.vfov_deg, **limits)
        return Camera.from_35mm(**size, focal_35mm_mm=self.focal_35mm_mm, **limits)


def camera_from_table(table: Mapping[str, Any]) -> Camera:
    """The camera of a mission's [camera] table (unknown keys, types and ranges named)."""
    return parse_options(CameraTable, table, "camera").camera()
