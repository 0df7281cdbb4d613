"""What pyosmium does with the inputs vcpp's own OSM XML reader and ring joiner handle (#12 item 5).

Usage: nice python tools/osm_library_probe.py > tools/results/osm_library_probe.txt

Side by side on the shipped OSM XML extracts: read time of vcpp_osm.read_xml and of pyosmium's
FileProcessor (medians of 5); then small JOSM-style files: a deleted building (action="delete"),
a non-integer node ref, an .osm.xz file, and a multipolygon whose ring does not close.
"""

from __future__ import annotations

import lzma
import statistics
import tempfile
import time
from pathlib import Path

import osmium

from vcpp_osm.assemble import assemble
from vcpp_osm.read_xml import read_osm_xml
from vcpp_osm.records import ImportLog

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "osm" / "osmnx"
NODES = "".join(f"<node id='{i}' version='1' lat='{48.1 + 0.001 * (i in (3, 4))}' lon='{10.0 + 0.001 * (i in (2, 3))}' />"
                for i in (1, 2, 3, 4))
EDIT = f"""<?xml version='1.0'?><osm version='0.6' generator='JOSM'>{NODES}
<way id='10' version='1'><nd ref='1' /><nd ref='2' /><nd ref='3' /><nd ref='1' /><tag k='building' v='yes' /></way>
<way id='11' version='1' action='delete'><nd ref='1' /><nd ref='3' /><nd ref='4' /><nd ref='1' /><tag k='building' v='yes' /></way>
</osm>"""
UNCLOSED = f"""<?xml version='1.0'?><osm version='0.6'>{NODES}
<way id='10' version='1'><nd ref='1' /><nd ref='2' /><nd ref='3' /></way>
<way id='11' version='1'><nd ref='3' /><nd ref='4' /></way>
<relation id='100' version='1'><member type='way' ref='10' role='outer' /><member type='way' ref='11' role='outer' />
<tag k='type' v='multipolygon' /><tag k='building' v='yes' /></relation></osm>"""


def median_s(fn, repeats: int = 5) -> float:
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        fn()
        times.append(time.perf_counter() - started)
    return statistics.median(times)


def attempt(fn) -> str:
    try:
        return repr(fn())
    except Exception as exc:  # what the library does is the finding
        return f"raises {type(exc).__name__}: {exc}"


def main() -> None:
    for path in sorted(DATA.glob("*.osm*")):
        ours = median_s(lambda: read_osm_xml(path, ImportLog()))
        theirs = median_s(lambda: sum(1 for _ in osmium.FileProcessor(str(path))))
        print(f"{path.name}: vcpp read_xml {ours:.3f} s, pyosmium FileProcessor (objects only) {theirs:.3f} s")
    with tempfile.TemporaryDirectory() as tmp:
        edit, unclosed, xz = Path(tmp) / "edit.osm", Path(tmp) / "unclosed.osm", Path(tmp) / "edit.osm.xz"
        edit.write_text(EDIT)
        unclosed.write_text(UNCLOSED)
        xz.write_bytes(lzma.compress(EDIT.encode()))
        print("action=delete, vcpp ways:", sorted(read_osm_xml(edit, ImportLog()).ways))
        print("action=delete, pyosmium ways:", [o.id for o in osmium.FileProcessor(str(edit), osmium.osm.WAY)])
        badref = Path(tmp) / "badref.osm"
        badref.write_text(EDIT.replace("<nd ref='2' />", "<nd ref='x2' />"))
        log = ImportLog()
        print("bad node ref, vcpp ways:", sorted(read_osm_xml(badref, log).ways), "warnings:", len(log.warnings))
        print("bad node ref, pyosmium:", attempt(lambda: [o.id for o in osmium.FileProcessor(str(badref))]))
        print(".osm.xz, vcpp ways:", sorted(read_osm_xml(xz, ImportLog()).ways))
        print(".osm.xz, pyosmium:", attempt(lambda: len(list(osmium.FileProcessor(str(xz))))))
        areas = [(o.orig_id(), sum(1 for _ in o.outer_rings())) for o in osmium.FileProcessor(str(unclosed)).with_areas()
                 if isinstance(o, osmium.osm.Area)]
        log = ImportLog()
        footprints = assemble(read_osm_xml(unclosed, log), log)
        print("unclosed multipolygon, vcpp footprints:", len(footprints), "log:", log.warnings, dict(log.counts))
        print("unclosed multipolygon, pyosmium areas (id, outer rings):", areas, "(no reason given)")


if __name__ == "__main__":
    main()
