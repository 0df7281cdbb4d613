"""The `offset` sampler: a camera along each patch normal, looking back at the patch."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from vcpp.model.viewpoints import Viewpoints
from vcpp.options import Annotated, Ge, Gt, Options
from vcpp.stages import SamplingProblem, StageBase, StageContext


class OffsetSampler(StageBase):
    """The thesis's "optimal scan zone" baseline: one candidate per patch (or per patch of a
    random subset of ``max_candidates``) at ``distance_m`` along the normal (default: the middle
    of the camera's depth range). In refinement rounds only focused patches get candidates."""

    name: ClassVar[str] = "offset"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        distance_m: Annotated[float, Gt(0)] | None = None
        """distance from the patch along its normal (default: middle of the camera's depth range)"""
        max_candidates: Annotated[int, Ge(1)] | None = None
        """at most this many candidates, for a random subset of patches (none: one per patch)"""
        rounds: Annotated[int, Ge(1)] = 1
        """sampling rounds; later rounds aim at patches seen by few candidates so far"""

    def rounds(self) -> int:
        return self.options.rounds

    def sample(self, problem: SamplingProblem, ctx: StageContext) -> Viewpoints:
        cam = problem.camera
        distance = self.options.distance_m or 0.5 * (cam.depth_min_m + cam.depth_max_m)
        index = np.arange(len(problem.patches))
        if problem.focus is not None:
            index = index[problem.focus > 0]
        limit = self.options.max_candidates
        if limit is not None and len(index) > limit:
            index = np.sort(ctx.rng.choice(index, size=limit, replace=False))
        normals = problem.patches.normals[index]
        positions = problem.patches.centers_m[index] + distance * normals
        keep = np.asarray(problem.admissible(positions), bool)
        return Viewpoints.looking(positions[keep], -normals[keep])
