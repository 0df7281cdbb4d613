"""The per-patch completeness map: patches coloured from red (nothing reconstructed) to green."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

from vcpp.atomic import atomic_open
from vcpp.model.patches import Patches


def completeness_colours(completeness: np.ndarray) -> np.ndarray:
    """(p,) in [0, 1] -> (p, 4) uint8 RGBA: red 0, yellow 0.5, green 1."""
    c = np.clip(np.asarray(completeness, float), 0.0, 1.0)
    red = np.clip(2.0 * (1.0 - c), 0.0, 1.0)
    green = np.clip(2.0 * c, 0.0, 1.0)
    rgba = np.stack([red, green, np.zeros_like(c), np.ones_like(c)], axis=1)
    return np.round(rgba * 255).astype(np.uint8)


def write_completeness_ply(patches: Patches, completeness: np.ndarray, path: Path) -> Path:
    """One unshared triangle per patch, face colour = completeness (binary PLY, atomically)."""
    vertices = patches.triangles_m.reshape(-1, 3)
    faces = np.arange(len(vertices)).reshape(-1, 3)
    mesh = trimesh.Trimesh(vertices, faces, face_colors=completeness_colours(completeness),
                           process=False)
    with atomic_open(path, binary=True) as fh:
        fh.write(mesh.export(file_type="ply"))
    return path
