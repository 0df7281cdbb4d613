"""Geodetic <-> local metres for footprints (vcpp.geo ENU), and the thesis's haversine mapping."""

from __future__ import annotations

import numpy as np

from vcpp.geo import LocalFrame

# the mean Earth radius, for the haversine mapping of the thesis's Eqn. 5.1 (the thesis gives no radius)
EARTH_RADIUS_M = 6371000.0


def lonlat_to_xy(frame: LocalFrame, lonlat: np.ndarray) -> np.ndarray:
    """(k, 2) east/north metres of (k, 2) lon/lat degrees taken at the origin's height.

    The ground is the tangent plane z = 0; the curvature drop (d^2 / 2R, 8 cm at 1 km) is dropped."""
    lonlat = np.asarray(lonlat, float).reshape(-1, 2)
    enu = frame.to_local(lonlat[:, 1], lonlat[:, 0])
    return enu[:, :2]


def xy_to_lonlat(frame: LocalFrame, xy: np.ndarray) -> np.ndarray:
    """(k, 2) lon/lat degrees of (k, 2) east/north metres: the exact inverse of ``lonlat_to_xy``."""
    xy = np.asarray(xy, float).reshape(-1, 2)
    first = frame.to_geodetic(np.column_stack([xy, np.zeros(len(xy))]))
    # put the point back on the origin's height surface: the same curvature drop the forward
    # direction discarded, so the round trip is exact (the residual shrinks by another d / R)
    drop = frame.to_local(first[:, 0], first[:, 1])[:, 2]
    return frame.to_geodetic(np.column_stack([xy, drop]))[:, [1, 0]]


def haversine_m(lat1_deg, lon1_deg, lat2_deg, lon2_deg, radius_m: float = EARTH_RADIUS_M) -> np.ndarray:
    """Great-circle distance on a sphere (the standard haversine formula the thesis cites)."""
    p1, p2 = np.radians(lat1_deg), np.radians(lat2_deg)
    dp, dl = p2 - p1, np.radians(np.asarray(lon2_deg) - np.asarray(lon1_deg))
    a = np.sin(dp / 2) ** 2 + np.cos(p1) * np.cos(p2) * np.sin(dl / 2) ** 2
    return 2 * radius_m * np.arcsin(np.sqrt(a))


def haversine_xy(lat0_deg: float, lon0_deg: float, lat_deg, lon_deg) -> np.ndarray:
    """The thesis's mapping (sec. 5.2.1): x / y are the haversine distances from the origin vertex
    along the longitude / latitude directions, signed. (k, 2) metres."""
    lat, lon = np.asarray(lat_deg, float), np.asarray(lon_deg, float)
    x = np.sign(lon - lon0_deg) * haversine_m(lat0_deg, lon0_deg, lat0_deg, lon)
    y = np.sign(lat - lat0_deg) * haversine_m(lat0_deg, lon0_deg, lat, lon0_deg)
    return np.column_stack([x, y])
