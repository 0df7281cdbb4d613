"""The global step: the sub-problems' covers pooled, seen against the whole district (a viewpoint
chosen for one building may also see its neighbour), covered again, and routed."""

from __future__ import annotations

import numpy as np

from vcpp.model.mission import Mission
from vcpp.model.patches import Patches
from vcpp.model.plan import Coverage
from vcpp.model.scene import Scene
from vcpp.model.viewpoints import Viewpoints
from vcpp.pipeline import Timer
from vcpp.stages import CoverProblem, StageContext, visibility_matrix

from vcpp_district.subproblem import SubResult


def district_patches(results: list[SubResult], scene: Scene) -> Patches:
    """Every sub-problem's patches in one set, samples and surface pieces kept; ``part`` is the
    target's index in the district and the pieces' faces index the district's target mesh."""
    offsets = np.concatenate([[0], np.cumsum([len(m.faces) for m in scene.targets])])
    return Patches.concat([r.patches for r in results], face_offsets=[int(offsets[r.index]) for r in results],
                          parts=[r.index for r in results],
                          info={"district_patches_per_target": [len(r.patches) for r in results]})


def merge_and_route(mission: Mission, stages: dict, scene: Scene, results: list[SubResult],
                    ctx: StageContext, timer: Timer):
    """(patches, pooled candidates, visibility, selection, route, coverage) of the district."""
    patches = district_patches(results, scene)
    pooled = Viewpoints.concat([r.chosen for r in results])
    platform, solver = stages["platform"], stages["solver"]
    with timer("merge_visibility"):
        visibility = visibility_matrix(stages["visibility"], scene, patches, mission.camera, pooled, ctx)
    travel = None
    with timer("platform"):
        if solver.sequencing:
            travel = platform.travel_model(scene, pooled, ctx)
    with timer("merge_solver"):
        selection = solver.solve(CoverProblem(visibility=visibility, requirement=mission.requirement,
                                              candidates=pooled, travel=travel), ctx)
    with timer("platform"):
        if travel is None:
            travel = platform.travel_model(scene, pooled, ctx)
        route = platform.route(scene, pooled, selection, travel, ctx)
    coverage = Coverage.of(visibility, route.order, mission.requirement)
    return patches, pooled, visibility, selection, route, coverage
