"""Fixtures: plan folders in the plan-json layout (a box building, ring flights), COLMAP models."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pycolmap
import pytest
import trimesh

from vcpp.model.patches import Patches
from vcpp.model.scene import Scene
from vcpp.model.viewpoints import rotations_looking
from vcpp.planfile import SCENE_FILES, write_scene_files
from vcpp_recon.align import Similarity
from vcpp_recon.plan_input import PlanInput
from vcpp_recon.surface import sample_patches

BOX_EXTENTS_M = (20.0, 12.0, 10.0)


def box_building() -> trimesh.Trimesh:
    box = trimesh.creation.box(extents=BOX_EXTENTS_M)
    box.apply_translation([0.0, 0.0, BOX_EXTENTS_M[2] / 2.0])
    return box


def box_patches(edge_m: float = 1.0) -> dict[str, np.ndarray]:
    """Triangles of about ``edge_m`` on the box's walls and roof (not its base)."""
    box = box_building()
    vertices, faces = trimesh.remesh.subdivide_to_size(box.vertices, box.faces, max_edge=edge_m)
    triangles = vertices[faces]
    normals = trimesh.triangles.normals(triangles)[0]
    keep = normals[:, 2] > -0.5
    return {"triangles_m": triangles[keep], "normals": normals[keep],
            "part": np.zeros(int(keep.sum()), int)}


def ring_viewpoints(n_per_ring: int = 18, radius_m: float = 30.0,
                    heights_m: tuple[float, ...] = (4.0, 16.0)) -> tuple[np.ndarray, np.ndarray]:
    positions, rotations = [], []
    look_at = np.array([0.0, 0.0, BOX_EXTENTS_M[2] * 0.45])
    for ring, h in enumerate(heights_m):
        for k in range(n_per_ring):
            a = 2 * math.pi * (k + 0.5 * ring) / n_per_ring
            p = np.array([radius_m * math.cos(a), radius_m * math.sin(a), h])
            positions.append(p)
            rotations.append(rotations_looking(look_at - p)[0])
    return np.array(positions), np.array(rotations)


def write_plan(plan_dir: Path, positions: np.ndarray, rotations: np.ndarray,
               width_px: int = 400, height_px: int = 300, hfov_deg: float = 70.0,
               ids: list | None = None) -> Path:
    """A plan folder in the plan-json exporter's layout (plan.json + scene/), ids vp0000...."""
    plan_dir.mkdir(parents=True, exist_ok=True)
    write_scene_files(Scene(targets=(box_building(),), ground_z_m=0.0), Patches(**box_patches()), plan_dir)
    fx = width_px / (2 * math.tan(math.radians(hfov_deg) / 2))
    ids = [f"vp{k:04d}" for k in range(len(positions))] if ids is None else ids
    plan = {
        "vcpp_version": "test",
        "frame": {"origin_lat_deg": 47.0, "origin_lon_deg": 8.0, "origin_alt_m": 400.0,
                  "alt_ref": "ellipsoid"},
        "camera": {"width_px": width_px, "height_px": height_px, "fx_px": fx, "fy_px": fx,
                   "cx_px": width_px / 2, "cy_px": height_px / 2, "depth_min_m": 1.0,
                   "depth_max_m": 80.0, "max_incidence_deg": 75.0},
        "requirement": {"multiplicity": 2, "ratio": 1.0},
        "viewpoints": [{"id": i, "position_m": p.tolist(), "rotation": r.tolist()}
                       for i, p, r in zip(ids, positions, rotations)],
        "scene": {**SCENE_FILES, "has_obstacles": False, "ground_z_m": 0.0},
    }
    (plan_dir / "plan.json").write_text(json.dumps(plan, indent=1))
    return plan_dir


@pytest.fixture
def ring_plan(tmp_path: Path) -> Path:
    positions, rotations = ring_viewpoints()
    return write_plan(tmp_path / "plan", positions, rotations)


def synthetic_model(plan: PlanInput, keep: np.ndarray, model_from_plan: Similarity,
                    point_mask=None, n_points: int = 3000, names=None, seed: int = 0,
                    centre_offsets_m: np.ndarray | None = None) -> pycolmap.Reconstruction:
    """Cameras ``keep`` of the plan and points sampled on the patches (optionally only where
    ``point_mask(points)`` is True), all moved into a model frame by ``model_from_plan``.
    Each point is observed by every kept camera it projects into (no occlusion test).
    ``centre_offsets_m`` (len(keep), 3): errors added to the camera centres (plan frame)."""
    rng = np.random.default_rng(seed)
    points = sample_patches(plan.patches, rng, n_points).points_m
    if point_mask is not None:
        points = points[point_mask(points)]
    cam = plan.camera
    rec = pycolmap.Reconstruction()
    rec.add_camera_with_trivial_rig(pycolmap.Camera(
        model="PINHOLE", width=cam.width_px, height=cam.height_px,
        params=[cam.fx_px, cam.fy_px, cam.cx_px, cam.cy_px], camera_id=1))
    tracks: dict[int, list] = {}
    for image_id, k in enumerate(keep, start=1):
        c, r = plan.viewpoints.positions_m[k], plan.viewpoints.rotations[k]
        x = (points - c) @ r  # camera coordinates (x_cam = R^T (X - C))
        u = cam.fx_px * x[:, 0] / x[:, 2] + cam.cx_px
        v = cam.fy_px * x[:, 1] / x[:, 2] + cam.cy_px
        seen = np.flatnonzero((x[:, 2] > 0.1) & (u >= 0) & (u < cam.width_px) & (v >= 0) & (v < cam.height_px))
        name = f"{plan.ids[k]}.jpg" if names is None else names[image_id - 1]
        image = pycolmap.Image(name=name, keypoints=np.stack([u[seen], v[seen]], axis=1),
                               camera_id=1, image_id=image_id)
        r_m = model_from_plan.rotation @ r
        offset = 0.0 if centre_offsets_m is None else centre_offsets_m[image_id - 1]
        c_m = model_from_plan.points((c + offset)[None])[0]
        rec.add_image_with_trivial_frame(image, pycolmap.Rigid3d(
            pycolmap.Rotation3d(r_m.T), -r_m.T @ c_m))
        for idx, p in enumerate(seen):
            tracks.setdefault(int(p), []).append(pycolmap.TrackElement(image_id, idx))
    moved = model_from_plan.points(points)
    for p, elements in tracks.items():
        if len(elements) >= 2:
            rec.add_point3D(moved[p], pycolmap.Track(elements))
    return rec


@pytest.fixture(scope="session", name="synthetic_model")
def synthetic_model_fixture():
    return synthetic_model


@pytest.fixture(scope="session")
def ring_views() -> tuple[np.ndarray, np.ndarray]:
    """The 36-view two-ring flight around the box (positions, camera-to-world rotations)."""
    return ring_viewpoints()


@pytest.fixture(scope="session", name="write_plan")
def write_plan_fixture():
    return write_plan
