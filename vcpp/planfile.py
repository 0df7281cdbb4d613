"""Reading a written plan folder (plan.json + scene files) back, for checkers and uploaders."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import trimesh

from vcpp.atomic import atomic_open
from vcpp.errors import InputFileError
from vcpp.model.camera import Camera
from vcpp.model.patches import Patches, PatchSurface
from vcpp.model.requirement import Requirement
from vcpp.model.scene import GeoOrigin, Scene
from vcpp.model.viewpoints import Viewpoints

PLAN_FILE = "plan.json"


def viewpoint_id(k: int) -> str:
    """The name of the k-th viewpoint in visiting order, shared by every exporter and checker."""
    return f"vp{k:04d}"

SCENE_FILES = {"targets_file": "scene/targets.ply", "obstacles_file": "scene/obstacles.ply",
               "ground_file": "scene/ground.ply", "patches_file": "scene/patches.npz"}


@dataclass(frozen=True, kw_only=True, eq=False)
class PlanRecord:
    """A plan as read from disk; ``viewpoints`` are in visiting order, ``ids`` name them."""

    directory: Path
    raw: Mapping[str, Any]
    camera: Camera
    requirement: Requirement
    viewpoints: Viewpoints
    ids: tuple[str, ...]
    scene: Scene
    patches: Patches


def write_scene_files(scene: Scene, patches: Patches, out_dir: Path) -> list[Path]:
    """Everything the visibility model saw, as docs/plan-json.md describes: scene/targets.ply
    (the target as modelled), scene/obstacles.ply and scene/ground.ply (when any), and
    scene/patches.npz (samples, normals, areas and the target faces each patch covers)."""
    folder = Path(out_dir) / "scene"
    folder.mkdir(parents=True, exist_ok=True)
    meshes = {"targets.ply": _bare(scene.targets)}
    if scene.obstacles:
        meshes["obstacles.ply"] = _bare(scene.obstacles)
    ground = scene.ground_mesh()
    if ground is not None:
        meshes["ground.ply"] = ground
    written = []
    for name, mesh in meshes.items():
        written.append(folder / name)
        with atomic_open(written[-1], binary=True) as f:
            f.write(mesh.export(file_type="ply"))
    written.append(folder / "patches.npz")
    with atomic_open(written[-1], binary=True) as f:
        np.savez_compressed(f, **patch_arrays(patches))
    return written


def patch_arrays(patches: Patches) -> dict[str, np.ndarray]:
    """The arrays of scene/patches.npz (names and shapes in docs/plan-json.md)."""
    arrays = {"triangles_m": patches.triangles_m, "normals": patches.normals, "part": patches.part,
              "centres_m": patches.centers_m, "vertex_samples_m": patches.vertex_samples_m,
              "areas_m2": patches.areas_m2}
    if patches.surface is not None:
        arrays.update(surface_triangles_m=patches.surface.triangles_m, surface_patch=patches.surface.patch,
                      surface_face=patches.surface.face)
    return arrays


def _bare(meshes) -> trimesh.Trimesh:
    """The meshes as one, geometry only (faces in order, part after part), so face indices in
    patches.npz index the written file."""
    vertices, faces, base = [], [], 0
    for mesh in meshes:
        vertices.append(np.asarray(mesh.vertices, float))
        faces.append(np.asarray(mesh.faces, np.int64) + base)
        base += len(mesh.vertices)
    return trimesh.Trimesh(np.concatenate(vertices), np.concatenate(faces), process=False)


def read_plan_dir(path: str | Path) -> PlanRecord:
    """Load a plan folder written by the plan-json exporter; errors name the missing piece."""
    directory = Path(path)
    doc = _load_json(directory / PLAN_FILE)
    try:
        cam = doc["camera"]
        camera = Camera(width_px=int(cam["width_px"]), height_px=int(cam["height_px"]),
                        fx_px=cam["fx_px"], fy_px=cam["fy_px"], cx_px=cam["cx_px"], cy_px=cam["cy_px"],
                        depth_min_m=cam["depth_min_m"], depth_max_m=cam["depth_max_m"],
                        max_incidence_rad=math.radians(cam["max_incidence_deg"]))
        req = Requirement(**doc["requirement"])
        rows = doc["viewpoints"]
        viewpoints = Viewpoints(positions_m=np.array([r["position_m"] for r in rows], float).reshape(-1, 3),
                                rotations=np.array([r["rotation"] for r in rows], float).reshape(-1, 3, 3))
        ids = tuple(str(r["id"]) for r in rows)
        scene_doc = doc["scene"]
    except (KeyError, TypeError, ValueError) as exc:
        raise InputFileError(f"{directory / PLAN_FILE}: malformed plan ({type(exc).__name__}: {exc})") from None
    scene = _read_scene(directory, scene_doc, doc.get("frame"))
    return PlanRecord(directory=directory, raw=doc, camera=camera, requirement=req,
                      viewpoints=viewpoints, ids=ids, scene=scene, patches=_read_patches(directory, scene_doc))


def _load_json(path: Path) -> dict:
    if not path.is_file():
        raise InputFileError(f"not a plan folder: {path} is missing")
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise InputFileError(f"{path}: not valid JSON ({exc})") from None


def _read_mesh(path: Path) -> trimesh.Trimesh:
    if not path.is_file():
        raise InputFileError(f"plan scene file missing: {path}")
    return trimesh.load(path, force="mesh", process=False)


def _read_scene(directory: Path, scene_doc: Mapping[str, Any], frame: Mapping | None) -> Scene:
    targets = (_read_mesh(directory / scene_doc["targets_file"]),)
    obstacles = ()
    if scene_doc.get("has_obstacles"):
        obstacles = (_read_mesh(directory / scene_doc["obstacles_file"]),)
    origin = None
    if frame:
        origin = GeoOrigin(lat_deg=frame["origin_lat_deg"], lon_deg=frame["origin_lon_deg"],
                           alt_m=frame["origin_alt_m"], alt_ref=frame.get("alt_ref", "ellipsoid"))
    return Scene(targets=targets, obstacles=obstacles, ground_z_m=scene_doc.get("ground_z_m"),
                 origin=origin, target_names=tuple(scene_doc.get("target_names", ())),
                 obstacle_names=tuple(scene_doc.get("obstacle_names", ())))


def _read_patches(directory: Path, scene_doc: Mapping[str, Any]) -> Patches:
    path = directory / scene_doc["patches_file"]
    if not path.is_file():
        raise InputFileError(f"plan scene file missing: {path}")
    with np.load(path) as data:
        surface = None
        if "surface_face" in data:
            surface = PatchSurface(triangles_m=data["surface_triangles_m"], patch=data["surface_patch"],
                                   face=data["surface_face"])
        return Patches(triangles_m=data["triangles_m"], normals=data["normals"], part=data["part"],
                       centres_m=data["centres_m"] if "centres_m" in data else None,
                       areas=data["areas_m2"] if "areas_m2" in data else None, surface=surface)
