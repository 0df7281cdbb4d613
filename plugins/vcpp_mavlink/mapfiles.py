"""KML and GeoJSON of the flown path, the shots and the geofence, for a map."""

from __future__ import annotations

import json
from xml.sax.saxutils import escape

import numpy as np

from vcpp.geo import LocalFrame
from vcpp_mavlink.flight import Sortie



def geojson_document(sorties: list[Sortie], frame: LocalFrame, fence_m: np.ndarray | None) -> dict:
    """FeatureCollection: one LineString per sortie ([lon, lat, alt rel. home]), a Point per shot;
    ``altitude_frame`` states it (GeoJSON itself has none)."""
    features = []
    for s in sorties:
        geo = frame.to_geodetic(s.path_m)
        home_alt = s.home_frame_alt_m
        line = [[round(g[1], 9), round(g[0], 9), round(g[2] - home_alt, 3)] for g in geo]
        features.append({"type": "Feature", "geometry": {"type": "LineString", "coordinates": line},
                         "properties": {"kind": "path", "vehicle": s.vehicle, "sortie": s.number, "length_m": round(s.length_m, 2),
                                        "start_s": round(s.start_s, 1), "duration_s": round(s.duration_s, 1)}})
        for shot in s.shots:
            features.append({"type": "Feature",
                             "geometry": {"type": "Point", "coordinates": [round(shot.lon_deg, 9), round(shot.lat_deg, 9),
                                                                           round(shot.rel_alt_m, 3)]},
                             "properties": {"kind": "viewpoint", "vehicle": s.vehicle, "sortie": s.number, "viewpoint": shot.shot,
                                            "heading_deg": round(shot.heading_deg, 2),
                                            "gimbal_pitch_deg": round(shot.pitch_deg, 2)}})
    if fence_m is not None and len(fence_m):
        ring = frame.to_geodetic(np.column_stack([fence_m, np.zeros(len(fence_m))]))
        coords = [[round(g[1], 9), round(g[0], 9)] for g in ring]
        coords.append(coords[0])
        features.append({"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [coords]},
                         "properties": {"kind": "geofence"}})
    return {"type": "FeatureCollection", "altitude_frame": "metres above home (the ground at take-off)",
            "features": features}


def kml_text(sorties: list[Sortie], frame: LocalFrame, name: str) -> str:
    """KML 2.2: a path per sortie (altitudes relative to the ground at home) and shot placemarks;
    a fleet's in one Folder per vehicle, so a map shows or hides each vehicle's flights."""
    parts = [f'<?xml version="1.0" encoding="UTF-8"?>\n<kml xmlns="http://www.opengis.net/kml/2.2">\n'
             f"<Document><name>{escape(name)}</name>"]
    vehicles = sorted({s.vehicle for s in sorties})
    for v in vehicles:
        if len(vehicles) > 1:
            parts.append(f"<Folder><name>vehicle {v}</name>")
        for s in (x for x in sorties if x.vehicle == v):
            parts += _kml_sortie(s, frame, f"vehicle {v} " if len(vehicles) > 1 else "")
        if len(vehicles) > 1:
            parts.append("</Folder>")
    parts.append("</Document>\n</kml>\n")
    return "\n".join(parts)


def _kml_sortie(s: Sortie, frame: LocalFrame, who: str) -> list[str]:
    geo = frame.to_geodetic(s.path_m)
    coords = " ".join(f"{g[1]:.9f},{g[0]:.9f},{g[2] - s.home_frame_alt_m:.3f}" for g in geo)
    when = f", takes off at +{s.start_s:.0f} s" if who else ""
    parts = [f"<Placemark><name>{who}sortie {s.number}</name><description>{s.length_m:.0f} m, "
             f"{s.duration_s / 60:.1f} min{when}</description><LineString><altitudeMode>relativeToGround"
             f"</altitudeMode><coordinates>{coords}</coordinates></LineString></Placemark>"]
    for shot in s.shots:
        parts.append(f"<Placemark><name>{who}viewpoint {shot.shot}</name><description>heading "
                     f"{shot.heading_deg:.1f} deg, gimbal pitch {shot.pitch_deg:.1f} deg</description>"
                     f"<Point><altitudeMode>relativeToGround</altitudeMode><coordinates>{shot.lon_deg:.9f},"
                     f"{shot.lat_deg:.9f},{shot.rel_alt_m:.3f}</coordinates></Point></Placemark>")
    return parts


def write_json(path, document) -> None:
    path.write_text(json.dumps(document, indent=1, allow_nan=False) + "\n")
