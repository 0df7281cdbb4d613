"""vcpp_mavlink: flight-safe MAVLink missions (ArduPilot, PX4), QGC/WPL/KML/GeoJSON files, upload."""

import vcpp


@vcpp.hookimpl
def vcpp_register_exporters(register):
    register.lazy("qgc-plan", "vcpp_mavlink.exporters:QgcPlanExporter")
    register.lazy("wpl", "vcpp_mavlink.exporters:WplExporter")
    register.lazy("flight-kml", "vcpp_mavlink.exporters:KmlExporter")
    register.lazy("flight-geojson", "vcpp_mavlink.exporters:GeoJsonExporter")
    register.lazy("mission-summary", "vcpp_mavlink.exporters:SummaryExporter")


@vcpp.hookimpl
def vcpp_register_checkers(register):
    register.lazy("clearance", "vcpp_mavlink.checker:ClearanceChecker")


@vcpp.hookimpl
def vcpp_register_commands(register):
    register.lazy("upload", "vcpp_mavlink.command:UploadCommand",
                  help="upload a plan's mission (and geofence) over MAVLink and verify the read-back")
