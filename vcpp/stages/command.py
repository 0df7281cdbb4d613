"""Commands: extra `vcpp` sub-commands a plugin provides (e.g. upload, calibrate)."""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar, Protocol

from vcpp.options import Options
from vcpp.stages.base import StageContext
from vcpp.stages.protocol import optional, was

if TYPE_CHECKING:
    from vcpp.model.mission import Mission
    from vcpp.model.plan import Plan


@dataclass(frozen=True, kw_only=True, eq=False)
class CommandProblem:
    """What a command runs on: its parsed command line and the installed plugins (the ones the
    CLI loaded, so a command never loads plugins itself)."""

    args: argparse.Namespace
    plugins: Any  # vcpp.plugins.Plugins


@dataclass(frozen=True, kw_only=True, eq=False)
class MissionProblem:
    """A mission a planner command plans for ``vcpp plan`` (a mission with the command's table,
    e.g. [district]), with the installed plugins to build its stages from."""

    mission: "Mission"
    plugins: Any  # vcpp.plugins.Plugins


class Command(Protocol):
    """A sub-command offers two services at two moments: its arguments, asked for while the CLI
    builds its parser (before anything is parsed), and the run on the parsed problem. A command
    that plans a kind of mission also offers ``plan_mission``."""

    name: ClassVar[str]
    help: ClassVar[str]
    Options: ClassVar[type[Options]]

    def add_arguments(self, parser: argparse.ArgumentParser) -> None:
        """Add the command's arguments to its sub-parser."""
        ...

    @was("args")
    def run(self, problem: CommandProblem, ctx: StageContext) -> int:
        """Exit code; raise vcpp.errors.VcppError subclasses for one-line user errors (exit 2)."""
        ...

    @optional
    def plan_mission(self, problem: MissionProblem, ctx: StageContext) -> "Plan":
        """Optional, for a command that plans a kind of mission (its table in the mission, e.g.
        [district]): the plan ``vcpp plan`` returns for such a mission (``ctx`` is the mission's)."""
        ...
