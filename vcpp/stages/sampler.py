"""Samplers: propose candidate viewpoints around the target."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, ClassVar, Protocol

import numpy as np

from vcpp.model.camera import Camera
from vcpp.model.patches import Patches
from vcpp.model.requirement import Requirement
from vcpp.model.scene import Scene
from vcpp.model.viewpoints import Viewpoints
from vcpp.options import Options
from vcpp.stages.base import StageContext
from vcpp.stages.protocol import capability, optional


@dataclass(frozen=True, kw_only=True, eq=False)
class SamplingProblem:
    """What a sampler works from.

    admissible : positions (k, 3) -> (k,) bool; False where a camera may not be (inside or too near
                 a solid, below the minimum height, outside the geofence). Samplers must only
                 return admissible positions.
    focus      : (p,) float weights, or None. In refinement rounds, 1 on patches that are unseen or
                 seen by few candidates so far and 0 elsewhere; samplers that aim at patches
                 should aim at these.
    """

    scene: Scene
    patches: Patches
    camera: Camera
    requirement: Requirement
    admissible: Callable[[np.ndarray], np.ndarray]
    focus: np.ndarray | None = None
    round_index: int = 0


class Sampler(Protocol):
    """Proposes candidates; with the optional ``rounds`` the pipeline re-samples with ``focus``
    on the weakly seen patches and adds the new candidates before solving."""

    name: ClassVar[str]
    Options: ClassVar[type[Options]]

    def sample(self, problem: SamplingProblem, ctx: StageContext) -> Viewpoints:
        """Candidate viewpoints (admissible positions only)."""
        ...

    @optional
    def rounds(self) -> int:
        """Optional: how many sampling rounds (default 1), e.g. from a ``rounds`` option."""
        ...


def sampling_rounds(sampler: Sampler) -> int:
    """The sampler's ``rounds()``, or 1 when it does not refine."""
    method = capability(sampler, "samplers", "rounds")
    return 1 if method is None else int(method())
