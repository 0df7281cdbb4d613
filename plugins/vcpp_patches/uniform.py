"""The `uniform` patcher: the target's own surface cut into near-equal-area patches."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import trimesh

from vcpp.errors import StageError
from vcpp.model.patches import Patches, PatchSurface
from vcpp.model.scene import Scene
from vcpp.options import Annotated, Ge, Gt, Interval, Options
from vcpp.stages import PatchProblem, StageBase, StageContext

from vcpp_patches.enclosed import enclosed_pieces
from vcpp_patches.fidelity import fidelity
from vcpp_patches.partition import bisect_by_area, counts_for, split_wide
from vcpp_patches.pieces import bisect_to_edge
from vcpp_patches.regions import merge_small, smooth_regions
from vcpp_patches.samples import sample_patches

PIECES_PER_EDGE = 2  # pieces are cut to half the patch edge: about eight per patch, so areas can even out


class UniformPatcher(StageBase):
    """Patches that are regions of the target's own faces: every face is cut into pieces
    (longest-edge bisection, each piece on its face), the pieces of each smooth region (faces
    joined across edges bending less than ``feature_deg``) are split into near-equal-area patches,
    so no patch straddles a sharper edge. Sample points lie on the original faces; normals are
    the area-weighted normals of the surface each patch stands for. Give ``edge_m`` (the edge of
    an equilateral triangle of the patch area) or ``target_patches`` (counted after the left-out
    surface). Left out: faces pointing at the ground (normal within ``downward_deg`` of straight
    down) unless ``include_downward``, faces lying on the ground plane, and (``drop_enclosed``)
    surface pressed against or inside another closed solid or shell (a party wall, an inner
    shell)."""

    name: ClassVar[str] = "uniform"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        edge_m: Annotated[float, Gt(0)] | None = None
        """patch size as the edge of an equilateral triangle of the patch area, overriding target_patches (none: from target_patches)"""
        target_patches: Annotated[int, Ge(1)] | None = 1500
        """about this many patches over all target parts, counted after the left-out surface (none: edge_m sets the size)"""
        feature_deg: Annotated[float, Interval(gt=0, lt=180)] = 30.0
        """edges bending more than this dihedral angle bound smooth regions; no patch crosses one"""
        include_downward: bool = False
        """keep faces that point at the ground"""
        downward_deg: Annotated[float, Interval(ge=0, le=180)] = 30.0
        """faces within this angle of straight down count as pointing at the ground"""
        drop_enclosed: bool = True
        """leave out surface pressed against or inside another closed solid or shell (party walls, inner shells)"""

        def __post_init__(self) -> None:
            if self.edge_m is None and self.target_patches is None:
                raise ValueError("target_patches: give edge_m or target_patches for the patch size")

    def patch(self, problem: PatchProblem, ctx: StageContext) -> Patches:
        """Equal-area patches of ``problem.scene``'s targets, each within one smooth region."""
        o, scene = self.options, problem.scene
        kept_guess = sum(m.area for m in scene.targets)
        patch_m2 = self._patch_area(kept_guess)
        piece_edge = math.sqrt(4.0 * patch_m2 / math.sqrt(3.0)) / PIECES_PER_EDGE
        offsets = np.concatenate([[0], np.cumsum([len(m.faces) for m in scene.targets])])
        pieces, face, region, n_regions = [], [], [], 0
        for index, part in enumerate(scene.targets):
            labels = smooth_regions(part, o.feature_deg)
            labels = merge_small(part, labels, part.area_faces, 0.5 * patch_m2)
            tri, src = bisect_to_edge(part.triangles, piece_edge)
            pieces.append(tri)
            face.append(src + offsets[index])
            region.append(labels[src] + n_regions)
            n_regions += int(labels.max()) + 1
        pieces, face, region = np.concatenate(pieces), np.concatenate(face), np.concatenate(region)
        target = scene.target
        normals = target.face_normals[face]
        keep, excluded = self._kept(scene, pieces, normals, face)
        if not keep.any():
            raise StageError("no patches left: every target face points at the ground or lies against a solid")
        pieces, face, region, normals = pieces[keep], face[keep], region[keep], normals[keep]
        patch = self._partition(pieces, normals, region, piece_edge * PIECES_PER_EDGE)
        s = sample_patches(pieces, normals, patch, int(patch.max()) + 1)
        part = np.searchsorted(offsets, face[s.centre_piece], side="right") - 1
        fid = fidelity(target, pieces, face, s)
        info = {"method": "target faces cut by longest-edge bisection, grouped into near-equal-area "
                          "patches within smooth regions",
                "feature_deg": o.feature_deg, "target_patches": o.target_patches if o.edge_m is None else None,
                "pieces": int(len(pieces)), "regions": int(len(np.unique(region))),
                "excluded_m2": excluded, "enclosed_dropped": excluded["enclosed"],
                "area_mean_m2": float(s.areas_m2.mean()), "area_cv": float(s.areas_m2.std() / s.areas_m2.mean()),
                "area_p5_p95_m2": [float(np.percentile(s.areas_m2, 5)), float(np.percentile(s.areas_m2, 95))],
                "fidelity": fid}
        return Patches(triangles_m=s.vertices_m, normals=s.normals, part=part, centres_m=s.centres_m,
                       areas=s.areas_m2, surface=PatchSurface(triangles_m=pieces, patch=patch, face=face),
                       info=info)

    def _patch_area(self, area_m2: float) -> float:
        o = self.options
        if o.edge_m is not None:
            return math.sqrt(3.0) / 4.0 * o.edge_m ** 2
        return area_m2 / o.target_patches

    def _partition(self, pieces: np.ndarray, normals: np.ndarray, region: np.ndarray, edge_m: float) -> np.ndarray:
        """(f,) patch of each piece: each region gets its share of the patches, split by area."""
        areas = trimesh.triangles.area(pieces)
        regions, region = np.unique(region, return_inverse=True)
        region_area = np.bincount(region, weights=areas)
        if self.options.edge_m is not None:
            counts = np.maximum(1, np.round(region_area / self._patch_area(0.0))).astype(int)
        else:
            counts = counts_for(region_area, self.options.target_patches)
        first = np.concatenate([[0], np.cumsum(counts)])
        patch = np.empty(len(pieces), int)
        order = np.argsort(region, kind="stable")
        bounds = np.searchsorted(region[order], np.arange(len(regions) + 1))
        centres = pieces.mean(axis=1)
        for r in range(len(regions)):
            idx = order[bounds[r]:bounds[r + 1]]
            patch[idx] = first[r] + bisect_by_area(centres[idx], normals[idx], areas[idx], edge_m, int(counts[r]))
        return split_wide(np.unique(patch, return_inverse=True)[1], centres, normals, areas)

    def _kept(self, scene: Scene, pieces: np.ndarray, normals: np.ndarray, face: np.ndarray):
        """(f,) bool pieces kept, and the area left out per reason (m2)."""
        o = self.options
        areas = trimesh.triangles.area(pieces)
        down = np.zeros(len(pieces), bool)
        if not o.include_downward:
            down = normals[:, 2] <= -math.cos(math.radians(o.downward_deg))
        ground = np.zeros(len(pieces), bool)
        if scene.ground_z_m is not None:
            ground = np.all(np.abs(pieces[:, :, 2] - scene.ground_z_m) < 1e-6, axis=1)
        enclosed = np.zeros(len(pieces), bool)
        if o.drop_enclosed:
            rest = ~(down | ground)
            enclosed[rest] = enclosed_pieces(scene, pieces[rest], normals[rest], face[rest])
        excluded = {"downward": float(areas[down].sum()), "ground": float(areas[ground & ~down].sum()),
                    "enclosed": float(areas[enclosed].sum())}
        return ~(down | ground | enclosed), excluded
