"""A flying platform's sorties and flight limits, as flight exporters and uploaders read them from the Route."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from vcpp.stages.platform import Leg


@dataclass(frozen=True, kw_only=True, eq=False)
class FlightSortie:
    """One battery: the vehicle takes off at its home, flies ``legs`` and lands there again.

    visits        : (start, stop), the slice of ``Route.order`` this sortie photographs
    legs          : stop - start + 1 moves, home -> first visit, ..., last visit -> home
    duration_s    : flight time, moves plus the hold at each visit
    vehicle       : which vehicle of a fleet flies it (from 1)
    start_s       : when it takes off, from the start of the whole mission
    home_m        : this vehicle's take-off point in the local frame (None: ``Route.home_m``)
    corner_cuts_m : per leg, per point: how far the flown track may cut that corner (None: 0)
    corner_stops  : per leg, per point: a corner the vehicle must stop at (None: none)
    """

    visits: tuple[int, int]
    legs: tuple[Leg, ...]
    duration_s: float
    vehicle: int = 1
    start_s: float = 0.0
    home_m: np.ndarray | None = None
    corner_cuts_m: tuple[tuple[float, ...], ...] | None = None
    corner_stops: tuple[tuple[bool, ...], ...] | None = None

    def __post_init__(self) -> None:
        start, stop = self.visits
        if not 0 <= start <= stop or len(self.legs) != stop - start + 1:
            raise ValueError(f"FlightSortie: {len(self.legs)} legs for visits {start}..{stop} "
                             f"(expected {stop - start + 1}: home -> each visit -> home)")
        for name in ("corner_cuts_m", "corner_stops"):
            per_leg = getattr(self, name)
            if per_leg is not None and len(per_leg) != len(self.legs):
                raise ValueError(f"FlightSortie.{name}: {len(per_leg)} entries for {len(self.legs)} legs")


@dataclass(frozen=True, kw_only=True, eq=False)
class FlightLimits:
    """The envelope the platform planned in; a flight exporter proves the flown path keeps it.

    clearance_m      : least distance from every target and obstacle surface
    position_error_m : how far the vehicle may stray from the planned path (tracking allowance)
    min_altitude_m   : lowest height above the ground for every point but home
    max_altitude_m   : highest height above the ground
    geofence_m       : (k, 2) polygon of local (east, north) metres every point stays in (None: none)
    """

    clearance_m: float
    position_error_m: float = 0.0
    min_altitude_m: float = 0.0
    max_altitude_m: float = float("inf")
    geofence_m: np.ndarray | None = None


@dataclass(frozen=True, kw_only=True, eq=False)
class Flight:
    """What a flying platform's Route carries for flight exporters and uploaders.

    sorties          : in flying order (a fleet's: vehicle by vehicle)
    limits           : the envelope the flight must keep
    cruise_speed_m_s : the horizontal speed the timing assumed
    yaw_rate_deg_s   : the turn rate the timing assumed
    hold_s           : the hold at each shot
    battery_s        : flight time one battery allows (None: not limited, one sortie)
    battery_reserve  : share of ``battery_s`` each sortie keeps unused
    separation_m     : a fleet's least distance between two vehicles (None: one vehicle)
    """

    sorties: tuple[FlightSortie, ...]
    limits: FlightLimits
    cruise_speed_m_s: float
    yaw_rate_deg_s: float
    hold_s: float
    battery_s: float | None = None
    battery_reserve: float = 0.0
    separation_m: float | None = None
