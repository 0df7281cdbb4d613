"""The mission summary: per sortie items, distance, time, photos; batteries in total; per vehicle of a fleet."""

from __future__ import annotations

from vcpp_mavlink.flight import Sortie
from vcpp_mavlink.items import MissionItem
from vcpp_mavlink.safety import SafetyReport


def summary_document(sorties: list[Sortie], items: list[list[MissionItem]], firmware: str,
                     safety: SafetyReport, clearance_m: float, battery_s: float | None = None,
                     battery_reserve: float | None = None, missions: list[str] | None = None,
                     separation_m: float | None = None) -> dict:
    """Every sortie of every vehicle; ``missions`` names each sortie's mission file (no suffix).
    A fleet's document adds ``vehicles`` (each vehicle's take-off time, end and totals) and
    ``mission_end_s``, when the last vehicle lands."""
    rows = []
    for i, (s, its, lo, margin) in enumerate(zip(sorties, items, safety.per_sortie_min_m,
                                                 safety.per_sortie_with_allowance_m)):
        rows.append({"vehicle": s.vehicle, "sortie": s.number, "mission": missions[i] if missions else None,
                     "start_s": round(s.start_s, 1), "end_s": round(s.start_s + s.duration_s, 1),
                     "items": len(its), "photos": len(s.shots),
                     "waypoints": sum(1 for i in its if i.has_position),
                     "distance_m": round(s.length_m, 2), "time_s": round(s.duration_s, 1),
                     "min_clearance_m": round(lo, 3), "min_clearance_with_allowance_m": round(margin, 3),
                     "home_lat_lon_alt": [round(v, 9) for v in s.home_lat_lon_alt],
                     "path_m": [[round(float(v), 4) for v in p] for p in s.path_m],
                     "corner_cut_m": [round(float(c), 3) for c in (s.corner_cut_m if s.corner_cut_m is not None
                                                                    else [0.0] * len(s.path_m))]})
    doc = {
        "firmware": firmware, **_totals(rows),
        "clearance_m": clearance_m,
        "min_clearance_m": round(safety.min_clearance_m, 3),
        "min_clearance_with_allowance_m": round(safety.min_with_allowance_m, 3),
        "max_tracking_allowance_m": round(safety.max_allowance_m, 3),
        "battery_s": battery_s, "battery_reserve": battery_reserve,
        "time_model": "flown time: acceleration, stops at shots, yaw, take-off and landing (vcpp_multirotor.timing)",
        "sorties": rows,
    }
    if len({r["vehicle"] for r in rows}) > 1:
        doc["separation_m"] = separation_m
        doc["mission_end_s"] = max(r["end_s"] for r in rows)
        doc["vehicles"] = [{"vehicle": v, **_totals([r for r in rows if r["vehicle"] == v])}
                           for v in sorted({r["vehicle"] for r in rows})]
    return doc


def vehicle_document(doc: dict, vehicle: int) -> dict:
    """One fleet vehicle's summary, for its pilot: its sorties only, when each may take off."""
    rows = [r for r in doc["sorties"] if r["vehicle"] == vehicle]
    own = {k: v for k, v in doc.items() if k not in ("vehicles", "sorties", "min_clearance_m",
                                                      "min_clearance_with_allowance_m")}
    return {**own, "vehicle": vehicle, "fleet_vehicles": len(doc["vehicles"]), **_totals(rows),
            "min_clearance_m": min(r["min_clearance_m"] for r in rows),
            "min_clearance_with_allowance_m": min(r["min_clearance_with_allowance_m"] for r in rows),
            "sorties": rows}


def _totals(rows: list[dict]) -> dict:
    return {"batteries": len(rows), "photos": sum(r["photos"] for r in rows),
            "items": sum(r["items"] for r in rows),
            "distance_m": round(sum(r["distance_m"] for r in rows), 2),
            "time_s": round(sum(r["time_s"] for r in rows), 1),
            "takes_off_s": min(r["start_s"] for r in rows), "ends_s": max(r["end_s"] for r in rows)}


def summary_text(doc: dict) -> str:
    fleet = "vehicles" in doc or "vehicle" in doc
    head = (f"vehicle {doc['vehicle']} of {doc['fleet_vehicles']}: " if "vehicle" in doc else
            f"{len(doc['vehicles'])} vehicles: " if fleet else "")
    lines = [f"{head}{doc['firmware']} mission: {doc['batteries']} sortie(s), {doc['photos']} photos, "
             f"{doc['items']} items, {doc['distance_m']:.0f} m, {doc['time_s'] / 60:.1f} min"
             + (" flying in total" if "vehicles" in doc else "") + f"; "
             f"min clearance {doc['min_clearance_m']:.2f} m planned, {doc['min_clearance_with_allowance_m']:.2f} m "
             f"less the tracking allowance (up to {doc['max_tracking_allowance_m']:.2f} m; required {doc['clearance_m']:g} m)"]
    if fleet:
        lines.append(f"  take-off times count from the mission start; a vehicle must not take off earlier: "
                     f"its hold keeps {doc.get('separation_m') or 0:g} m from the other vehicles"
                     + (f"; all vehicles are down after {doc['mission_end_s'] / 60:.1f} min" if "vehicles" in doc else ""))
    for v in doc.get("vehicles", ()):
        lines.append(f"  vehicle {v['vehicle']}: {v['batteries']} sortie(s), {v['photos']} photos, "
                     f"{v['time_s'] / 60:.1f} min flying, takes off at +{v['takes_off_s']:.0f} s, down at "
                     f"+{v['ends_s'] / 60:.1f} min")
    for r in doc["sorties"]:
        who = f"vehicle {r['vehicle']} " if "vehicles" in doc else ""
        when = f"takes off at +{r['start_s']:.0f} s, " if fleet else ""
        name = f" ({r['mission']})" if r.get("mission") else ""
        lines.append(f"  {who}sortie {r['sortie']}{name}: {when}{r['photos']} photos, {r['items']} items, "
                     f"{r['distance_m']:.0f} m, {r['time_s'] / 60:.1f} min, min clearance {r['min_clearance_m']:.2f} m")
    return "\n".join(lines) + "\n"
