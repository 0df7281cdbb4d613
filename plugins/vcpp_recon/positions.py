"""Matching a model's images to planned viewpoints by where they were taken (GPS/EXIF positions)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
from scipy.optimize import linear_sum_assignment

from vcpp.errors import InputFileError
from vcpp.geo import LocalFrame
from vcpp.model.scene import GeoOrigin
from vcpp_recon.align import align_similarity
from vcpp_recon.colmap_model import SparseModel

GEODETIC = ("name", "lat_deg", "lon_deg", "alt_m")
LOCAL = ("name", "east_m", "north_m", "up_m")


def read_positions(path: Path, origin: GeoOrigin | None) -> dict[str, np.ndarray]:
    """image name -> local ENU position, from a CSV with a header ``name,lat_deg,lon_deg,alt_m``
    (altitude in the plan's reference) or ``name,east_m,north_m,up_m``."""
    if not path.is_file():
        raise InputFileError(f"{path}: positions file not found")
    with path.open(newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    header = tuple(rows[0]) if rows else ()
    try:
        names = [r.get("name") for r in rows]
        if set(GEODETIC) <= set(header):
            if origin is None:
                raise InputFileError(f"{path}: lat/lon positions need a plan with a geodetic origin")
            lat, lon, alt = (np.array([float(r[k]) for r in rows]) for k in GEODETIC[1:])
            local = LocalFrame(origin).to_local(lat, lon, alt)
        elif set(LOCAL) <= set(header):
            local = np.array([[float(r[k]) for k in LOCAL[1:]] for r in rows])
        else:
            raise InputFileError(f"{path}: need a header {','.join(GEODETIC)} or {','.join(LOCAL)}")
    except (ValueError, TypeError) as exc:
        raise InputFileError(f"{path}: unreadable position ({exc})") from None
    return dict(zip(names, np.asarray(local, float).reshape(-1, 3)))


def match_by_positions(model: SparseModel, positions: dict[str, np.ndarray], planned_m: np.ndarray,
                       gps_error_m: float) -> dict[str, int]:
    """image name -> planned viewpoint index: the model is put in the plan frame by a robust
    similarity to the recorded positions (inlier radius at most ``gps_error_m``), then each image takes the nearest planned viewpoint
    within ``gps_error_m`` (one image per viewpoint, closest pairs first)."""
    common = [k for k, n in enumerate(model.names) if n in positions]
    if len(common) < 3:
        raise InputFileError(f"only {len(common)} model images have a recorded position (need 3)")
    recorded = np.array([positions[model.names[k]] for k in common])
    fit = align_similarity(model.centres_m[common], recorded, max_inlier_m=gps_error_m)
    if fit is None:
        raise InputFileError("the model's camera centres fit no similarity to the recorded positions")
    placed = fit.similarity.points(model.centres_m)
    d = np.linalg.norm(placed[:, None, :] - planned_m[None, :, :], axis=2)
    rows, cols = linear_sum_assignment(np.where(d <= gps_error_m, d, 1e9))
    found = {model.names[r]: int(c) for r, c in zip(rows, cols) if d[r, c] <= gps_error_m}
    if not found:
        raise InputFileError(f"no model image lies within gps_error_m = {gps_error_m} m of a planned viewpoint")
    return found
