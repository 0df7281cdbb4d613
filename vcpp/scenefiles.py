"""Writing a scene for inspection: meshes, and the footprints GeoJSON a map adapter provides."""

from __future__ import annotations

import json
from pathlib import Path

import trimesh

from vcpp.model.scene import Scene


def write_scene_dir(scene: Scene, out_dir: Path) -> list[Path]:
    """targets.ply, obstacles.ply, scene.glb (all parts, named), footprints.geojson when known."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = [out / "targets.ply"]
    written[0].write_bytes(scene.target.export(file_type="ply"))
    if scene.obstacles:
        written.append(out / "obstacles.ply")
        written[-1].write_bytes(trimesh.util.concatenate(list(scene.obstacles)).export(file_type="ply"))
    parts = trimesh.Scene()
    for i, mesh in enumerate(scene.targets):
        parts.add_geometry(mesh, geom_name=_name(scene.target_names, i, "target"))
    for i, mesh in enumerate(scene.obstacles):
        parts.add_geometry(mesh, geom_name=_name(scene.obstacle_names, i, "obstacle"))
    written.append(out / "scene.glb")
    written[-1].write_bytes(parts.export(file_type="glb"))
    geojson = scene.summary.footprints_geojson
    if geojson:
        written.append(out / "footprints.geojson")
        written[-1].write_text(json.dumps(geojson, indent=1), encoding="utf-8")
    return written


def _name(names, i: int, kind: str) -> str:
    return names[i] if i < len(names) else f"{kind}{i}"
