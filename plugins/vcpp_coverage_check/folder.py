"""A plan folder read straight from its documented files (docs/plan-json.md), not through vcpp."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from vcpp.errors import InputFileError


@dataclass(frozen=True)
class PlanFiles:
    doc: dict
    scene: trimesh.Trimesh  # everything that blocks sight: target, obstacles, ground
    target: trimesh.Trimesh
    centres_m: np.ndarray  # (p, 3)
    vertex_samples_m: np.ndarray  # (p, 3, 3)
    normals: np.ndarray  # (p, 3)
    areas_m2: np.ndarray  # (p,)
    surface: dict | None  # surface_triangles_m / surface_patch / surface_face, when written


def read_plan_files(folder: Path) -> PlanFiles:
    path = folder / "plan.json"
    if not path.is_file():
        raise InputFileError(f"not a plan folder: {path} is missing")
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
        files = doc["scene"]
        target = _mesh(folder / files["targets_file"])
        blocking = [target]
        for key in ("obstacles_file", "ground_file"):
            if files.get(key) and (folder / files[key]).is_file():
                blocking.append(_mesh(folder / files[key]))
            elif key == "obstacles_file" and files.get("has_obstacles"):
                raise InputFileError(f"plan scene file missing: {folder / files[key]}")
        if files.get("ground_z_m") is not None and not files.get("ground_file"):
            raise InputFileError(f"{path}: the plan has a ground but no scene/ground.ply (written by an older vcpp)")
        patches_path = folder / files["patches_file"]
        with np.load(patches_path) as data:
            arrays = {k: data[k] for k in data.files}
    except (KeyError, TypeError) as exc:
        raise InputFileError(f"{path}: malformed plan (no {exc})") from None
    except (OSError, ValueError) as exc:
        raise InputFileError(f"{folder}: unreadable plan file ({exc})") from None
    for key in ("centres_m", "vertex_samples_m", "normals", "areas_m2"):
        if key not in arrays:
            raise InputFileError(f"{patches_path}: no '{key}' array (written by an older vcpp)")
    surface = ({k: arrays[k] for k in ("surface_triangles_m", "surface_patch", "surface_face")}
               if "surface_face" in arrays else None)
    scene = trimesh.Trimesh(np.concatenate([m.vertices for m in blocking]),
                            np.concatenate(_offset_faces(blocking)), process=False)
    return PlanFiles(doc, scene, target, arrays["centres_m"], arrays["vertex_samples_m"], arrays["normals"],
                     arrays["areas_m2"], surface)


def _mesh(path: Path) -> trimesh.Trimesh:
    if not path.is_file():
        raise InputFileError(f"plan scene file missing: {path}")
    return trimesh.load(path, force="mesh", process=False)


def _offset_faces(meshes) -> list[np.ndarray]:
    out, base = [], 0
    for m in meshes:
        out.append(np.asarray(m.faces) + base)
        base += len(m.vertices)
    return out
