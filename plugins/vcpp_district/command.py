"""`vcpp district MISSION -o DIR`: `vcpp plan` for a mission planned as a district, with the
[district] table's scheduler / workers overridable from the command line."""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path
from typing import ClassVar

from vcpp.errors import InputFileError
from vcpp.progress import Progress
from vcpp.stages import CommandProblem, MissionProblem, StageBase, StageContext

from vcpp_district.engine import stderr_report
from vcpp_district.options import DistrictOptions, district_options


class DistrictCommand(StageBase):
    """Each target mesh of the mission's scene (a building, or touching buildings merged) is
    sampled, seen and covered on its own as a Dask task; the covers are then merged over the
    whole district and one route is planned. Outputs and checks as for `vcpp plan`. A mission
    with a [district] table is planned the same way by `vcpp plan` (``plan_mission``)."""

    name: ClassVar[str] = "district"
    help: ClassVar[str] = "plan a district (many buildings) as parallel sub-problems on Dask"
    Options: ClassVar[type[DistrictOptions]] = DistrictOptions

    def add_arguments(self, parser: argparse.ArgumentParser) -> None:
        parser.add_argument("mission", type=Path, help="the mission file (TOML); its target holds the district's buildings")
        parser.add_argument("-o", "--out", type=Path, required=True, help="folder for plan.json and the exporters' files")
        parser.add_argument("--scheduler", default=None,
                            help="Dask scheduler address (tcp://HOST:PORT), or 'serial' to run in this process; "
                                 "default: the mission's [district] scheduler, the Dask config's scheduler-address, "
                                 "else an embedded LocalCluster")
        parser.add_argument("--workers", type=int, default=None,
                            help="processes of the embedded LocalCluster (default: [district] workers, else 2)")
        parser.add_argument("--quiet", action="store_true", help="no progress lines")

    def plan_mission(self, problem: MissionProblem, ctx: StageContext):
        """The district plan of a mission with a [district] table, for `vcpp plan`."""
        return self.plan_with(problem.mission, problem.plugins, ctx.progress)

    def plan_with(self, mission, plugins, progress: Progress | None = None, report=None, **overrides):
        """The district plan of ``mission`` (its [district] table, less ``overrides`` that are
        not None); ``progress`` shows a bar of buildings done / total, ``report`` gets each."""
        from vcpp_district.planner import plan_district

        options = district_options(mission)
        try:
            options = dataclasses.replace(options, **{k: v for k, v in overrides.items() if v is not None})
        except ValueError as exc:
            raise InputFileError(f"--{exc}") from None
        return plan_district(mission, plugins, options, progress, report)

    def run(self, problem: CommandProblem, ctx: StageContext) -> int:
        from vcpp.model.mission import load_mission
        from vcpp.outputs import run_checks, write_outputs
        from vcpp.pipeline import context
        from vcpp.report import plan_summary

        args, plugins = problem.args, problem.plugins
        mission = load_mission(args.mission)
        progress = Progress.auto(args.quiet)
        plan = self.plan_with(mission, plugins, progress, None if args.quiet else stderr_report,
                              scheduler=args.scheduler, workers=args.workers)
        write_outputs(plan, args.out, plugins)
        print(plan_summary(plan, args.out))
        d = plan.info["district"]
        print(f"district: {d['subproblems']} sub-problems on {d['engine']} ({d['workers']} workers), "
              f"{d['pooled_viewpoints']} viewpoints pooled -> {d['merged_viewpoints']} after the merge")
        reports = run_checks(plan, args.out, plugins, context(mission, progress))
        for report in reports:
            print(f"check {report.checker}: {'passed' if report.passed else 'FAILED'}")
        ok = plan.coverage.met and all(r.passed for r in reports)
        return 0 if ok else 1
