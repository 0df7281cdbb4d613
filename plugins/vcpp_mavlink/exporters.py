"""The flight exporters: QGC .plan, QGC WPL 110, KML, GeoJSON and a mission summary."""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar

from vcpp.model.plan import Plan
from vcpp.stages import StageBase
from vcpp_mavlink import mapfiles, qgc_plan, summary, wpl
from vcpp_mavlink.bundle import FlightBundle, FlightOptions, flight_bundle
from vcpp_mavlink.dialects import with_home


class _FlightExporter(StageBase):
    Options: ClassVar[type[FlightOptions]] = FlightOptions

    def export(self, plan: Plan, out_dir: Path) -> list[Path]:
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
    name: ClassVar[str] = "flight-geojson"

    def write(self, bundle, out_dir):
        path = out_dir / f"{bundle.options.stem}.geojson"
        mapfiles.write_json(path, mapfiles.geojson_document(bundle.sorties, bundle.frame, bundle.limits.geofence_m))
        return [path]


class KmlExporter(_FlightExporter):
    name: ClassVar[str] = "flight-kml"

    def write(self, bundle, out_dir):
        path = out_dir / f"{bundle.options.stem}.kml"
        path.write_text(mapfiles.kml_text(bundle.sorties, bundle.frame, bundle.options.stem))
        return [path]


class SummaryExporter(_FlightExporter):
    """mission_<firmware>_summary.json/.txt: items, distance, time, batteries, photos, clearance."""

    name: ClassVar[str] = "mission-summary"

    def write(self, bundle, out_dir):
        extras = bundle.plan_extras
        doc = summary.summary_document(bundle.sorties, bundle.items, bundle.settings.firmware,
                                       bundle.safety, bundle.limits.clearance_m,
                                       battery_s=extras.get("battery_s"), battery_reserve=extras.get("battery_reserve"))
        stem = f"{bundle.options.stem}_{bundle.options.firmware}_summary"
        json_path, text_path = out_dir / f"{stem}.json", out_dir / f"{stem}.txt"
        mapfiles.write_json(json_path, doc)
        text_path.write_text(summary.summary_text(doc))
        return [json_path, text_path]


EXPORTERS = (QgcPlanExporter, WplExporter, GeoJsonExporter, KmlExporter, SummaryExporter)
