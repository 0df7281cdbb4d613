"""Join way segments end to end into closed rings (multipolygon relations split rings over ways).

Kept by hand beside pyosmium's area assembly, which lacks what the import guarantees: it works
only inside libosmium's own reading of .osm/.pbf files (the Overpass JSON and GeoJSON imports
share this code), and pyosmium's AreaManager takes no problem reporter, so a multipolygon it
cannot close comes back as an area with no rings and no reason, where ``assemble`` skips it
naming the relation and why (``tools/osm_library_probe.py``, ``tools/results/osm_library_probe.txt``).
"""

from __future__ import annotations

from typing import Hashable, Sequence


def join_rings(segments: Sequence[Sequence[Hashable]]) -> tuple[list[list[Hashable]], int]:
    """Closed rings (first key == last key) from segments of node keys, and the number of
    segments left that could not be closed into a ring."""
    open_segs = [list(s) for s in segments if len(s) >= 2]
    rings: list[list[Hashable]] = []
    unclosed = 0
    while open_segs:
        ring = open_segs.pop(0)
        while ring[0] != ring[-1]:
            nxt = _take_neighbour(open_segs, ring[-1])
            if nxt is None:
                unclosed += 1
                break
            ring.extend(nxt[1:])
        else:
            rings.append(ring)
    return rings, unclosed


def _take_neighbour(segs: list[list[Hashable]], end: Hashable) -> list[Hashable] | None:
    for i, seg in enumerate(segs):
        if seg[0] == end:
            return segs.pop(i)
        if seg[-1] == end:
            return segs.pop(i)[::-1]
    return None
