"""Home altitude above mean sea level: the origin's height reference made explicit, geoid or refusal."""

from __future__ import annotations

import warnings

from pyproj.transformer import TransformerGroup

from vcpp.errors import StageError
from vcpp.model.scene import GeoOrigin

WGS84_3D, WGS84_EGM96 = "EPSG:4979", "EPSG:4326+5773"


def amsl_m(origin: GeoOrigin, lat_deg: float, lon_deg: float, alt_m: float) -> float:
    """``alt_m`` (in the origin's reference) as metres above mean sea level. An ellipsoid height
    is converted through PROJ's EGM96 geoid grid; without the grid (PROJ would fall back to a
    'ballpark' transformation that leaves the height unchanged, about 18 m wrong at Helsinki) this
    refuses rather than write an ellipsoid height as AMSL."""
    if origin.alt_ref == "amsl":
        return float(alt_m)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        group = TransformerGroup(WGS84_3D, WGS84_EGM96, always_xy=True)
    if not group.best_available or not group.transformers:
        raise StageError("the origin's altitude is an ellipsoid height (alt_ref = \"ellipsoid\") and PROJ has no "
                         "EGM96 geoid grid here (us_nga_egm96_15.tif) to turn it into the AMSL altitude flight files "
                         "need: give the altitude above sea level with alt_ref = \"amsl\", or install the grid "
                         "(projsync --file us_nga_egm96_15.tif)")
    return float(group.transformers[0].transform(lon_deg, lat_deg, alt_m)[2])
