"""mission -> plan: the only place stages are chained, each looked up by name in the registry."""

from __future__ import annotations

import dataclasses
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator, Mapping

import numpy as np

from vcpp import __version__
from vcpp.errors import MissionError, StageError
from vcpp.model.mission import PLANNER_TABLES, Mission, StageSpec
from vcpp.model.plan import Coverage, Plan
from vcpp.model.viewpoints import Viewpoints
from vcpp.options import parse_options
from vcpp.plugins import Plugins, load_plugins
from vcpp.progress import Progress
from vcpp.registry import Registry
from vcpp.kinds import BY_TABLE
from vcpp.stages import (CoverProblem, MissionProblem, PatchProblem, SamplingProblem, StageContext, prepare, realisable, sampling_rounds,
                         visibility_matrix)
from vcpp.stages.base import uses_of
from vcpp.stages.protocol import capability

KIND_REGISTRY = {table: kind.key for table, kind in BY_TABLE.items()}
"""Mission table -> registry key (from vcpp.kinds)."""


def make_stage(registry: Registry, spec: StageSpec) -> Any:
    """Instantiate the stage ``spec`` names, with its options table parsed and checked."""
    try:
        cls = registry.get(spec.name)
    except Exception as exc:
        raise MissionError(f"{spec.where}.name", str(exc)) from None
    options = parse_options(cls.Options, spec.options, spec.where)
    return cls(options)


class Timer:
    """Wall time per stage, in the order the stages ran."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = {}

    @contextmanager
    def __call__(self, stage: str) -> Iterator[None]:
        start = time.perf_counter()
        try:
            yield
        finally:
            self.seconds[stage] = self.seconds.get(stage, 0.0) + time.perf_counter() - start


def build_stages(mission: Mission, plugins: Plugins) -> dict[str, Any]:
    """All six pipeline stages of a mission, instantiated (errors before any work starts)."""
    return {kind: make_stage(plugins.registries[KIND_REGISTRY[kind]], spec)
            for kind, spec in mission.stages.items()}


def build_results(mission: Mission, plugins: Plugins) -> tuple[list[Any], list[Any]]:
    """The mission's exporters ([[outputs]]) and checkers ([[checks]]), instantiated."""
    return ([make_stage(plugins.exporters, spec) for spec in mission.outputs],
            [make_stage(plugins.checkers, spec) for spec in mission.checks])


def resolve_uses(stages: Mapping[str, Any], registries: Mapping[str, Registry]) -> dict[tuple[str, str], Any]:
    """An instance (default options) of every stage that ``stages`` (mission table -> stage)
    declare in ``uses``, and of those they use in turn: checked now, so a misspelt name fails
    when the mission loads, with the option that names it and the closest installed name."""
    resolved: dict[tuple[str, str], Any] = {}
    pending = [(where, stage) for where, stage in stages.items()]
    while pending:
        where, stage = pending.pop()
        for use in uses_of(stage):
            registry = registries[use.kind]
            for name in use.names(stage.options):
                if (use.kind, name) in resolved or (use.optional and name not in registry):
                    continue
                field = f"{where}.{use.option}" if use.option else where
                try:
                    cls = registry.get(name)
                except Exception as exc:
                    raise MissionError(field, str(exc)) from None
                helper = cls(parse_options(cls.Options, {}, field))
                resolved[(use.kind, name)] = helper
                pending.append((f"{registry.kind} '{name}'", helper))
    return resolved


@dataclasses.dataclass(frozen=True, kw_only=True, eq=False)
class MissionStages:
    """A mission's six stages, built from ``plugins``, and the stages they use (``resolve_uses``)."""

    plugins: Plugins
    stages: dict[str, Any]
    uses: dict[tuple[str, str], Any]


def mission_stages(mission: Mission, plugins: Plugins | None = None) -> MissionStages:
    """Every stage of ``mission`` and the stages they use, checked before any work starts. Given
    no ``plugins`` (a fresh process, e.g. a Dask worker planning a sub-problem), it loads them:
    this is the one entry point a plugin uses to get stages, so no plugin calls ``load_plugins``."""
    plugins = plugins or load_plugins()
    stages = build_stages(mission, plugins)
    return MissionStages(plugins=plugins, stages=stages, uses=resolve_uses(stages, plugins.registries))


def context(mission: Mission, progress: Progress | None = None,
            uses: Mapping[tuple[str, str], Any] | None = None) -> StageContext:
    """The run's context; ``uses`` the stages resolved for it (see ``resolve_uses``)."""
    return StageContext(mission_dir=mission.directory, rng=np.random.default_rng(mission.seed),
                        progress=progress or Progress.quiet(), stages=dict(uses or {}))


def build_scene(mission: Mission, stages: dict[str, Any], ctx: StageContext):
    """Run the target stage; the mission's [origin] applies when the target has none."""
    scene = stages["target"].build(ctx)
    if not scene.targets or all(len(m.faces) == 0 for m in scene.targets):
        raise StageError(f"target '{mission.stages['target'].name}' produced no target geometry")
    if scene.origin is None and mission.origin is not None:
        scene = dataclasses.replace(scene, origin=mission.origin)
    return scene


def run(mission: Mission, plugins: Plugins | None = None, progress: Progress | None = None) -> Plan:
    """Plan a mission end to end (no files written; see vcpp.outputs.write_outputs)."""
    plugins = plugins or load_plugins()
    build_results(mission, plugins)  # a wrong [[outputs]] or [[checks]] fails now, not after planning
    for table in PLANNER_TABLES:  # e.g. [district]: the plugin command of that name plans it
        if table in mission.raw:
            if table not in plugins.commands.names():
                raise MissionError(table, f"no plugin plans [{table}] missions (see `vcpp plugins`)")
            command = plugins.commands.get(table)()
            plan_mission = capability(command, "commands", "plan_mission")
            if plan_mission is None:
                raise MissionError(table, f"the '{table}' command plans no missions (it has no plan_mission)")
            return plan_mission(MissionProblem(mission=mission, plugins=plugins), context(mission, progress))
    built = mission_stages(mission, plugins)
    stages = built.stages
    ctx = context(mission, progress, built.uses)
    timer = Timer()
    with timer("target"):
        scene = build_scene(mission, stages, ctx)
    patches, candidates, visibility, selection, travel = view_plan(mission, stages, scene, ctx, timer)
    platform = stages["platform"]
    with timer("platform"):
        if travel is None:
            travel = platform.travel_model(scene, candidates, ctx)
        route = platform.route(scene, candidates, selection, travel, ctx)
    coverage = Coverage.of(visibility, route.order, mission.requirement)
    return Plan(
        mission=mission, scene=scene, patches=patches, camera=mission.camera,
        requirement=mission.requirement, candidates=candidates, visibility=visibility,
        selection=selection, route=route, coverage=coverage,
        stages={k: s.describe() for k, s in stages.items()}, timings_s=dict(timer.seconds),
        info={"vcpp_version": __version__, "n_candidates": len(candidates)},
    )


def view_plan(mission: Mission, stages: dict[str, Any], scene, ctx: StageContext, timer: Timer):
    """Patches, candidates, visibility, selection (and the travel model a sequencing solver
    used) for ``scene``: everything of a run between the target and the route."""
    with timer("patches"):
        patches = stages["patches"].patch(PatchProblem(scene=scene), ctx)
    if len(patches) == 0:
        raise StageError("the target has no patches to cover (all faces excluded?)")
    platform = stages["platform"]
    if capability(platform, "platforms", "prepare") is not None:
        with timer("platform"):
            prepare(platform, scene, ctx)
    problem = SamplingProblem(scene=scene, patches=patches, camera=mission.camera,
                              requirement=mission.requirement,
                              admissible=lambda pts: platform.admissible(scene, pts))
    return (patches, *sample_and_solve(stages, problem, ctx, timer))


REFINE_BELOW = 2
"""Refinement rounds aim at patches seen by fewer than REFINE_BELOW x gamma candidates so far."""


def sample_and_solve(stages, problem: SamplingProblem, ctx: StageContext, timer: Timer):
    """Sample, filter and compute visibility for each of the sampler's rounds, then solve once.

    As in thesis ch. 3.2.4, a later round aims its new candidates (``SamplingProblem.focus``) at
    the patches that are unseen or seen by few candidates so far, judged on the visibility matrix
    alone, so an expensive solver runs only once."""
    sampler, visibility_model, platform, solver = (stages[k] for k in ("sampler", "visibility", "platform", "solver"))
    rounds = sampling_rounds(sampler)
    parts: list[Viewpoints] = []
    rows: list = []
    for round_index in range(rounds):
        with timer("sampler"):
            new = sampler.sample(problem, ctx)
        with timer("filter"):
            new = realisable(platform, problem.scene, new, ctx)  # the poses it will use
        with timer("visibility"):
            rows.append(visibility_matrix(visibility_model, problem.scene, problem.patches, problem.camera, new, ctx))
        parts.append(new)
        seen_by = np.asarray(_vstack(rows, len(problem.patches)).sum(axis=0)).ravel()
        weak = seen_by < REFINE_BELOW * problem.requirement.multiplicity
        if not weak.any():
            break
        problem = dataclasses.replace(problem, focus=weak.astype(float), round_index=round_index + 1)
    candidates, visibility = Viewpoints.concat(parts), _vstack(rows, len(problem.patches))
    if len(candidates) == 0:
        raise StageError(f"sampler '{sampler.name}' produced no candidate the platform can use")
    travel = platform.travel_model(problem.scene, candidates, ctx) if solver.sequencing else None
    with timer("solver"):
        selection = solver.solve(CoverProblem(visibility=visibility, requirement=problem.requirement,
                                              candidates=candidates, travel=travel), ctx)
    return candidates, visibility, selection, travel


def _vstack(rows: list, n_patches: int):
    import scipy.sparse as sp

    if not rows:
        return sp.csr_matrix((0, n_patches), dtype=bool)
    return sp.vstack(rows, format="csr").astype(bool)
