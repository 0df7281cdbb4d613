"""The geometric visibility tests, vectorised: image bounds, depth range, incidence angle."""

from __future__ import annotations

import math

import numpy as np

from vcpp.model.camera import Camera


def frustum_pairs(camera: Camera, centres_m: np.ndarray, rotations: np.ndarray, points_m: np.ndarray,
                  normals: np.ndarray, normal_points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(viewpoint, point) index pairs where the point projects inside the image, lies at a depth
    along the optical axis within [depth_min, depth_max], and faces the camera within the maximum
    incidence angle.

    centres_m : (c, 3)     rotations : (c, 3, 3) camera-to-world
    points_m  : (q, 3)     normals   : (n, 3); ``normal_points`` (q,) maps each point to its normal
    """
    rel = points_m[None, :, :] - centres_m[:, None, :]                 # (c, q, 3) camera -> point
    cam = np.einsum("cqk,ckj->cqj", rel, rotations, optimize=False)    # in camera axes
    z = cam[..., 2]
    ok = (z >= camera.depth_min_m) & (z <= camera.depth_max_m)
    uz = camera.fx_px * cam[..., 0] + camera.cx_px * z  # pixel coordinates times the depth z > 0
    vz = camera.fy_px * cam[..., 1] + camera.cy_px * z
    ok &= (uz >= 0) & (uz <= camera.width_px * z) & (vz >= 0) & (vz <= camera.height_px * z)
    # incidence: angle between the normal and the direction point -> camera
    # (both sides squared: the compiled kernel's form; cos >= 0 since the incidence is <= 90 deg)
    facing = -np.einsum("cqk,qk->cq", rel, normals[normal_points])
    dist2 = np.einsum("cqk,cqk->cq", rel, rel)
    ok &= facing * facing >= math.cos(camera.max_incidence_rad) ** 2 * dist2
    ok &= facing > 0
    return np.nonzero(ok)
