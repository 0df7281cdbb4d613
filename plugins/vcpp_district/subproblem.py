"""One sub-problem, start to end of view planning: patches, sampling, visibility, cover. Runs in a
Dask worker or in-process; a pure function of its arguments, so where it runs changes nothing."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from vcpp.model.mission import Mission, StageSpec
from vcpp.model.patches import Patches
from vcpp.model.viewpoints import Viewpoints
from vcpp.pipeline import Timer, make_stage, mission_stages, view_plan
from vcpp.stages import StageContext

from vcpp_district.decompose import SubProblem


@dataclass(frozen=True, kw_only=True, eq=False)
class SubResult:
    """What the global step needs back: the sub-problem's patches, the viewpoints its cover chose
    (district frame), whether that cover met the requirement, and its time per stage."""

    index: int
    name: str
    patches: Patches
    chosen: Viewpoints
    candidates: int
    met: bool
    timings_s: dict[str, float]
    cpu_s: float
    sampler: str = ""  # whose candidates the kept cover chose (the mission's, or the fallback)


def sub_seed(seed: int, index: int) -> list[int]:
    """The sub-problem's random stream: fixed by the mission seed and the target's index alone."""
    return [int(seed), int(index)]


def solve_subproblem(mission: Mission, sub: SubProblem, fallback: StageSpec | None = None) -> SubResult:
    """The mission's view planning on ``sub``; when its cover misses the requirement and a
    ``fallback`` sampler is given ([district] fallback_sampler), the sub-problem is planned again
    with it (its own random stream) and the cover seeing more patches is kept."""
    cpu0 = time.process_time()
    built = mission_stages(mission)  # a worker is a fresh process: the pipeline loads the plugins
    plugins, stages, uses = built.plugins, built.stages, built.uses
    timer = Timer()
    best = _attempt(mission, stages, sub, timer, 0, uses)
    if not best["met"] and fallback is not None:
        other = _attempt(mission, {**stages, "sampler": make_stage(plugins.samplers, fallback)}, sub, timer, 1, uses)
        if other["seen"] > best["seen"]:
            best = other
    return SubResult(index=sub.index, name=sub.name, patches=best["patches"], chosen=best["chosen"],
                     candidates=best["candidates"], met=best["met"], timings_s=dict(timer.seconds),
                     cpu_s=time.process_time() - cpu0, sampler=best["sampler"])


def _attempt(mission: Mission, stages: dict, sub: SubProblem, timer: Timer, attempt: int, uses: dict) -> dict:
    rng = np.random.default_rng(sub_seed(mission.seed, sub.index) + ([attempt] if attempt else []))
    ctx = StageContext(mission_dir=mission.directory, rng=rng, stages=uses)
    patches, candidates, visibility, selection, _ = view_plan(mission, stages, sub.scene, ctx, timer)
    chosen = np.asarray(selection.chosen, int)
    counts = np.asarray(visibility[chosen].sum(axis=0)).ravel()
    seen = int((counts >= mission.requirement.multiplicity).sum())
    return {"patches": patches, "chosen": candidates.subset(chosen), "candidates": len(candidates), "seen": seen,
            "met": seen >= mission.requirement.patches_needed(len(patches)), "sampler": stages["sampler"].name}
