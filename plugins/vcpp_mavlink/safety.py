"""The flight-safety proof of a plan: clearance to every surface, altitude band, geofence."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
import shapely

from vcpp.errors import UnsafePlanError
from vcpp.model.plan import Plan
from vcpp.stages import FlightLimits
from vcpp_mavlink.clearance import path_clearance
from vcpp_mavlink.flight import Sortie, plan_sorties


@dataclass(frozen=True)
class SafetyReport:
    """``min_clearance_m``: of the planned path; ``*_allowance_*``: that distance less each
    segment's tracking allowance (position error + corner cut), which must keep the clearance."""

    min_clearance_m: float
    problems: tuple[str, ...] = field(default=())
    per_sortie_min_m: tuple[float, ...] = ()
    min_with_allowance_m: float = float("inf")
    per_sortie_with_allowance_m: tuple[float, ...] = ()
    max_allowance_m: float = 0.0

    @property
    def ok(self) -> bool:
        return not self.problems


def plan_limits(plan: Plan, clearance_m: float | None = None) -> FlightLimits:
    """The platform's limits (``route.flight.limits``); an exporter's ``clearance_m`` overrides."""
    flight = plan.route.flight
    if flight is None:
        if clearance_m is None:
            raise UnsafePlanError("the route states no clearance_m: set clearance_m on the exporter")
        return FlightLimits(clearance_m=float(clearance_m))
    return flight.limits if clearance_m is None else dataclasses.replace(flight.limits, clearance_m=float(clearance_m))


def check_sorties(plan: Plan, sorties: list[Sortie], limits: FlightLimits) -> SafetyReport:
    """Every segment of every sortie's flown path keeps the clearance from targets and obstacles
    plus its tracking allowance (the position error, and at a corner flown through the corner's
    cut); every point but home is within the altitude band; every point is inside the geofence."""
    problems, mins, margins, allowances = [], [], [], [0.0]
    ground = plan.scene.ground_z_m if plan.scene.ground_z_m is not None else float(plan.route.home_m[2])
    for s in sorties:
        cut = s.corner_cut_m if s.corner_cut_m is not None else np.zeros(len(s.path_m))
        allowance = limits.position_error_m + np.maximum(cut[:-1], cut[1:])
        res = path_clearance(plan.scene.solids, s.path_m, limits.clearance_m + float(allowance.max(initial=0.0)))
        mins.append(res.min_m)
        margin = res.distances_m - allowance
        margins.append(float(margin.min(initial=np.inf)))
        allowances.append(float(allowance.max(initial=0.0)))
        for i in np.flatnonzero(margin < limits.clearance_m - 1e-6)[:3]:
            p = s.path_m[i]
            problems.append(f"sortie {s.number} segment {i} (from e={p[0]:.2f} n={p[1]:.2f} u={p[2]:.2f} m) "
                            f"passes {res.distances_m[i]:.2f} m from a surface; the clearance is {limits.clearance_m:g} m "
                            f"plus a tracking allowance of {allowance[i]:.2f} m")
        inner = s.path_m[1:-1]
        height = inner[:, 2] - ground
        for i in np.flatnonzero((height < limits.min_altitude_m - 1e-6) | (height > limits.max_altitude_m + 1e-6))[:3]:
            problems.append(f"sortie {s.number} point {i + 1} is {height[i]:.2f} m above ground, outside "
                            f"[{limits.min_altitude_m:g}, {limits.max_altitude_m:g}] m")
        if limits.geofence_m is not None:
            fence = shapely.Polygon(limits.geofence_m).buffer(1e-6)
            outside = ~shapely.contains_xy(fence, s.path_m[:, 0], s.path_m[:, 1])
            for i in np.flatnonzero(outside)[:3]:
                problems.append(f"sortie {s.number} point {i} (e={s.path_m[i, 0]:.2f} n={s.path_m[i, 1]:.2f}) "
                                "is outside the geofence")
    return SafetyReport(min_clearance_m=min(mins) if mins else float("inf"), problems=tuple(problems),
                        per_sortie_min_m=tuple(mins), min_with_allowance_m=min(margins) if margins else float("inf"),
                        per_sortie_with_allowance_m=tuple(margins), max_allowance_m=max(allowances))


def safe_sorties(plan: Plan, clearance_m: float | None = None) -> list[Sortie]:
    """The plan's sorties, or UnsafePlanError naming the first problems (nothing is written)."""
    sorties = plan_sorties(plan)
    report = check_sorties(plan, sorties, plan_limits(plan, clearance_m))
    if not report.ok:
        more = f" (+{len(report.problems) - 1} more)" if len(report.problems) > 1 else ""
        raise UnsafePlanError(f"refusing to export an unsafe flight: {report.problems[0]}{more}")
    return sorties
