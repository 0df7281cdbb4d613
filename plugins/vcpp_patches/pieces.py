"""Target faces cut into pieces no longer than a given edge, each piece lying on its own face."""

from __future__ import annotations

import numpy as np


def bisect_to_edge(triangles_m: np.ndarray, max_edge_m: float, max_pieces: int = 4_000_000) -> tuple[np.ndarray, np.ndarray]:
    """(pieces (f, 3, 3), source triangle of each piece): every triangle whose longest edge is
    over ``max_edge_m`` is halved at that edge's midpoint until none is. Longest-edge bisection
    keeps a long sliver (an OSM wall) to about area / edge^2 pieces, where the 4-way midpoint
    split of ``trimesh.remesh.subdivide_to_size`` keeps the aspect ratio and multiplies the
    count by 4 per level. The pieces are not a conforming mesh (none is needed: each one only has
    to lie on its source face)."""
    tri = np.asarray(triangles_m, float)
    source = np.arange(len(tri))
    done_tri, done_src = [], []
    while len(tri):
        edges = np.linalg.norm(tri[:, [1, 2, 0]] - tri, axis=2)  # edge k runs from corner k to k+1
        longest = edges.argmax(axis=1)
        split = edges[np.arange(len(tri)), longest] > max_edge_m
        done_tri.append(tri[~split])
        done_src.append(source[~split])
        tri, source, longest = tri[split], source[split], longest[split]
        if not len(tri):
            break
        if sum(len(t) for t in done_tri) + 2 * len(tri) > max_pieces:
            raise ValueError(f"more than {max_pieces:,} pieces: the patch size is too small for this target")
        roll = (np.arange(3)[None, :] + longest[:, None]) % 3  # corners a, b (the long edge), c
        t = np.take_along_axis(tri, roll[:, :, None], axis=1)
        a, b, c = t[:, 0], t[:, 1], t[:, 2]
        m = 0.5 * (a + b)
        tri = np.concatenate([np.stack([a, m, c], axis=1), np.stack([m, b, c], axis=1)])
        source = np.concatenate([source, source])
    return np.concatenate(done_tri), np.concatenate(done_src)
