"""`medial` sampler (thesis ch. 4.2.1): Gaussian sampling around the medial object of the dilated volume."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Literal

import numpy as np
from scipy import ndimage

from vcpp.errors import StageError
from vcpp.model.viewpoints import Viewpoints
from vcpp.options import Annotated, Ge, Gt, Interval
from vcpp.stages.base import StageBase, StageContext
from vcpp.stages.sampler import SamplingProblem

from vcpp_viewplan.candidates import FieldSamplerOptions, VoxelCache, draw
from vcpp_viewplan.field import attraction
from vcpp_viewplan.voxels import SceneVoxels


class MedialSampler(StageBase):
    """Dilate the voxelised target with a cube of ``dilation`` x the maximum depth (half-width),
    take the dilated volume minus the target (above the ground, outside obstacles), compute its
    medial object, keep the medial points some patch faces within the maximum depth, thin them
    to one per ``spacing_m`` cell, and draw candidates from N(medial point, sigma_m^2 I) around
    randomly chosen medial points; directions from the potential field.

    ``skeleton = "ridge"`` (default) takes the medial object as the voxels equidistant (within a
    voxel) from the target and from the volume's outer boundary (the dilation's surface and the
    ground): the part of the medial object that faces the target, about dilation/2 x max depth
    away. ``"thin"`` uses scikit-image's 3-D thinning (Lee 1994) of the whole volume instead,
    as the thesis's "Skeleton Sandbox" did; it is slower and also keeps medial sheets that lie
    between target parts.
    """

    name: ClassVar[str] = "medial"
    conformance_options: ClassVar[dict] = {"count": 150, "max_voxels": 200_000}

    @dataclass(frozen=True, kw_only=True)
    class Options(FieldSamplerOptions):
        dilation: Annotated[float, Interval(ge=1, le=3)] = 1.5
        """half-width of the dilating cube as a multiple of the max depth (thesis: 1.4-1.6)"""
        skeleton: Literal["ridge", "thin"] = "ridge"
        """medial object: voxels equidistant from target and volume boundary ("ridge"), or scikit-image's 3-D thinning ("thin", slower)"""
        spacing_m: Annotated[float, Gt(0)] | None = None
        """medial points are thinned to one per cube cell of this edge (none: the voxel pitch or 0.1 x max depth, the larger)"""
        sigma_m: Annotated[float, Gt(0)] | None = None
        """std of the Gaussian around a medial point that candidates are drawn from (none: 0.1 x max depth)"""
        depth_min_m: Annotated[float, Ge(0)] | None = None
        """candidates closer than this to the target are rejected (none: the camera's min depth)"""
        depth_max_m: Annotated[float, Gt(0)] | None = None
        """max depth used for the dilation, the medial points' reach and the shell (none: the camera's max depth)"""

    def __init__(self, options=None) -> None:
        super().__init__(options)
        self._voxels = VoxelCache()
        self._medial: tuple[int, np.ndarray] | None = None

    def rounds(self) -> int:
        return self.options.rounds

    def sample(self, problem: SamplingProblem, ctx: StageContext) -> Viewpoints:
        o = self.options
        cam = problem.camera
        d_max = o.depth_max_m or cam.depth_max_m
        d_min = o.depth_min_m if o.depth_min_m is not None else cam.depth_min_m
        vox = self._voxels.get(problem, o.dilation * d_max * 1.05, o)
        medial = self.medial_points(problem, vox, d_max)
        if len(medial) == 0:
            raise StageError("medial: the medial object is empty (is the target below the ground?)")
        rng = ctx.child_rng()
        sigma = o.sigma_m or 0.1 * d_max

        def propose(k: int) -> np.ndarray:
            return medial[rng.integers(0, len(medial), k)] + rng.normal(0.0, sigma, (k, 3))

        return draw(problem, o, rng, propose, accept=lambda pts: vox.in_shell(pts, d_min, d_max))

    def medial_points(self, problem: SamplingProblem, vox: SceneVoxels, d_max: float) -> np.ndarray:
        """(m, 3) thinned medial points facing the target (cached across refinement rounds)."""
        key = id(vox)
        if self._medial is None or self._medial[0] != key:
            pts = medial_object(vox, self.options.dilation * d_max, self.options.skeleton)
            pts = thin(pts, self.options.spacing_m or max(vox.pitch_m, 0.1 * d_max))
            ones = np.ones(len(problem.patches))
            _, faces = attraction(pts, problem.patches.centers_m, problem.patches.normals, ones, d_max, True)
            pts = pts[faces]
            self._medial = (key, pts)
        return self._medial[1]


def medial_object(vox: SceneVoxels, half_width_m: float, method: str) -> np.ndarray:
    """(m, 3) voxel centres of the medial object of (target dilated by a cube) - target."""
    pitch = vox.pitch_m
    chess = ndimage.distance_transform_cdt(~vox.target, metric="chessboard").astype(float) * pitch
    dilated = chess <= half_width_m
    above = np.ones(vox.grid.shape, bool)
    if vox.scene.ground_z_m is not None:
        above &= (vox.grid.z_m() > vox.scene.ground_z_m)[None, None, :]
    volume = dilated & ~vox.target & ~vox.obstacle & above
    if method == "thin":
        from skimage.morphology import skeletonize

        ridge = skeletonize(volume).astype(bool)
    else:
        to_target = vox.target_distance_grid_m
        to_outer = ndimage.distance_transform_edt(dilated & above, sampling=pitch)
        ridge = volume & (np.abs(to_target - to_outer) <= pitch)
    return vox.grid.centers(np.flatnonzero(ridge))


def thin(points: np.ndarray, spacing_m: float) -> np.ndarray:
    """Uniform resampling: the first point of each ``spacing_m`` cube cell."""
    if len(points) == 0:
        return points
    cells = np.floor(points / spacing_m).astype(np.int64)
    _, first = np.unique(cells, axis=0, return_index=True)
    return points[np.sort(first)]
