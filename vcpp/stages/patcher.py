"""Patchers: divide the target's surface into the patches whose coverage is counted."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Protocol

from vcpp.model.patches import Patches
from vcpp.model.scene import Scene
from vcpp.options import Options
from vcpp.stages.base import StageContext
from vcpp.stages.protocol import was


@dataclass(frozen=True, kw_only=True, eq=False)
class PatchProblem:
    """What a patcher works from: the scene, whose targets' surface it divides (obstacles are
    not patched)."""

    scene: Scene


class Patcher(Protocol):
    """Divides the targets' surface into patches, the units whose coverage is counted."""

    name: ClassVar[str]
    Options: ClassVar[type[Options]]

    @was("scene", "ctx")
    def patch(self, problem: PatchProblem, ctx: StageContext) -> Patches:
        """Patches covering ``problem.scene.targets`` (outward normals, part index per patch)."""
        ...

