"""The `multirotor` platform: admissible airspace, lazy collision-free travel, routes in sorties."""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from vcpp.model.scene import Scene
from vcpp.model.viewpoints import Viewpoints
from vcpp.stages import HOME, Flight, FlightLimits, FlightSortie, Leg, Route, Selection, StageBase, StageContext

from vcpp_algorithms.tour import nearest_neighbour_2opt
from vcpp_multirotor.airspace import Airspace
from vcpp_multirotor.battery import split_sorties, usable_s
from vcpp_multirotor.options import MultirotorOptions
from vcpp_multirotor.travel import MultirotorTravel

UP = np.array([0.0, 0.0, 1.0])


class MultirotorPlatform(StageBase):
    """A multicopter flying from ``home``: candidates must lie in the altitude band, inside the
    geofence and at least ``clearance_m`` from every surface; legs are straight where that keeps
    the clearance, else detours on a lattice roadmap (over roofs or around); a tour longer than
    ``battery_s`` is split into sorties that each start and end at home."""

    name: ClassVar[str] = "multirotor"
    Options: ClassVar[type[MultirotorOptions]] = MultirotorOptions

    def __init__(self, options=None):
        super().__init__(options)
        self._airspace: tuple[int, Airspace] | None = None

    def airspace(self, scene: Scene) -> Airspace:
        if self._airspace is None or self._airspace[0] != id(scene):
            self._airspace = (id(scene), Airspace(scene, self.options))
        return self._airspace[1]

    def admissible(self, scene: Scene, positions_m: np.ndarray) -> np.ndarray:
        return self.airspace(scene).admissible(positions_m)

    def filter(self, scene: Scene, candidates: Viewpoints, ctx: StageContext) -> np.ndarray:
        return self.admissible(scene, candidates.positions_m)

    def travel_model(self, scene: Scene, candidates: Viewpoints, ctx: StageContext) -> MultirotorTravel:
        air = self.airspace(scene)
        air.check_home()
        planner = air.planner(np.vstack([candidates.positions_m, air.home_m[None]]))
        return MultirotorTravel(candidates.positions_m, headings_deg(candidates.rotations), air.home_m,
                                air.takeoff_m, air.speeds, self.options.hover_s, planner, air.kinematics)

    def route(self, scene: Scene, candidates: Viewpoints, selection: Selection, travel, ctx: StageContext) -> Route:
        if not isinstance(travel, MultirotorTravel):  # e.g. a model built before filtering
            travel = self.travel_model(scene, candidates, ctx)
        chosen = np.asarray(selection.chosen, int)
        order = chosen if selection.ordered else chosen[self._tour(travel, chosen)]
        sorties = self._sorties(travel, order)
        legs, parts = [], []
        for k, (start, stop) in enumerate(sorties):
            visit = order[start:stop]
            path = np.concatenate([[HOME], visit, [HOME]])
            sortie_legs = tuple(_leg(travel, int(a), int(b)) for a, b in zip(path[:-1], path[1:]))
            pairs = list(zip(path[:-1], path[1:]))
            parts.append(FlightSortie(visits=(start, stop), legs=sortie_legs,
                                      corner_cuts_m=tuple(travel.corner_cuts_m(int(a), int(b)) for a, b in pairs),
                                      corner_stops=tuple(travel.corner_stops(int(a), int(b)) for a, b in pairs),
                                      duration_s=sum(l.duration_s for l in sortie_legs) + travel.inspection_s * len(visit)))
            if legs:  # last -> home and home -> next first make one contract leg through home
                back = legs.pop()
                legs.append(Leg(points_m=np.vstack([back.points_m, sortie_legs[0].points_m[1:]]),
                                duration_s=back.duration_s + sortie_legs[0].duration_s))
                legs.extend(sortie_legs[1:])
            else:
                legs.extend(sortie_legs)
        if not legs:
            legs = [_leg(travel, HOME, HOME)]
        return Route(order=order, legs=tuple(legs), home_m=travel.home_m,
                     travel_s=float(sum(l.duration_s for l in legs)),
                     inspection_s=travel.inspection_s * len(order), nodes=order.copy(),
                     flight=self.flight(scene, parts))

    def _tour(self, travel: MultirotorTravel, chosen: np.ndarray) -> np.ndarray:
        """Nearest neighbour + 2-opt on the lower bounds (exact legs are planned afterwards)."""
        nodes = np.concatenate([[HOME], chosen])
        return nearest_neighbour_2opt(travel.lower_bound_s(nodes[:, None], nodes[None, :]))

    def _sorties(self, travel: MultirotorTravel, order: np.ndarray) -> list[tuple[int, int]]:
        n = len(order)
        if self.options.battery_s is None or n == 0:
            return [(0, n)] if n else []
        home = np.full(n, HOME)
        return split_sorties(n, travel.travel_s(home, order), travel.travel_s(order, home),
                             travel.travel_s(order[:-1], order[1:]), travel.inspection_s,
                             usable_s(self.options.battery_s, self.options.battery_reserve))

    def flight(self, scene: Scene, sorties: list[FlightSortie], separation_m: float | None = None) -> Flight:
        """The sorties with the limits and settings they were planned with, for the flight exporters."""
        o, air = self.options, self.airspace(scene)
        limits = FlightLimits(clearance_m=float(o.clearance_m), position_error_m=float(o.position_error_m),
                              min_altitude_m=float(o.min_altitude_m), max_altitude_m=float(o.max_altitude_m),
                              geofence_m=None if air.fence_m is None else np.array(air.fence_m, float))
        return Flight(sorties=tuple(sorties), limits=limits, cruise_speed_m_s=float(o.cruise_speed_m_s),
                      yaw_rate_deg_s=float(o.yaw_rate_deg_s), hold_s=float(o.hover_s), battery_s=o.battery_s,
                      battery_reserve=o.battery_reserve, separation_m=separation_m)


def _leg(travel: MultirotorTravel, a: int, b: int) -> Leg:
    if a == b == HOME:
        return Leg(points_m=np.vstack([travel.home_m, travel.home_m]), duration_s=0.0)
    return Leg(points_m=travel.require_leg(a, b), duration_s=travel.leg_s(a, b))


def headings_deg(rotations: np.ndarray) -> np.ndarray:
    """(n,) heading (deg from north, clockwise) of each camera's image-up direction."""
    right = np.asarray(rotations, float).reshape(-1, 3, 3)[:, :, 0]
    forward = np.cross(np.broadcast_to(UP, right.shape), right)
    return np.degrees(np.arctan2(forward[:, 0], forward[:, 1])) % 360.0
