"""Surface patches: the regions of the target whose coverage is counted, and their sample points."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np

SHRINK = 0.02
"""Vertex samples of a bare-triangle patch are pulled this far toward its centroid, so edges shared
with the neighbours do not self-occlude."""


@dataclass(frozen=True, kw_only=True, eq=False)
class PatchSurface:
    """The piece of the original target surface each patch stands for, as triangles lying on the
    target's own faces.

    triangles_m : (f, 3, 3) float  pieces of target faces (each inside one face of ``Scene.target``)
    patch       : (f,) int         the patch each piece belongs to
    face        : (f,) int         the face of ``Scene.target`` each piece lies on
    """

    triangles_m: np.ndarray
    patch: np.ndarray
    face: np.ndarray

    def __post_init__(self) -> None:
        n = len(self.triangles_m)
        if self.triangles_m.shape != (n, 3, 3) or self.patch.shape != (n,) or self.face.shape != (n,):
            raise ValueError("PatchSurface arrays must be (f,3,3), (f,) and (f,)")

    @property
    def areas_m2(self) -> np.ndarray:
        """(f,) area of each surface triangle."""
        return _areas(self.triangles_m)


@dataclass(frozen=True, kw_only=True, eq=False)
class Patches:
    """Patches, each with a centre sample, three vertex samples and a normal.

    triangles_m : (p, 3, 3) float  the three vertex samples of each patch, wound counter-clockwise
                                   about its normal (a patch that is itself a triangle: its corners)
    normals     : (p, 3) float     outward unit normals (area-weighted over the surface it stands for)
    part        : (p,) int         index of the target part each patch lies on
    centres_m   : (p, 3) float     centre samples (default: the triangles' centroids)
    areas       : (p,) float       areas in m2 (default: the triangles' areas)
    surface     : the target surface each patch stands for (None: the triangle is the surface)
    """

    triangles_m: np.ndarray
    normals: np.ndarray
    part: np.ndarray
    centres_m: np.ndarray | None = None
    areas: np.ndarray | None = None
    surface: PatchSurface | None = None
    info: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        n = len(self.triangles_m)
        if self.triangles_m.shape != (n, 3, 3) or self.normals.shape != (n, 3) or self.part.shape != (n,):
            raise ValueError("Patches arrays must be (p,3,3), (p,3) and (p,)")
        if self.centres_m is not None and self.centres_m.shape != (n, 3):
            raise ValueError("Patches.centres_m must be (p,3)")
        if self.areas is not None and self.areas.shape != (n,):
            raise ValueError("Patches.areas must be (p,)")

    def __len__(self) -> int:
        return len(self.triangles_m)

    @staticmethod
    def concat(items: Sequence["Patches"], face_offsets: Sequence[int], parts: Sequence[int],
               info: Mapping[str, Any] | None = None) -> "Patches":
        """Several patch sets as one, every sample and piece kept: set ``k``'s pieces lie on faces
        shifted by ``face_offsets[k]`` and its patches on part ``parts[k]`` of the joint scene."""
        surfaces = [p.surface for p in items]
        surface = None
        if surfaces and all(s is not None for s in surfaces):
            first = np.cumsum([0] + [len(p) for p in items[:-1]])
            surface = PatchSurface(triangles_m=np.concatenate([s.triangles_m for s in surfaces]),
                                   patch=np.concatenate([s.patch + f for s, f in zip(surfaces, first)]),
                                   face=np.concatenate([s.face + o for s, o in zip(surfaces, face_offsets)]))
        return Patches(triangles_m=np.concatenate([p.triangles_m for p in items]),
                       normals=np.concatenate([p.normals for p in items]),
                       part=np.concatenate([np.full(len(p), k, int) for p, k in zip(items, parts)]),
                       centres_m=np.concatenate([p.centers_m for p in items]),
                       areas=np.concatenate([p.areas_m2 for p in items]), surface=surface, info=dict(info or {}))

    @property
    def centers_m(self) -> np.ndarray:
        """(p, 3) centre samples."""
        return self.triangles_m.mean(axis=1) if self.centres_m is None else self.centres_m

    @property
    def areas_m2(self) -> np.ndarray:
        """(p,) areas."""
        return _areas(self.triangles_m) if self.areas is None else self.areas

    @property
    def vertex_samples_m(self) -> np.ndarray:
        """(p, 3, 3) the points the ``vertices`` visibility test uses: the vertex samples of a
        surface patch as they are (they lie on the target), a bare triangle's corners pulled
        ``SHRINK`` toward its centroid."""
        if self.surface is not None:
            return self.triangles_m
        tri = self.triangles_m
        return tri + SHRINK * (self.centers_m[:, None, :] - tri)


def _areas(tri: np.ndarray) -> np.ndarray:
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
