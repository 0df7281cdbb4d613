"""The `clearance` checker: proves from the written files that every flown segment keeps the
clearance (a plan folder's flight paths, or a .plan / .waypoints mission file against its plan)."""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

from vcpp.errors import InputFileError
from vcpp.geo import LocalFrame
from vcpp.options import Annotated, Ge, Options
from vcpp.planfile import read_plan_dir
from vcpp.stages import CheckProblem, CheckReport, StageBase, StageContext
from vcpp_mavlink import items as it
from vcpp_mavlink.clearance import path_clearance
from vcpp_mavlink.qgc_plan import read_plan
from vcpp_mavlink.wpl import read_wpl

FLOWN = (it.NAV_WAYPOINT, it.NAV_TAKEOFF, it.NAV_LAND)


class ClearanceChecker(StageBase):
    """``vcpp check clearance PLAN_DIR`` checks the flight paths the mission-summary exporter
    wrote (else the route legs in plan.json); ``vcpp check clearance FILE.plan --plan PLAN_DIR``
    checks a mission file as the vehicle would fly it (take-off climb, waypoints, return above
    home and descent), e.g. one edited by hand."""

    name: ClassVar[str] = "clearance"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        clearance_m: Annotated[float, Ge(0)] | None = None
        """least distance from any surface every flown segment must keep (none: the platform's, as recorded in the plan)"""

    def check(self, problem: CheckProblem, ctx: StageContext) -> CheckReport:
        subject, plan_dir, out_dir = problem.subject, problem.plan_dir, problem.out_dir
        subject = Path(subject)
        folder = Path(plan_dir) if plan_dir is not None else (subject if subject.is_dir() else subject.parent)
        record = read_plan_dir(folder)
        clearance = self._clearance(record.raw, folder)
        paths = self._paths(subject, record)
        mesh = record.scene.solids
        lines, worst, failing = [], float("inf"), 0
        for label, path in paths:
            res = path_clearance(mesh, path, clearance)
            worst = min(worst, res.min_m)
            failing += len(res.failing)
            for i in res.failing[:5]:
                p = path[i]
                lines.append(f"{label}: segment {i} from e={p[0]:.2f} n={p[1]:.2f} u={p[2]:.2f} m passes "
                             f"{res.distances_m[i]:.2f} m from a surface (clearance {clearance:g} m)")
        passed = failing == 0
        lines.insert(0, f"{len(paths)} path(s), {sum(len(p) - 1 for _, p in paths)} segments, "
                        f"min clearance {worst:.2f} m, required {clearance:g} m: {'ok' if passed else f'{failing} too close'}")
        metrics = {"clearance_m": clearance, "min_clearance_m": worst, "paths": len(paths), "failing_segments": failing}
        return CheckReport(checker=self.name, passed=passed, metrics=metrics, lines=tuple(lines))

    def _clearance(self, raw: dict, folder: Path) -> float:
        if self.options.clearance_m is not None:
            return self.options.clearance_m
        platform = (raw.get("stages") or {}).get("platform") or {}
        if platform.get("clearance_m") is not None:
            return float(platform["clearance_m"])
        raise InputFileError(f"{folder}: the plan records no clearance_m; give one: --set clearance_m=3")

    def _paths(self, subject: Path, record) -> list[tuple[str, np.ndarray]]:
        if subject.is_file():
            return [(subject.name, mission_file_path(subject, record))]
        summaries = sorted(subject.glob("*_summary.json"))
        if summaries:
            doc = json.loads(summaries[0].read_text())
            return [(f"sortie {s['sortie']}", np.asarray(s["path_m"], float)) for s in doc["sorties"]]
        legs = (record.raw.get("route") or {}).get("legs")
        if not legs:
            raise InputFileError(f"{subject}: no flight path written (add a mission-summary output, "
                                 "or plan-json with include_legs)")
        pts = [np.asarray(legs[0]["points_m"], float)] + [np.asarray(l["points_m"], float)[1:] for l in legs[1:]]
        return [("route", np.vstack(pts))]


def mission_file_path(path: Path, record) -> np.ndarray:
    """The local polyline a vehicle flies for a .plan / .waypoints file of this plan."""
    if record.scene.origin is None:
        raise InputFileError(f"{record.directory}: the plan has no geodetic origin")
    frame = LocalFrame(record.scene.origin)
    items, doc = read_plan(path) if path.suffix == ".plan" else (read_wpl(path), {})
    home_m = _home_m(path, record, frame, items, doc)
    home_alt = frame.to_geodetic(home_m)[0][2]
    if path.suffix == ".waypoints" and items and items[0].frame == it.FRAME_GLOBAL:
        items = items[1:]  # ArduPilot's home item
    nav = [i for i in items if i.command in FLOWN and i.has_position]
    if not nav:
        raise InputFileError(f"{path}: no waypoints")
    local = frame.to_local([i.lat_deg for i in nav], [i.lon_deg for i in nav], [i.z + home_alt for i in nav])
    take_off = np.array([home_m[0], home_m[1], local[0][2]])
    above_home = np.array([home_m[0], home_m[1], local[-1][2]])
    return np.vstack([home_m, take_off, local[1:], above_home, home_m])


def _home_m(path: Path, record, frame: LocalFrame, items, doc: dict) -> np.ndarray:
    """Where the file's vehicle takes off: the .plan's planned home, ArduPilot's home item, the
    fleet vehicle the file is named after (mission_<fw>_vehicle<k>...), else the plan's home."""
    home = doc.get("mission", {}).get("plannedHomePosition") if doc else None
    if home is None and path.suffix == ".waypoints" and items and items[0].frame == it.FRAME_GLOBAL:
        home = (items[0].lat_deg, items[0].lon_deg, items[0].z)
    if home is not None:
        return frame.to_local([home[0]], [home[1]], [home[2]])[0]
    vehicles = ((record.raw.get("platform") or {}).get("fleet") or {}).get("vehicles") or []
    m = re.search(r"_vehicle(\d+)", path.name)
    if m and 0 < int(m[1]) <= len(vehicles):
        return np.asarray(vehicles[int(m[1]) - 1]["home_m"], float)
    return np.asarray((record.raw.get("route") or {}).get("home_m"), float)
