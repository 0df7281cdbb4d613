"""plan.glb: the same layers as a glTF binary scene (trimesh), for Blender, three.js or any viewer."""

from __future__ import annotations

import numpy as np
import trimesh

from vcpp.view.html import PATH_COLOURS
from vcpp.view.layers import CLASSES, Layers


def _rgba(hex_colour: str, alpha: int = 255) -> list[int]:
    return [int(hex_colour[i:i + 2], 16) for i in (1, 3, 5)] + [alpha]


def scene(layers: Layers) -> trimesh.Scene:
    """Named nodes: target, obstacles, patches_<class>, frustums, path_<k>, home."""
    out = trimesh.Scene()
    target = layers.targets.copy()
    target.visual.face_colors = _rgba("#bbbbbb", 96)
    out.add_geometry(target, node_name="target", geom_name="target")
    if layers.obstacles is not None:
        obstacles = layers.obstacles.copy()
        obstacles.visual.face_colors = _rgba("#6b7b8c", 160)
        out.add_geometry(obstacles, node_name="obstacles", geom_name="obstacles")
    for k, (label, colour) in enumerate(CLASSES):
        tris = layers.patches_m[layers.patch_class == k]
        if len(tris):
            mesh = trimesh.Trimesh(vertices=tris.reshape(-1, 3), faces=np.arange(3 * len(tris)).reshape(-1, 3),
                                   process=False)
            mesh.visual.vertex_colors = np.tile(_rgba(colour), (len(mesh.vertices), 1))
            name = "patches_" + label.split(" (")[0].replace(",", "").replace(" ", "_")
            out.add_geometry(mesh, node_name=name, geom_name=name)
    if len(layers.frustums_m):
        edges = [[0, 1], [0, 2], [0, 3], [0, 4], [1, 2], [2, 3], [3, 4], [4, 1]]
        segments = np.concatenate([f[edges] for f in layers.frustums_m])
        out.add_geometry(trimesh.load_path(segments), node_name="frustums", geom_name="frustums")
    for s, path in enumerate(layers.paths_m):
        line = trimesh.load_path(path)
        line.colors = np.tile(_rgba(PATH_COLOURS[s % len(PATH_COLOURS)]), (len(line.entities), 1))
        out.add_geometry(line, node_name=f"path_{s + 1}", geom_name=f"path_{s + 1}")
    for k, point in enumerate(layers.homes_m):
        home = trimesh.creation.icosphere(radius=0.01 * max(layers.targets.scale, 1.0))
        home.apply_translation(point)
        home.visual.face_colors = _rgba("#000000")
        name = "home" if k == 0 else f"home_{k + 1}"
        out.add_geometry(home, node_name=name, geom_name=name)
    return out


def glb_bytes(layers: Layers) -> bytes:
    return scene(layers).export(file_type="glb")
