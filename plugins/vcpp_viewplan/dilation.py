"""`dilation` sampler (thesis ch. 3, Alg. 1): uniform positions in the shell between two dilations."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from vcpp.errors import StageError
from vcpp.model.viewpoints import Viewpoints
from vcpp.options import Annotated, Ge, Gt
from vcpp.stages.base import StageBase, StageContext
from vcpp.stages.sampler import SamplingProblem

from vcpp_viewplan.candidates import FieldSamplerOptions, VoxelCache, draw
from vcpp_viewplan.voxels import SceneVoxels, jitter


class DilationSampler(StageBase):
    """Voxelise the scene, dilate the target by a sphere of the maximum and of the minimum depth,
    and draw positions uniformly in their difference, above the ground and outside every solid;
    each looks along the potential field of the patches within the inclusion distance
    (refinement rounds: of the patches still short of the requirement only)."""

    name: ClassVar[str] = "dilation"
    conformance_options: ClassVar[dict] = {"count": 150, "max_voxels": 200_000}

    @dataclass(frozen=True, kw_only=True)
    class Options(FieldSamplerOptions):
        """depth_min_m / depth_max_m: the shell's radii (default: the camera's depth range)."""

        depth_min_m: Annotated[float, Ge(0)] | None = None
        """inner radius of the shell around the target: candidates are at least this far from it (none: the camera's min depth)"""
        depth_max_m: Annotated[float, Gt(0)] | None = None
        """outer radius of the shell: candidates are at most this far from the target (none: the camera's max depth)"""

        def __post_init__(self) -> None:  # checks across fields
            super().__post_init__()
            lo, hi = self.depth_min_m, self.depth_max_m
            if lo is not None and hi is not None and lo >= hi:
                raise ValueError(f"depth_min_m: must be below depth_max_m ({lo} >= {hi})")

    def __init__(self, options=None) -> None:
        super().__init__(options)
        self._voxels = VoxelCache()

    def shell_m(self, problem: SamplingProblem) -> tuple[float, float]:
        cam = problem.camera
        lo = self.options.depth_min_m if self.options.depth_min_m is not None else cam.depth_min_m
        hi = self.options.depth_max_m if self.options.depth_max_m is not None else cam.depth_max_m
        if lo >= hi:
            raise StageError(f"dilation: depth_min_m {lo:g} must be below depth_max_m {hi:g}")
        return lo, hi

    def rounds(self) -> int:
        return self.options.rounds

    def sample(self, problem: SamplingProblem, ctx: StageContext) -> Viewpoints:
        d_min, d_max = self.shell_m(problem)
        vox = self._voxels.get(problem, d_max * 1.05, self.options)
        shell = shell_voxels(vox, d_min, d_max)
        if len(shell) == 0:
            raise StageError("dilation: the sampling shell is empty (is the target below the ground?)")
        rng = ctx.child_rng()
        return draw(
            problem, self.options, rng,
            propose=lambda k: jitter(vox.grid, rng.choice(shell, size=k), rng),
            accept=lambda pts: vox.in_shell(pts, d_min, d_max),
        )


def shell_voxels(vox: SceneVoxels, d_min: float, d_max: float) -> np.ndarray:
    """Flat indices of the voxels of D1 - D2 (Alg. 1) that are free of solids and above ground,
    widened by half a pitch so the exact distance test decides at the edges."""
    half = vox.pitch_m * 0.87
    dist = vox.target_distance_grid_m
    band = (dist <= d_max + half) & (dist >= d_min - half) & ~vox.target & ~vox.obstacle
    ground = vox.scene.ground_z_m
    if ground is not None:
        band &= (vox.grid.z_m() > ground - vox.pitch_m / 2)[None, None, :]
    return np.flatnonzero(band)
