"""How faithfully patches stand for the target: sample distances and normal deviations."""

from __future__ import annotations

import numpy as np
import trimesh


def fidelity(target: trimesh.Trimesh, pieces_m: np.ndarray, face: np.ndarray, sampled) -> dict[str, float]:
    """Distance of every sample point from the target face its piece lies on (max, 95th
    percentile), and the widest angle between a patch normal and the faces it covers."""
    piece = np.concatenate([sampled.centre_piece, sampled.vertex_piece.ravel()])
    points = np.concatenate([sampled.centres_m, sampled.vertices_m.reshape(-1, 3)])
    on_face = trimesh.triangles.closest_point(target.triangles[face[piece]], points)
    dist = np.linalg.norm(on_face - points, axis=1)
    dev = sampled.normal_dev_deg
    return {"sample_distance_max_m": float(dist.max()), "sample_distance_p95_m": float(np.percentile(dist, 95)),
            "normal_deviation_max_deg": float(dev.max()), "normal_deviation_p95_deg": float(np.percentile(dev, 95)),
            "samples": int(len(points))}
