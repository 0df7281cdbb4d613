"""One sub-problem, start to end of view planning: patches, sampling, visibility, cover. Runs in a
Dask worker or in-process; a pure function of its arguments, so where it runs changes nothing."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from vcpp.model.mission import Mission
from vcpp.model.patches import Patches
from vcpp.model.viewpoints import Viewpoints
from vcpp.pipeline import Timer, build_stages, view_plan
from vcpp.plugins import load_plugins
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


def sub_seed(seed: int, index: int) -> list[int]:
    """The sub-problem's random stream: fixed by the mission seed and the target's index alone."""
    return [int(seed), int(index)]


def solve_subproblem(mission: Mission, sub: SubProblem) -> SubResult:
    cpu0 = time.process_time()
    plugins = load_plugins()
    stages = build_stages(mission, plugins)
    ctx = StageContext(mission_dir=mission.directory, rng=np.random.default_rng(sub_seed(mission.seed, sub.index)))
    timer = Timer()
    patches, candidates, visibility, selection, _ = view_plan(mission, stages, sub.scene, ctx, timer)
    chosen = np.asarray(selection.chosen, int)
    counts = np.asarray(visibility[chosen].sum(axis=0)).ravel()
    met = int((counts >= mission.requirement.multiplicity).sum()) >= mission.requirement.patches_needed(len(patches))
    return SubResult(index=sub.index, name=sub.name, patches=patches, chosen=candidates.subset(chosen),
                     candidates=len(candidates), met=bool(met), timings_s=dict(timer.seconds),
                     cpu_s=time.process_time() - cpu0)
