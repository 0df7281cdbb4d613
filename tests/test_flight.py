"""A flying platform's typed results: FlightSortie's shape and the R9 conformance rule."""

import dataclasses

import numpy as np
import pytest

from vcpp import testing
from vcpp.stages import Flight, FlightLimits, FlightSortie, Leg, Route

HOME = np.zeros(3)


def leg(a, b, s=1.0):
    return Leg(points_m=np.array([a, b], float), duration_s=s)


def sortie(points, start, vehicle=1, home=HOME):
    """home -> each point -> home, visiting route positions start, start + 1, ..."""
    stops = [home, *points, home]
    return FlightSortie(visits=(start, start + len(points)), legs=tuple(leg(a, b) for a, b in zip(stops, stops[1:])),
                        duration_s=len(stops) - 1.0, vehicle=vehicle, home_m=None if home is HOME else np.asarray(home))


def route(*sorties, limits=FlightLimits(clearance_m=2.0, min_altitude_m=2.0, max_altitude_m=120.0)):
    n = sorties[-1].visits[1]
    flight = Flight(sorties=sorties, limits=limits, cruise_speed_m_s=5.0, yaw_rate_deg_s=45.0, hold_s=1.0)
    legs = tuple(leg(HOME, HOME) for _ in range(n + 1))
    return Route(order=np.arange(n), legs=legs, home_m=HOME, travel_s=0.0, inspection_s=0.0, flight=flight)


class Platform:
    name = "demo"


def test_a_sortie_has_one_leg_more_than_its_visits():
    with pytest.raises(ValueError, match=r"1 legs for visits 0..1 \(expected 2"):
        FlightSortie(visits=(0, 1), legs=(leg(HOME, HOME),), duration_s=1.0)
    with pytest.raises(ValueError, match="corner_cuts_m: 1 entries for 2 legs"):
        dataclasses.replace(sortie([[1, 0, 5]], 0), corner_cuts_m=((0.0, 0.0),))


def test_r9_accepts_sorties_that_split_the_visits_in_order_from_their_homes():
    other = np.array([30.0, 0.0, 0.0])
    testing.check_flight(Platform, route(sortie([[1, 0, 5], [2, 0, 5]], 0), sortie([[3, 0, 5]], 2),
                                         sortie([[31, 0, 5]], 3, vehicle=2, home=other)))


def test_r9_refuses_a_gap_between_sorties():
    with pytest.raises(testing.ConformanceError, match=r"R9.1 \[demo\]"):
        testing.check_flight(Platform, route(sortie([[1, 0, 5]], 0), sortie([[3, 0, 5]], 2)))


def test_r9_refuses_a_sortie_that_lands_elsewhere():
    bad = sortie([[1, 0, 5]], 0)
    bad = dataclasses.replace(bad, legs=(bad.legs[0], leg([1, 0, 5], [9, 9, 0])))
    with pytest.raises(testing.ConformanceError, match="R9.2"):
        testing.check_flight(Platform, route(bad))


def test_r9_refuses_an_empty_altitude_band():
    with pytest.raises(testing.ConformanceError, match="R9.3"):
        testing.check_flight(Platform, route(sortie([[1, 0, 5]], 0),
                                             limits=FlightLimits(clearance_m=1.0, min_altitude_m=50.0, max_altitude_m=10.0)))
