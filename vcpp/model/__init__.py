"""Frozen dataclasses exchanged between stages: scene, camera, requirement, viewpoints, plan."""

from vcpp.model.camera import Camera
from vcpp.model.mission import Mission, StageSpec, load_mission
from vcpp.model.patches import Patches
from vcpp.model.plan import Coverage, Plan
from vcpp.model.requirement import Requirement
from vcpp.model.scene import GeoOrigin, ImportSummary, RoundTable, Scene
from vcpp.model.viewpoints import Viewpoints, rotations_looking

__all__ = ["Camera", "Coverage", "GeoOrigin", "ImportSummary", "Mission", "Patches", "Plan", "Requirement",
           "RoundTable", "Scene", "StageSpec", "Viewpoints", "load_mission", "rotations_looking"]
