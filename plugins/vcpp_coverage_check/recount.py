"""Per-patch view counts recomputed from a plan's files: one ray per sample point and viewpoint.

Written apart from the pinhole plugin on purpose (a second implementation to check it against):
plain numpy for the camera model and trimesh's ray queries for the line of sight."""

from __future__ import annotations

import math

import numpy as np
import trimesh

LIFT = 2e-5
"""Ray origins start this share of the whole scene's diagonal (target, obstacles and ground, as
written) off the surface, along the patch normal: the offset docs/plan-json.md defines."""


def seen_by(camera: dict, position_m: np.ndarray, rotation: np.ndarray, points_m: np.ndarray,
            normals: np.ndarray) -> np.ndarray:
    """(q,) bool: each point is inside the image, within the depth range along the optical axis
    and faces the camera within the maximum incidence (``rotation`` is camera-to-world, OpenCV
    axes: x right, y down, z forward)."""
    rel = points_m - position_m
    cam = rel @ rotation  # = rotation.T @ rel for every point
    z = cam[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = camera["fx_px"] * cam[:, 0] / z + camera["cx_px"]
        v = camera["fy_px"] * cam[:, 1] / z + camera["cy_px"]
    ok = (z >= camera["depth_min_m"]) & (z <= camera["depth_max_m"]) & (z > 0)
    ok &= (u >= 0) & (u <= camera["width_px"]) & (v >= 0) & (v <= camera["height_px"])
    to_eye = -rel / np.linalg.norm(rel, axis=1, keepdims=True)
    cos_incidence = np.einsum("ij,ij->i", to_eye, normals)
    return ok & (cos_incidence >= math.cos(math.radians(camera["max_incidence_deg"])))


def clear(caster, size_m: float, points_m: np.ndarray, normals: np.ndarray, eyes_m: np.ndarray) -> np.ndarray:
    """(k,) bool: nothing of the scene lies between each lifted point and its eye."""
    if len(points_m) == 0:
        return np.zeros(0, bool)
    lift = LIFT * size_m
    origins = points_m + lift * normals
    span = eyes_m - origins
    length = np.linalg.norm(span, axis=1)
    directions = span / length[:, None]
    locations, ray, _ = caster.intersects_location(origins, directions, multiple_hits=False)
    blocked = np.zeros(len(points_m), bool)
    if len(ray):
        hit = np.linalg.norm(locations - origins[ray], axis=1)
        blocked[ray[hit < length[ray]]] = True
    return ~blocked


def recount(files, camera: dict, positions_m: np.ndarray, rotations: np.ndarray, test: str,
            occlusion: bool = True) -> np.ndarray:
    """(p,) how many of the viewpoints see each patch: its centre sample (``test = "centre"``)
    or all three vertex samples (``"vertices"``)."""
    if test == "centre":
        points, owner = files.centres_m, np.arange(len(files.centres_m))
    else:
        points = files.vertex_samples_m.reshape(-1, 3)
        owner = np.repeat(np.arange(len(files.centres_m)), 3)
    normals = files.normals[owner]
    caster = trimesh.ray.ray_pyembree.RayMeshIntersector(files.scene) if trimesh.ray.has_embree \
        else trimesh.ray.ray_triangle.RayMeshIntersector(files.scene)
    size = float(np.linalg.norm(files.scene.extents))
    need = 1 if test == "centre" else 3
    counts = np.zeros(len(files.centres_m), int)
    for position, rotation in zip(positions_m, rotations):
        ok = seen_by(camera, position, rotation, points, normals)
        index = np.flatnonzero(ok)
        if occlusion:
            index = index[clear(caster, size, points[index], normals[index], np.broadcast_to(position, (len(index), 3)))]
        per_patch = np.bincount(owner[index], minlength=len(counts))
        counts += per_patch >= need
    return counts


def sample_distances(files) -> np.ndarray:
    """(p * 4,) distance of every centre and vertex sample from the written target surface."""
    points = np.concatenate([files.centres_m, files.vertex_samples_m.reshape(-1, 3)])
    _, distance, _ = trimesh.proximity.closest_point(files.target, points)
    return distance
