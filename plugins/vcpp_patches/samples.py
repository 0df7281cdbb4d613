"""Sample points and normals of patches made of pieces of the target surface."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh

CORNER_PULL = 0.1  # vertex-sample candidates: piece corners pulled this far toward the piece's centroid


@dataclass(frozen=True)
class Sampled:
    centres_m: np.ndarray  # (p, 3) on the surface
    vertices_m: np.ndarray  # (p, 3, 3) on the surface, counter-clockwise about the normal
    normals: np.ndarray  # (p, 3) area-weighted unit normals
    areas_m2: np.ndarray  # (p,)
    normal_dev_deg: np.ndarray  # (p,) widest angle between the patch normal and a piece's normal
    centre_piece: np.ndarray  # (p,) the piece each centre sample lies on
    vertex_piece: np.ndarray  # (p, 3) the piece each vertex sample lies on


def sample_patches(pieces_m: np.ndarray, piece_normals: np.ndarray, patch: np.ndarray, n_patches: int) -> Sampled:
    """Centre sample: the point of the patch's own pieces closest to their area-weighted centroid.
    Vertex samples: of the pieces' corners (pulled ``CORNER_PULL`` inward, so inside a piece),
    the farthest from the centre in three directions 120 degrees apart about the normal."""
    areas = trimesh.triangles.area(pieces_m)
    area = np.bincount(patch, weights=areas, minlength=n_patches)
    weighted = piece_normals * areas[:, None]
    normal = np.stack([np.bincount(patch, weights=weighted[:, k], minlength=n_patches) for k in range(3)], axis=1)
    length = np.linalg.norm(normal, axis=1)
    largest = _arg_best(patch, areas, n_patches)
    normal = np.where(length[:, None] > 1e-9 * np.maximum(area, 1e-30)[:, None], normal, piece_normals[largest])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    centroid_w = pieces_m.mean(axis=1) * areas[:, None]
    centroid = np.stack([np.bincount(patch, weights=centroid_w[:, k], minlength=n_patches) for k in range(3)], axis=1)
    centroid /= np.maximum(area, 1e-300)[:, None]
    closest = trimesh.triangles.closest_point(pieces_m, centroid[patch])
    nearest = _arg_best(patch, -np.linalg.norm(closest - centroid[patch], axis=1), n_patches)
    centres = closest[nearest]
    vertices, vertex_piece = _vertex_samples(pieces_m, patch, centres, normal, n_patches)
    cosines = np.clip(np.einsum("ij,ij->i", piece_normals, normal[patch]), -1.0, 1.0)
    dev = np.zeros(n_patches)
    np.maximum.at(dev, patch, np.degrees(np.arccos(cosines)))
    return Sampled(centres, vertices, normal, area, dev, nearest, vertex_piece)


def _vertex_samples(pieces_m, patch, centres, normal, n_patches) -> tuple[np.ndarray, np.ndarray]:
    corners = pieces_m + CORNER_PULL * (pieces_m.mean(axis=1, keepdims=True) - pieces_m)
    corners = corners.reshape(-1, 3)
    owner = np.repeat(patch, 3)
    u = np.cross(normal, np.where(np.abs(normal[:, [2]]) < 0.9, [[0.0, 0.0, 1.0]], [[1.0, 0.0, 0.0]]))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    v = np.cross(normal, u)
    out, piece = np.empty((n_patches, 3, 3)), np.empty((n_patches, 3), int)
    for k, angle in enumerate(np.radians([90.0, 210.0, 330.0])):  # counter-clockwise about the normal
        direction = np.cos(angle) * u + np.sin(angle) * v
        score = np.einsum("ij,ij->i", corners - centres[owner], direction[owner])
        best = _arg_best(owner, score, n_patches)
        out[:, k], piece[:, k] = corners[best], best // 3
    return out, piece


def _arg_best(group: np.ndarray, score: np.ndarray, n_groups: int) -> np.ndarray:
    """(n_groups,) index of the highest ``score`` within each group (every group non-empty)."""
    order = np.lexsort((score, group))
    last = np.searchsorted(group[order], np.arange(n_groups), side="right") - 1
    return order[last]
