"""Stage kinds: one module each with its Protocol and output type."""

from vcpp.stages.base import StageBase, StageContext
from vcpp.stages.checker import CheckProblem, CheckReport, Checker, run_check
from vcpp.stages.command import Command, CommandProblem, MissionProblem
from vcpp.stages.exporter import ExportProblem, Exporter, export_plan
from vcpp.stages.flight import Flight, FlightLimits, FlightSortie
from vcpp.stages.joints import JointCycle, JointLimits, JointTrajectory
from vcpp.stages.patcher import PatchProblem, Patcher
from vcpp.stages.platform import Leg, Platform, Route, prepare, realisable
from vcpp.stages.sampler import Sampler, SamplingProblem, sampling_rounds
from vcpp.stages.solver import CoverProblem, Selection, Solver
from vcpp.stages.target import Target
from vcpp.stages.travel import HOME, TravelModel, cluster_nodes, tour_time_s
from vcpp.stages.visibility import Visibility, VisibilityModel, VisibilityProblem, visibility_matrix

from vcpp.kinds import KINDS

__all__ = [
    "KINDS", "HOME", "CheckProblem", "CheckReport", "Checker", "Command", "CommandProblem", "CoverProblem",
    "ExportProblem", "Exporter", "Flight", "FlightLimits", "FlightSortie", "JointCycle", "JointLimits", "JointTrajectory", "Leg", "MissionProblem", "PatchProblem", "Patcher", "Platform", "Route", "Sampler",
    "SamplingProblem", "Selection", "Solver", "StageBase", "StageContext", "Target", "TravelModel",
    "Visibility", "VisibilityModel", "VisibilityProblem", "cluster_nodes", "export_plan",
    "prepare", "realisable", "run_check", "sampling_rounds", "tour_time_s", "visibility_matrix",
]
