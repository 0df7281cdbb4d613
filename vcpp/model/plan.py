"""The plan: everything the pipeline decided, in visiting order, with coverage and costs."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Mapping

import numpy as np
import scipy.sparse as sp

from vcpp.model.camera import Camera
from vcpp.model.patches import Patches
from vcpp.model.requirement import Requirement
from vcpp.model.scene import Scene
from vcpp.model.viewpoints import Viewpoints

if TYPE_CHECKING:
    from vcpp.model.mission import Mission
    from vcpp.stages.platform import Route
    from vcpp.stages.solver import Selection


@dataclass(frozen=True, kw_only=True, eq=False)
class Coverage:
    """How often each patch is seen by the chosen viewpoints.

    per_patch_count : (p,) int
    seeable         : (p,) bool  some candidate set could reach the multiplicity on this patch
    """

    per_patch_count: np.ndarray
    seeable: np.ndarray
    requirement: Requirement

    @property
    def n_patches(self) -> int:
        """How many patches are counted."""
        return len(self.per_patch_count)

    @property
    def covered(self) -> np.ndarray:
        """(p,) bool: the patch is seen at least ``multiplicity`` times."""
        return self.per_patch_count >= self.requirement.multiplicity

    @property
    def covered_ratio(self) -> float:
        """Share of the patches covered (1.0 when there are none)."""
        return float(self.covered.mean()) if self.n_patches else 1.0

    @property
    def met(self) -> bool:
        """Whether enough patches are covered for the requirement's ratio."""
        return int(self.covered.sum()) >= self.requirement.patches_needed(self.n_patches)

    @staticmethod
    def of(visibility: sp.csr_matrix, chosen: np.ndarray, requirement: Requirement) -> "Coverage":
        """Counts from the visibility matrix rows of ``chosen``."""
        counts = np.asarray(visibility[np.asarray(chosen, int)].sum(axis=0)).ravel().astype(int)
        seeable = np.asarray(visibility.sum(axis=0)).ravel() >= requirement.multiplicity
        return Coverage(per_patch_count=counts, seeable=seeable, requirement=requirement)


@dataclass(frozen=True, kw_only=True, eq=False)
class Plan:
    """The result of ``vcpp.pipeline.run``: candidates, chosen viewpoints and route, coverage."""

    mission: "Mission"
    scene: Scene
    patches: Patches
    camera: Camera
    requirement: Requirement
    candidates: Viewpoints
    visibility: sp.csr_matrix
    selection: "Selection"
    route: "Route"
    coverage: Coverage
    stages: Mapping[str, Any]
    timings_s: Mapping[str, float]
    info: Mapping[str, Any] = field(default_factory=dict)

    @property
    def viewpoints(self) -> Viewpoints:
        """The chosen viewpoints in visiting order."""
        return self.candidates.subset(self.route.order)
