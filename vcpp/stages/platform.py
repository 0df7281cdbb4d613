"""Platforms: where the robot may be, what travel costs, and the ordered, timed route."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar, Mapping, Protocol

import numpy as np

from vcpp.model.scene import Scene
from vcpp.model.viewpoints import Viewpoints
from vcpp.options import Options
from vcpp.stages.base import StageContext
from vcpp.stages.flight import Flight
from vcpp.stages.joints import JointCycle
from vcpp.stages.protocol import capability, optional
from vcpp.stages.solver import Selection
from vcpp.stages.travel import TravelModel


@dataclass(frozen=True, kw_only=True, eq=False)
class Leg:
    """One move: a polyline in the local frame (first point = start) and its duration."""

    points_m: np.ndarray
    duration_s: float

    @property
    def length_m(self) -> float:
        """Length of the polyline through ``points_m``."""
        return float(np.sum(np.linalg.norm(np.diff(self.points_m, axis=0), axis=1)))


@dataclass(frozen=True, kw_only=True, eq=False)
class Route:
    """The visit: ``order`` indexes the candidates in visiting order; ``legs`` has len(order)+1
    moves (home -> first, ..., last -> home). ``platform_json``, a JSON-ready dict, is written
    into plan.json as its "platform" section. A platform's results for the exporters travel in
    named fields: ``flight``, a flying platform's sorties and flight limits (``vcpp.stages.flight``);
    ``joint_cycle``, a joint-space platform's timed cycle (``vcpp.stages.joints``)."""

    order: np.ndarray
    legs: tuple[Leg, ...]
    home_m: np.ndarray
    travel_s: float
    inspection_s: float
    nodes: np.ndarray | None = None
    platform_json: Mapping[str, Any] | None = None
    flight: Flight | None = None
    joint_cycle: JointCycle | None = None

    @property
    def total_s(self) -> float:
        """Travel plus inspection time."""
        return self.travel_s + self.inspection_s

    @property
    def path_length_m(self) -> float:
        """Length of every leg together."""
        return float(sum(leg.length_m for leg in self.legs))


class Platform(Protocol):
    """The robot that carries the camera. It answers several questions at several steps of the
    pipeline, so it keeps several methods: where a camera may be (``admissible``, ``filter``,
    optionally ``realise`` to poses it can reach), what moving between viewpoints costs
    (``travel_model``), and the visit itself (``route``); optionally ``prepare`` once per scene."""

    name: ClassVar[str]
    Options: ClassVar[type[Options]]

    @optional
    def prepare(self, scene: Scene, ctx: StageContext) -> None:
        """Optional: called once with the scene before sampling (load models, resolve the
        mission's relative paths), so ``admissible`` can work without a context."""
        ...

    def admissible(self, scene: Scene, positions_m: np.ndarray) -> np.ndarray:
        """(k,) bool: may a camera centre be here (altitude, geofence, clearance)? Samplers only
        produce admissible positions."""
        ...

    def filter(self, scene: Scene, candidates: Viewpoints, ctx: StageContext) -> np.ndarray:
        """(n,) bool: candidates the platform can realise (reachability, IK, collision)."""
        ...

    @optional
    def realise(self, scene: Scene, candidates: Viewpoints, ctx: StageContext) -> Viewpoints:
        """Optional, for a platform that adjusts the poses it can reach (an arm rolling a view
        about its optical axis to find a collision-free IK): the candidates ``filter`` keeps, in
        their order, each with the camera pose the platform will actually use. Only a rotation
        about the optical axis may change (same position and axis); realising the result again
        changes nothing. When present, the pipeline computes visibility, travel and the route on
        these poses (see ``realisable``)."""
        ...

    def travel_model(self, scene: Scene, candidates: Viewpoints, ctx: StageContext) -> TravelModel:
        """Travel costs between the (filtered) candidates, for sequencing solvers."""
        ...

    def route(
        self, scene: Scene, candidates: Viewpoints, selection: Selection, travel: TravelModel,
        ctx: StageContext,
    ) -> Route:
        """Order (unless the selection is ordered), connect and time the chosen viewpoints."""
        ...


def prepare(platform: Platform, scene: Scene, ctx: StageContext) -> None:
    """Call the platform's optional ``prepare``, when it has one."""
    method = capability(platform, "platforms", "prepare")
    if method is not None:
        method(scene, ctx)


def realisable(platform: Platform, scene: Scene, candidates: Viewpoints, ctx: StageContext) -> Viewpoints:
    """The candidates ``platform`` can realise, as the poses it will use: its ``realise`` when it
    has one, else the ``filter`` subset unchanged."""
    realise = capability(platform, "platforms", "realise")
    if realise is not None:
        return realise(scene, candidates, ctx)
    return candidates.subset(np.flatnonzero(platform.filter(scene, candidates, ctx)))
