"""Smooth regions of a target: faces joined across edges flatter than the feature angle."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import trimesh
from scipy.sparse.csgraph import connected_components

MERGE_MAX_DEG = 45.0
"""A region too small for a patch of its own joins a neighbour only across an edge flatter than
this, so a 90 degree building corner is never straddled."""


def smooth_regions(mesh: trimesh.Trimesh, feature_deg: float) -> np.ndarray:
    """(faces,) region label: connected faces whose shared edges bend less than ``feature_deg``."""
    adjacency, angles = mesh.face_adjacency, mesh.face_adjacency_angles
    keep = angles < np.radians(feature_deg)
    return _components(len(mesh.faces), adjacency[keep])


def merge_small(mesh: trimesh.Trimesh, labels: np.ndarray, face_area_m2: np.ndarray, small_m2: float) -> np.ndarray:
    """Regions smaller than ``small_m2`` joined to the neighbour they meet at the flattest edge
    (below ``MERGE_MAX_DEG``), smallest first, until none can be joined; labels renumbered."""
    adjacency, angles = mesh.face_adjacency, np.degrees(mesh.face_adjacency_angles)
    parent = np.arange(labels.max() + 1 if len(labels) else 0)
    area = np.bincount(labels, weights=face_area_m2, minlength=len(parent))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    ok = angles < MERGE_MAX_DEG
    pairs, bends = adjacency[ok], angles[ok]
    for _ in range(8):  # a merged region may still be small: a few sweeps
        changed = False
        ra = np.array([root(i) for i in labels[pairs[:, 0]]]) if len(pairs) else np.zeros(0, int)
        rb = np.array([root(i) for i in labels[pairs[:, 1]]]) if len(pairs) else np.zeros(0, int)
        cross = ra != rb
        best: dict[int, tuple[float, int]] = {}
        for a, b, bend in zip(ra[cross], rb[cross], bends[cross]):
            for x, y in ((a, b), (b, a)):
                if area[x] < small_m2 and (x not in best or bend < best[x][0]):
                    best[x] = (bend, y)
        for x in sorted(best, key=lambda r: area[r]):
            rx, ry = root(x), root(best[x][1])
            if rx != ry and area[rx] < small_m2:
                parent[rx] = ry
                area[ry] += area[rx]
                changed = True
        if not changed:
            break
    roots = np.array([root(i) for i in range(len(parent))])
    return np.unique(roots[labels], return_inverse=True)[1]


def _components(n: int, pairs: np.ndarray) -> np.ndarray:
    graph = sp.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return connected_components(graph, directed=False)[1]
