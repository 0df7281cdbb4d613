"""What the voxel samplers share: their common options, the voxel cache and the draw loop."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from vcpp.model.viewpoints import Viewpoints
from vcpp.options import Annotated, Ge, Gt, Options
from vcpp.stages.sampler import SamplingProblem

from vcpp_viewplan.field import attraction, perturb
from vcpp_viewplan.voxels import SceneVoxels

MAX_ATTEMPTS = 30
"""Proposal batches tried before a sampler returns fewer candidates than asked for."""


@dataclass(frozen=True, kw_only=True)
class FieldSamplerOptions(Options):
    """The voxel samplers' shared options: how many candidates per round, how the potential
    field aims them, and the voxel grid."""

    count: Annotated[int, Ge(1)] = 2000
    """candidates drawn in the first round"""
    refine_count: Annotated[int, Ge(1)] | None = None
    """candidates drawn in each later round, around the patches still short of the requirement (none: count / 2)"""
    rounds: Annotated[int, Ge(1)] = 1
    """solve-and-resample rounds (thesis 3.2.4 uses 3)"""
    inclusion_m: Annotated[float, Gt(0)] | None = None
    """potential-field inclusion distance d_max: patches farther than this do not attract a candidate (none: the camera's max depth)"""
    direction_sigma: Annotated[float, Ge(0)] = 0.1
    """std of the Gaussian noise added to the unit viewing direction (thesis Eq. 3.3)"""
    facing_only: bool = True
    """only patches facing a candidate attract it (false: the thesis's plain sum over all patches)"""
    voxel_m: Annotated[float, Gt(0)] | None = None
    """voxel pitch of the scene grid (none: the finest within max_voxels)"""
    max_voxels: Annotated[int, Ge(1)] = 2_000_000
    """largest voxel grid: bounds memory and sets the pitch when voxel_m is none"""

    def round_count(self, round_index: int) -> int:
        if round_index == 0:
            return self.count
        return self.refine_count if self.refine_count is not None else max(1, self.count // 2)


class VoxelCache:
    """One SceneVoxels per (scene, margin, pitch): refinement rounds reuse it."""

    def __init__(self) -> None:
        self._key: tuple | None = None
        self._value: SceneVoxels | None = None

    def get(self, problem: SamplingProblem, margin_m: float, options: FieldSamplerOptions) -> SceneVoxels:
        key = (id(problem.scene), round(margin_m, 9), options.voxel_m, options.max_voxels)
        if key != self._key:
            self._value = SceneVoxels(problem.scene, margin_m, options.voxel_m, options.max_voxels)
            self._key = key
        return self._value


def draw(
    problem: SamplingProblem, options: FieldSamplerOptions, rng: np.random.Generator,
    propose: Callable[[int], np.ndarray], accept: Callable[[np.ndarray], np.ndarray],
) -> Viewpoints:
    """Candidates from proposed positions that ``accept`` and ``problem.admissible`` allow and
    some (focused) patch attracts; directions by the potential field, then perturbed."""
    want = options.round_count(problem.round_index)
    inclusion = options.inclusion_m or problem.camera.depth_max_m
    weights = patch_weights(problem)
    centers, normals = problem.patches.centers_m, problem.patches.normals
    got_p, got_d, have = [], [], 0
    for _ in range(MAX_ATTEMPTS):
        if have >= want:
            break
        pts = propose(max(64, 2 * (want - have)))
        ok = np.asarray(accept(pts), bool)
        if ok.any():
            ok[ok] = np.asarray(problem.admissible(pts[ok]), bool)
        pts = pts[ok]
        dirs, pulled = attraction(pts, centers, normals, weights, inclusion, options.facing_only)
        got_p.append(pts[pulled])
        got_d.append(dirs[pulled])
        have += int(pulled.sum())
    if have == 0:
        return Viewpoints.empty()
    pos = np.concatenate(got_p)[:want]
    dirs = perturb(np.concatenate(got_d)[:want], options.direction_sigma, rng)
    return Viewpoints.looking(pos, dirs)


def patch_weights(problem: SamplingProblem) -> np.ndarray:
    """Attraction weight per patch: its area relative to the mean, times the round's focus."""
    area = problem.patches.areas_m2
    w = area / max(float(area.mean()), 1e-12)
    if problem.focus is not None:
        w = w * np.asarray(problem.focus, float)
    return w

