"""The flight a plan asks for: per sortie, the take-off, the path points and the shots."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from vcpp.errors import StageError, UnsafePlanError
from vcpp.geo import LocalFrame
from vcpp.model.plan import Plan
from vcpp.stages import FlightSortie, Route
from vcpp_mavlink.attitude import heading_pitch_deg, roll_deg
from vcpp_mavlink.geodesy import amsl_m

VERTICAL_TOL_M = 0.05
MAX_ROLL_DEG = 1.0


@dataclass(frozen=True)
class Step:
    """A point of the path in visiting order: a shot (``shot`` = viewpoint index in visit order)
    or a pass-through point of a detour (``shot`` = None). Heading/pitch: where the camera
    points at the next shot."""

    position_m: np.ndarray
    lat_deg: float
    lon_deg: float
    rel_alt_m: float
    heading_deg: float
    pitch_deg: float
    shot: int | None = None
    stop: bool = False  # a detour corner the vehicle must stop at (cutting it would break the clearance)


@dataclass(frozen=True)
class Sortie:
    """One battery: take off at home, fly ``steps``, come back. ``path_m`` is the whole flown
    polyline in the local frame (home, above home, steps..., above home, home); ``duration_s``
    the flight time including the hover at each shot."""

    number: int
    home_lat_lon_alt: tuple[float, float, float]  # altitude: metres AMSL
    takeoff_rel_alt_m: float
    steps: tuple[Step, ...]
    path_m: np.ndarray
    duration_s: float
    vehicle: int = 1  # which vehicle of a fleet flies it (number counts that vehicle's sorties)
    start_s: float = 0.0  # when it takes off, from the start of the whole mission
    home_frame_alt_m: float = 0.0  # home's altitude in the local frame's height reference
    corner_cut_m: np.ndarray | None = None  # per point of path_m: how far the flown track may cut it

    @property
    def shots(self) -> list[Step]:
        return [s for s in self.steps if s.shot is not None]

    @property
    def length_m(self) -> float:
        return float(np.sum(np.linalg.norm(np.diff(self.path_m, axis=0), axis=1)))


def plan_frame(plan: Plan) -> LocalFrame:
    if plan.scene.origin is None:
        raise StageError("the scene has no geodetic origin: add an [origin] table (lat_deg, lon_deg) "
                         "to the mission or use a geo-referenced target")
    return LocalFrame(plan.scene.origin)


def plan_sorties(plan: Plan) -> list[Sortie]:
    """The plan's sorties (``route.flight.sorties`` when the platform flies; else one sortie of
    the whole route)."""
    route = plan.route
    frame = plan_frame(plan)
    vps = plan.viewpoints
    rolled = np.abs(roll_deg(vps.rotations)) > MAX_ROLL_DEG
    if np.any(rolled):
        i = int(np.flatnonzero(rolled)[0])
        raise UnsafePlanError(f"viewpoint {i} has a camera roll of {roll_deg(vps.rotations)[i]:.1f} deg; "
                              "a roll-free gimbal cannot take it")
    heading, pitch = heading_pitch_deg(vps.rotations)
    home_m = np.asarray(route.home_m, float)
    home_geo = frame.to_geodetic(home_m)[0]  # altitude in the origin's reference (relative heights use it)
    per_visit_s = route.inspection_s / max(len(route.order), 1)
    out, numbers = [], {}
    for part in route_sorties(route):
        start, stop = (int(v) for v in part.visits)
        legs = tuple(part.legs)
        vehicle = int(part.vehicle)  # a fleet's sorties each fly from their vehicle's home
        numbers[vehicle] = numbers.get(vehicle, 0) + 1
        own = home_m if part.home_m is None else np.asarray(part.home_m, float)
        geo = home_geo if part.home_m is None else frame.to_geodetic(own)[0]
        cuts = part.corner_cuts_m or [(0.0,) * len(leg.points_m) for leg in legs]
        stops = part.corner_stops or [(False,) * len(leg.points_m) for leg in legs]
        sortie = _sortie(numbers[vehicle], frame, own, geo, legs, range(start, stop), heading, pitch, cuts, stops)
        amsl = (float(geo[0]), float(geo[1]), amsl_m(plan.scene.origin, *geo))
        out.append(dataclasses.replace(sortie, duration_s=sortie.duration_s + per_visit_s * (stop - start),
                                       vehicle=vehicle, start_s=float(part.start_s), home_lat_lon_alt=amsl))
    return out


def route_sorties(route: Route) -> tuple[FlightSortie, ...]:
    """The platform's sorties, or the whole route as one (a platform that does not fly states none)."""
    if route.flight is not None and route.flight.sorties:
        return route.flight.sorties
    try:
        return (FlightSortie(visits=(0, len(route.order)), legs=tuple(route.legs), duration_s=route.total_s),)
    except ValueError as exc:
        raise StageError(f"sortie 1: {exc}") from None


def _sortie(number, frame, home_m, home_geo, legs, visits, heading, pitch, leg_cuts, leg_stops) -> Sortie:
    points, owners, cuts, stops = [], [], [], []  # owner: index into visits of the shot a point leads to (or -1 = home)
    for i, (leg, cut, stop) in enumerate(zip(legs, leg_cuts, leg_stops)):
        pts = np.asarray(leg.points_m, float)
        points.extend(pts[1:])
        owners.extend([i] * (len(pts) - 1))
        cuts.extend(list(cut)[1:] if len(cut) == len(pts) else [0.0] * (len(pts) - 1))
        stops.extend(list(stop)[1:] if len(stop) == len(pts) else [False] * (len(pts) - 1))
    points = np.array(points).reshape(-1, 3)
    points, owners, cuts, stops = points[:-1], owners[:-1], cuts[:-1], stops[:-1]  # the last point is home: RTL / land takes it
    if len(points) == 0:
        raise StageError(f"sortie {number}: the route has no points")
    above_home = home_m + np.array([0.0, 0.0, max(points[0][2] - home_m[2], 1.0)])
    if _vertical(points[0], home_m):
        above_home = points[0]
        points, owners, cuts, stops = points[1:], owners[1:], cuts[1:], stops[1:]
    if not _vertical(points[-1], home_m):  # come back level, then descend vertically
        points = np.vstack([points, home_m + [0.0, 0.0, points[-1][2] - home_m[2]]])
        owners, cuts, stops = owners + [len(legs) - 1], cuts + [0.0], stops + [False]
    geo = frame.to_geodetic(points)
    home_alt = home_geo[2]
    visit_list = list(visits)
    steps = []
    last_heading = float(heading[visit_list[0]]) if visit_list else 0.0
    for j, (p, g, owner, stop) in enumerate(zip(points, geo, owners, stops)):
        is_shot = owner < len(visit_list) and (j + 1 == len(owners) or owners[j + 1] != owner)
        v = visit_list[owner] if owner < len(visit_list) else None
        h = float(heading[v]) if v is not None else last_heading
        pt = float(pitch[v]) if v is not None else 0.0
        steps.append(Step(position_m=p, lat_deg=float(g[0]), lon_deg=float(g[1]),
                          rel_alt_m=float(g[2] - home_alt), heading_deg=h, pitch_deg=pt,
                          shot=v if is_shot else None, stop=bool(stop) and not is_shot))
        last_heading = h
    takeoff_alt = float(frame.to_geodetic(above_home)[0][2] - home_alt)
    path = np.vstack([home_m, above_home, points, home_m])
    duration = float(sum(leg.duration_s for leg in legs))
    return Sortie(number=number, home_lat_lon_alt=tuple(float(v) for v in home_geo), home_frame_alt_m=float(home_alt),
                  takeoff_rel_alt_m=takeoff_alt, steps=tuple(steps), path_m=path, duration_s=duration,
                  corner_cut_m=np.array([0.0, 0.0, *cuts, 0.0]))


def _vertical(p: np.ndarray, home_m: np.ndarray) -> bool:
    return bool(np.hypot(*(np.asarray(p)[:2] - home_m[:2])) <= VERTICAL_TOL_M and p[2] > home_m[2])
