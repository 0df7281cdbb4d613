"""`vcpp district MISSION -o DIR`: plan a many-building mission as independent sub-problems on Dask."""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

from vcpp.options import Options
from vcpp.progress import Progress
from vcpp.stages.base import StageBase

from vcpp_district.engine import stderr_report


class DistrictCommand(StageBase):
    """Each target mesh of the mission's scene (a building, or touching buildings merged) is
    sampled, seen and covered on its own as a Dask task; the covers are then merged over the
    whole district and one route is planned. Outputs and checks as for `vcpp plan`."""

    name: ClassVar[str] = "district"
    help: ClassVar[str] = "plan a district (many buildings) as parallel sub-problems on Dask"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        pass

    def add_arguments(self, parser: argparse.ArgumentParser) -> None:
        parser.add_argument("mission", type=Path, help="the mission file (TOML); its target holds the district's buildings")
        parser.add_argument("-o", "--out", type=Path, required=True, help="folder for plan.json and the exporters' files")
        parser.add_argument("--scheduler", default=None,
                            help="Dask scheduler address (tcp://HOST:PORT), or 'serial' to run in this process; "
                                 "default: the Dask config's scheduler-address, else an embedded LocalCluster")
        parser.add_argument("--workers", type=int, default=2, help="processes of the embedded LocalCluster")
        parser.add_argument("--quiet", action="store_true", help="no progress lines")

    def run(self, args: argparse.Namespace) -> int:
        from vcpp.model.mission import load_mission
        from vcpp.outputs import run_checks, write_outputs
        from vcpp.pipeline import context
        from vcpp.plugins import load_plugins
        from vcpp.report import plan_summary
        from vcpp_district.planner import plan_district

        plugins = load_plugins()
        mission = load_mission(args.mission)
        progress = Progress.auto(args.quiet)
        plan = plan_district(mission, plugins, args.scheduler, args.workers, progress,
                             None if args.quiet else stderr_report)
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
