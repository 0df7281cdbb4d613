"""Surface no camera can see: pressed against, or inside, another closed solid or shell."""

from __future__ import annotations

import numpy as np
import trimesh
from trimesh.graph import connected_component_labels

from vcpp.model.scene import Scene

MAX_SHELLS = 500  # closed shells tested per target (a scan may hold thousands of specks)


def enclosed_pieces(scene: Scene, pieces_m: np.ndarray, normals: np.ndarray, face: np.ndarray) -> np.ndarray:
    """(f,) bool: a point just off the piece (a ten-thousandth of the target's size along its
    normal) lies inside a closed shell of the target other than its own, or inside a closed
    obstacle: a party wall shared with a neighbour, an inner shell hidden by an outer one."""
    lo, hi = scene.target.bounds
    probe = pieces_m.mean(axis=1) + max(1e-4 * float(np.linalg.norm(hi - lo)), 1e-4) * normals
    hidden = np.zeros(len(pieces_m), bool)
    for own_faces, solid in _closed_solids(scene):
        box_lo, box_hi = solid.bounds
        near = ~hidden & np.all((probe >= box_lo) & (probe <= box_hi), axis=1)
        if own_faces is not None:
            near &= ~np.isin(face, own_faces)
        if near.any():
            hidden[np.flatnonzero(near)[solid.contains(probe[near])]] = True
    return hidden


def _closed_solids(scene: Scene):
    """(faces of ``scene.target`` forming the solid or None for an obstacle, watertight mesh)."""
    target = scene.target
    labels = connected_component_labels(target.face_adjacency, node_count=len(target.faces))
    sizes = np.bincount(labels)
    shells = [s for s in np.argsort(-sizes)[:MAX_SHELLS] if sizes[s] >= 4]
    for s in shells:
        faces = np.flatnonzero(labels == s)
        mesh = trimesh.Trimesh(target.vertices, target.faces[faces], process=False)  # no visuals copied
        if mesh.is_watertight and mesh.volume > 0:
            yield faces, mesh
    for obstacle in scene.obstacles:
        if obstacle.is_watertight:
            yield None, obstacle
