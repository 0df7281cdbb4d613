"""The `uniform` patcher: target surfaces as near-equal-area triangles of a chosen size."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import trimesh

from vcpp.errors import StageError
from vcpp.model.patches import Patches
from vcpp.model.scene import Scene
from vcpp.options import Options
from vcpp.stages import StageBase, StageContext

from vcpp_patches.remesh import remesh, remesh_to_count


class UniformPatcher(StageBase):
    """Isotropic remeshing (MeshLab) of every target part; give ``edge_m`` or ``target_patches``
    (split over the parts by area). Faces pointing at the ground (normal within ``downward_deg``
    of straight down) are left out unless ``include_downward``; so are faces lying on the ground
    plane, which no camera can see, and (``drop_enclosed``) faces pressed against another closed
    solid — a party wall shared with a neighbouring building or another part."""

    name: ClassVar[str] = "uniform"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        edge_m: float | None = None
        """target patch edge length (overrides target_patches)"""
        target_patches: int | None = 1500
        """about this many patches over all target parts"""
        feature_deg: float = 60.0
        """edges sharper than this dihedral angle are kept by the remeshing"""
        iterations: int = 10
        """isotropic remeshing iterations"""
        include_downward: bool = False
        """keep faces that point at the ground"""
        downward_deg: float = 30.0
        """faces within this angle of straight down count as pointing at the ground"""
        drop_enclosed: bool = True
        """leave out faces pressed against another closed solid (party walls)"""

        def __post_init__(self) -> None:
            if self.edge_m is not None and self.edge_m <= 0:
                raise ValueError(f"edge_m must be positive, got {self.edge_m}")
            if self.target_patches is not None and self.target_patches < 1:
                raise ValueError(f"target_patches must be >= 1, got {self.target_patches}")
            if self.iterations < 1:
                raise ValueError(f"iterations must be >= 1, got {self.iterations}")

    def patch(self, scene: Scene, ctx: StageContext) -> Patches:
        o = self.options
        total_area = sum(m.area for m in scene.targets)
        tris, normals, parts = [], [], []
        for index, part in enumerate(scene.targets):
            mesh = self._remesh(part, total_area)
            keep = self._visible_faces(mesh, scene.ground_z_m)
            tris.append(mesh.triangles[keep])
            normals.append(mesh.face_normals[keep])
            parts.append(np.full(int(keep.sum()), index))
        triangles, normals, parts = np.concatenate(tris), np.concatenate(normals), np.concatenate(parts)
        enclosed = self._enclosed(scene, triangles.mean(axis=1), normals, parts)
        triangles, normals, parts = triangles[~enclosed], normals[~enclosed], parts[~enclosed]
        if len(triangles) == 0:
            raise StageError("no patches left: every target face points at the ground or lies against a solid")
        areas = trimesh.triangles.area(triangles)
        return Patches(triangles_m=triangles, normals=normals, part=parts,
                       info={"method": "MeshLab isotropic explicit remeshing",
                             "enclosed_dropped": int(enclosed.sum()),
                             "area_mean_m2": float(areas.mean()),
                             "area_cv": float(areas.std() / areas.mean()),
                             "area_p5_p95_m2": [float(np.percentile(areas, 5)), float(np.percentile(areas, 95))]})

    def _remesh(self, part: trimesh.Trimesh, total_area: float) -> trimesh.Trimesh:
        o = self.options
        if o.edge_m is not None:
            return remesh(part, o.edge_m, o.feature_deg, o.iterations)
        share = max(1, round(o.target_patches * part.area / total_area))
        return remesh_to_count(part, share, o.feature_deg, o.iterations)

    def _enclosed(self, scene: Scene, centres: np.ndarray, normals: np.ndarray, parts: np.ndarray) -> np.ndarray:
        """(p,) bool: a point just off the patch (a twentieth of its size) lies inside another
        closed target part or obstacle, so no camera can ever see the patch."""
        hidden = np.zeros(len(centres), bool)
        if not self.options.drop_enclosed:
            return hidden
        solids = [(i, m) for i, m in enumerate(scene.targets)] + [(-1, m) for m in scene.obstacles]
        for index, solid in solids:
            if not solid.is_watertight:
                continue
            lo, hi = solid.bounds
            probe = centres + self._probe_m(scene) * normals
            near = (parts != index) & np.all((probe >= lo) & (probe <= hi), axis=1) & ~hidden
            if near.any():
                hidden[np.flatnonzero(near)[solid.contains(probe[near])]] = True
        return hidden

    def _probe_m(self, scene: Scene) -> float:
        lo, hi = scene.target.bounds
        return max(1e-4 * float(np.linalg.norm(hi - lo)), 1e-4)

    def _visible_faces(self, mesh: trimesh.Trimesh, ground_z_m: float | None) -> np.ndarray:
        keep = np.ones(len(mesh.faces), bool)
        if not self.options.include_downward:
            keep &= mesh.face_normals[:, 2] > -math.cos(math.radians(self.options.downward_deg))
        if ground_z_m is not None:
            on_ground = np.all(np.abs(mesh.triangles[:, :, 2] - ground_z_m) < 1e-6, axis=1)
            keep &= ~on_ground
        return keep
