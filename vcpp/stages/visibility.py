"""Visibility models: which candidate sees which patch."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Protocol

import scipy.sparse as sp

from vcpp.model.camera import Camera
from vcpp.model.patches import Patches
from vcpp.model.scene import Scene
from vcpp.model.viewpoints import Viewpoints
from vcpp.options import Options
from vcpp.stages.base import StageContext
from vcpp.stages.protocol import was


@dataclass(frozen=True, kw_only=True, eq=False)
class VisibilityProblem:
    """What a visibility model judges: every pair of ``viewpoints`` (camera poses, in the
    platform's realised form) and ``patches`` of ``scene``, seen through ``camera``."""

    scene: Scene
    patches: Patches
    camera: Camera
    viewpoints: Viewpoints


@dataclass(frozen=True, kw_only=True, eq=False)
class Visibility:
    """matrix : (len(viewpoints), len(patches)) boolean CSR matrix, True where the patch is seen."""

    matrix: sp.csr_matrix


class VisibilityModel(Protocol):
    """Decides which candidate viewpoint sees which patch (the coverage matrix solvers cover)."""

    name: ClassVar[str]
    Options: ClassVar[type[Options]]

    @was("scene", "patches", "camera", "viewpoints", "ctx")
    def compute(self, problem: VisibilityProblem, ctx: StageContext) -> Visibility:
        """Which viewpoint sees which patch (``Visibility.matrix``)."""
        ...


def visibility_matrix(model: VisibilityModel, scene: Scene, patches: Patches, camera: Camera,
                      viewpoints: Viewpoints, ctx: StageContext) -> sp.csr_matrix:
    """``model``'s matrix for one problem (what the pipeline and the conformance checker call)."""
    problem = VisibilityProblem(scene=scene, patches=patches, camera=camera, viewpoints=viewpoints)
    return model.compute(problem, ctx).matrix
