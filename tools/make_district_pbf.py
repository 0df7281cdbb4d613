"""Write a large synthetic OSM PBF: the Helsinki extract tiled ``copies`` times on a grid, with new ids.

    python tools/make_district_pbf.py --copies 28 -o tools/_work/helsinki_x28.osm.pbf

Each copy is shifted by a whole number of extract widths, so the copies do not overlap and every
building, part and multipolygon of the original appears ``copies`` times (about 17.6k buildings
for 28 copies). The file is work data: it stays out of the repository."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import osmium

ROOT = Path(__file__).resolve().parents[1]
HELSINKI = ROOT.parent / "shared" / "data" / "osm" / "helsinki" / "Helsinki.osm.pbf"
ID_STEP = 10**10  # larger than any id in the extract


def extract_bounds(path: Path) -> tuple[float, float, float, float]:
    lons, lats = [], []
    for n in osmium.FileProcessor(str(path), osmium.osm.NODE):
        if n.location.valid():
            lons.append(n.location.lon)
            lats.append(n.location.lat)
    return min(lons), min(lats), max(lons), max(lats)


def write_tiled(src: Path, out: Path, copies: int) -> None:
    w, s, e, n = extract_bounds(src)
    side = math.ceil(math.sqrt(copies))
    out.parent.mkdir(parents=True, exist_ok=True)
    out.unlink(missing_ok=True)
    with osmium.SimpleWriter(str(out)) as writer:
        for kind in (osmium.osm.NODE, osmium.osm.WAY, osmium.osm.RELATION):  # sorted like a real extract
            for k in range(copies):
                dlon, dlat, off = (k % side) * (e - w) * 1.05, (k // side) * (n - s) * 1.05, k * ID_STEP
                for o in osmium.FileProcessor(str(src), kind):
                    writer.add(_shifted(o, off, dlon, dlat))


def _shifted(o, off: int, dlon: float, dlat: float):
    if o.is_node():
        loc = o.location
        where = osmium.osm.Location(loc.lon + dlon, loc.lat + dlat) if loc.valid() else loc
        return o.replace(id=o.id + off, location=where)
    if o.is_way():
        return o.replace(id=o.id + off, nodes=[n.ref + off for n in o.nodes])
    return o.replace(id=o.id + off, members=[(m.type, m.ref + off, m.role) for m in o.members])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--copies", type=int, default=28)
    ap.add_argument("--src", type=Path, default=HELSINKI)
    ap.add_argument("-o", "--out", type=Path, default=ROOT / "tools" / "_work" / "helsinki_x28.osm.pbf")
    args = ap.parse_args()
    write_tiled(args.src, args.out, args.copies)
    print(f"{args.out}: {args.out.stat().st_size / 1e6:.1f} MB, {args.copies} copies of {args.src.name}")


if __name__ == "__main__":
    main()
