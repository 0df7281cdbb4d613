"""The flight exporters: QGC .plan, QGC WPL 110, KML, GeoJSON and a mission summary."""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar

from vcpp.model.plan import Plan
from vcpp.stages import ExportProblem, StageBase, StageContext
from vcpp_mavlink import mapfiles, qgc_plan, summary, wpl
from vcpp_mavlink.bundle import FlightBundle, FlightOptions, flight_bundle
from vcpp_mavlink.dialects import with_home


class _FlightExporter(StageBase):
    Options: ClassVar[type[FlightOptions]] = FlightOptions

    def export(self, problem: ExportProblem, ctx: StageContext) -> list[Path]:
        plan, out_dir = problem.plan, problem.out_dir
        bundle = flight_bundle(plan, self.options)  # refuses unsafe plans before writing anything
        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        return self.write(bundle, out_dir)

    def write(self, bundle: FlightBundle, out_dir: Path) -> list[Path]:
        raise NotImplementedError


class QgcPlanExporter(_FlightExporter):
    """QGroundControl .plan per sortie (home in plannedHomePosition, geofence polygon)."""

    name: ClassVar[str] = "qgc-plan"

    def write(self, bundle, out_dir):
        paths = []
        for s, items in zip(bundle.sorties, bundle.items):
            doc = qgc_plan.plan_document(items, firmware=bundle.settings.firmware, home=s.home_lat_lon_alt,
                                         cruise_speed_m_s=bundle.settings.cruise_speed_m_s,
                                         fence_lat_lon=bundle.fence_lat_lon(), max_altitude_m=bundle.ceiling_m())
            paths.append(qgc_plan.write_plan(out_dir / bundle.name(s, "plan"), doc))
        return paths


class WplExporter(_FlightExporter):
    """QGC WPL 110 per sortie; ArduPilot files start with the home item at seq 0."""

    name: ClassVar[str] = "wpl"

    def write(self, bundle, out_dir):
        paths = []
        for s, items in zip(bundle.sorties, bundle.items):
            rows = with_home(items, s) if bundle.settings.firmware == "ardupilot" else items
            path = out_dir / bundle.name(s, "waypoints")
            path.write_text(wpl.wpl_text(rows))
            paths.append(path)
        return paths


class GeoJsonExporter(_FlightExporter):
    """<stem>.geojson: every sortie (a fleet's tagged with vehicle and sortie); a fleet adds
    <stem>_vehicle<k>.geojson per vehicle, the map its pilot needs."""

    name: ClassVar[str] = "flight-geojson"

    def write(self, bundle, out_dir):
        fence = bundle.limits.geofence_m
        paths = []
        for suffix, sorties in _map_sets(bundle):
            path = out_dir / f"{bundle.options.stem}{suffix}.geojson"
            mapfiles.write_json(path, mapfiles.geojson_document(sorties, bundle.frame, fence))
            paths.append(path)
        return paths


class KmlExporter(_FlightExporter):
    """<stem>.kml: every sortie (a fleet's in one folder per vehicle); a fleet adds
    <stem>_vehicle<k>.kml per vehicle."""

    name: ClassVar[str] = "flight-kml"

    def write(self, bundle, out_dir):
        paths = []
        for suffix, sorties in _map_sets(bundle):
            path = out_dir / f"{bundle.options.stem}{suffix}.kml"
            path.write_text(mapfiles.kml_text(sorties, bundle.frame, f"{bundle.options.stem}{suffix}"))
            paths.append(path)
        return paths


def _map_sets(bundle: FlightBundle) -> list[tuple[str, list]]:
    """("", every sortie), then ("_vehicle<k>", vehicle k's sorties) for each fleet vehicle."""
    return [("", bundle.sorties)] + [(f"_vehicle{v}", [bundle.sorties[i] for i in idx])
                                     for v, idx in bundle.vehicles().items()]


class SummaryExporter(_FlightExporter):
    """mission_<firmware>_summary.json/.txt: items, distance, time, batteries, photos, clearance,
    per sortie (with its mission file's name and take-off time); a fleet's holds every vehicle
    (the coordinator's view, with when the last vehicle lands) and adds
    mission_<firmware>_vehicle<k>_summary.json/.txt per vehicle (its pilot's sorties and holds)."""

    name: ClassVar[str] = "mission-summary"

    def write(self, bundle, out_dir):
        flight = bundle.flight
        doc = summary.summary_document(bundle.sorties, bundle.items, bundle.settings.firmware,
                                       bundle.safety, bundle.limits.clearance_m,
                                       battery_s=flight and flight.battery_s,
                                       battery_reserve=flight and flight.battery_reserve,
                                       missions=[bundle.name(s, "")[:-1] for s in bundle.sorties],
                                       separation_m=flight and flight.separation_m)
        stem = f"{bundle.options.stem}_{bundle.options.firmware}"
        docs = [(f"{stem}_summary", doc)] + [(f"{stem}_vehicle{v}_summary", summary.vehicle_document(doc, v))
                                             for v in bundle.vehicles()]
        paths = []
        for name, d in docs:
            json_path, text_path = out_dir / f"{name}.json", out_dir / f"{name}.txt"
            mapfiles.write_json(json_path, d)
            text_path.write_text(summary.summary_text(d))
            paths += [json_path, text_path]
        return paths


EXPORTERS = (QgcPlanExporter, WplExporter, GeoJsonExporter, KmlExporter, SummaryExporter)
