"""The mission summary: per sortie items, distance, time, photos; batteries in total."""

from __future__ import annotations

from vcpp_mavlink.flight import Sortie
from vcpp_mavlink.items import MissionItem
from vcpp_mavlink.safety import SafetyReport


def summary_document(sorties: list[Sortie], items: list[list[MissionItem]], firmware: str,
                     safety: SafetyReport, clearance_m: float, battery_s: float | None = None,
                     battery_reserve: float | None = None) -> dict:
    rows = []
    for s, its, lo, margin in zip(sorties, items, safety.per_sortie_min_m, safety.per_sortie_with_allowance_m):
        rows.append({"vehicle": s.vehicle, "sortie": s.number, "start_s": round(s.start_s, 1), "items": len(its), "photos": len(s.shots),
                     "waypoints": sum(1 for i in its if i.has_position),
                     "distance_m": round(s.length_m, 2), "time_s": round(s.duration_s, 1),
                     "min_clearance_m": round(lo, 3), "min_clearance_with_allowance_m": round(margin, 3),
                     "path_m": [[round(float(v), 4) for v in p] for p in s.path_m],
                     "corner_cut_m": [round(float(c), 3) for c in (s.corner_cut_m if s.corner_cut_m is not None
                                                                    else [0.0] * len(s.path_m))]})
    return {
        "firmware": firmware,
        "batteries": len(sorties),
        "photos": sum(r["photos"] for r in rows),
        "items": sum(r["items"] for r in rows),
        "distance_m": round(sum(r["distance_m"] for r in rows), 2),
        "time_s": round(sum(r["time_s"] for r in rows), 1),
        "clearance_m": clearance_m,
        "min_clearance_m": round(safety.min_clearance_m, 3),
        "min_clearance_with_allowance_m": round(safety.min_with_allowance_m, 3),
        "max_tracking_allowance_m": round(safety.max_allowance_m, 3),
        "battery_s": battery_s, "battery_reserve": battery_reserve,
        "time_model": "flown time: acceleration, stops at shots, yaw, take-off and landing (vcpp_multirotor.timing)",
        "sorties": rows,
    }


def summary_text(doc: dict) -> str:
    lines = [f"{doc['firmware']} mission: {doc['batteries']} sortie(s), {doc['photos']} photos, "
             f"{doc['items']} items, {doc['distance_m']:.0f} m, {doc['time_s'] / 60:.1f} min; "
             f"min clearance {doc['min_clearance_m']:.2f} m planned, {doc['min_clearance_with_allowance_m']:.2f} m "
             f"less the tracking allowance (up to {doc['max_tracking_allowance_m']:.2f} m; required {doc['clearance_m']:g} m)"]
    for r in doc["sorties"]:
        who = f"vehicle {r['vehicle']} " if len({x['vehicle'] for x in doc['sorties']}) > 1 else ""
        lines.append(f"  {who}sortie {r['sortie']}: {r['photos']} photos, {r['items']} items, "
                     f"{r['distance_m']:.0f} m, {r['time_s'] / 60:.1f} min, min clearance {r['min_clearance_m']:.2f} m")
    return "\n".join(lines) + "\n"
