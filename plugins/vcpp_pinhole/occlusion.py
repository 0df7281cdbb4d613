"""Line-of-sight tests with Embree occlusion rays (embreex), in a precision-safe local frame."""

from __future__ import annotations

import numpy as np
from embreex import rtcore_scene
from embreex.mesh_construction import TriangleMesh


class Occluders:
    """Everything that blocks sight, as one Embree scene built from (t, 3, 3) triangles.
    Coordinates are shifted to the scene's lower corner before the float32 conversion Embree
    needs; vertices the triangles share are passed once."""

    def __init__(self, triangles_m: np.ndarray):
        corners = np.asarray(triangles_m, float).reshape(-1, 3)
        self.shift = corners.min(axis=0)
        self.size_m = float(np.linalg.norm(corners.max(axis=0) - self.shift)) or 1.0
        self.lift_m = 2e-5 * self.size_m  # rays start this far off the surface, along its normal
        vertices, faces = shared_vertices(corners)
        self.scene = rtcore_scene.EmbreeScene()
        TriangleMesh(scene=self.scene, vertices=(vertices - self.shift).astype(np.float32),
                     indices=faces.reshape(-1, 3).astype(np.int32))

    def rays(self, points_m: np.ndarray, normals: np.ndarray, eyes_m: np.ndarray):
        """Occlusion rays from each surface point (lifted off the surface along its normal) to its
        eye: (origins, unit directions, lengths), float32, in the shifted frame."""
        lift = self.lift_m
        origins = points_m + lift * normals - self.shift
        to_eye = eyes_m - self.shift - origins
        length = np.linalg.norm(to_eye, axis=1)
        directions = to_eye / np.maximum(length, 1e-12)[:, None]
        return (origins.astype(np.float32), directions.astype(np.float32),
                np.maximum(length - lift, 0.0).astype(np.float32))

    def hits(self, origins: np.ndarray, directions: np.ndarray, lengths: np.ndarray) -> np.ndarray:
        """(k,) int32, Embree's answer per ray: -1 when nothing lies between its origin and end."""
        if len(origins) == 0:
            return np.zeros(0, np.int32)
        return self.scene.run(np.ascontiguousarray(origins), np.ascontiguousarray(directions),
                              dists=np.ascontiguousarray(lengths), query="OCCLUDED")

    def blocked(self, origins: np.ndarray, directions: np.ndarray, lengths: np.ndarray) -> np.ndarray:
        """(k,) bool: something lies between each origin and the end of its ray."""
        return self.hits(origins, directions, lengths) != -1


def shared_vertices(corners: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bit-identical corners merged: (vertices, index of each corner). embreex copies the
    arrays element by element, so fewer vertices build the scene faster. A hash groups the
    corners; any hash collision is caught and the corners are then kept as they are."""
    bits = np.ascontiguousarray(corners, np.float64).view(np.uint64)
    key = bits[:, 0]
    for axis in (1, 2):  # splitmix64-style mixing of the three coordinates' bit patterns
        key = (key ^ (key >> np.uint64(31))) * np.uint64(0xBF58476D1CE4E5B9) + bits[:, axis]
    key = (key ^ (key >> np.uint64(29))) * np.uint64(0x94D049BB133111EB)
    _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    if not np.array_equal(bits[first][inverse], bits):
        return corners, np.arange(len(corners))
    return corners[first], inverse
