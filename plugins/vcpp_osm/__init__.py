"""vcpp_osm: OpenStreetMap footprints (XML, PBF, Overpass JSON, GeoJSON) as extruded 3D buildings."""

import vcpp


@vcpp.hookimpl
def vcpp_register_targets(register):
    register.lazy("osm", "vcpp_osm.target:OsmTarget")


@vcpp.hookimpl
def vcpp_register_commands(register):
    register.lazy("osm-list", "vcpp_osm.command:OsmListCommand",
                  help='list the buildings of an OSM / Overpass / GeoJSON file (ids, names, heights)')
