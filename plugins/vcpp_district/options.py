"""The mission's [district] table: where the sub-problems run and how far each one looks around."""

from __future__ import annotations

from dataclasses import dataclass

from vcpp.options import Annotated, Check, Ge, Gt, Options


@dataclass(frozen=True, kw_only=True)
class DistrictOptions(Options):
    """A mission with a [district] table is planned as a district by `vcpp plan` (and `vcpp
    district`, whose --scheduler / --workers override these)."""

    scheduler: Annotated[str, Check(str.strip, "an address or \"serial\" (leave it out for an embedded LocalCluster)")] | None = None
    """Dask scheduler address (tcp://HOST:PORT), or "serial" to run in this process; unset: the Dask config's scheduler-address, else an embedded LocalCluster"""
    workers: Annotated[int, Ge(1)] = 2
    """single-threaded worker processes of the embedded LocalCluster"""
    reach_m: Annotated[float, Gt(0)] | None = None
    """neighbours kept as occluders around each building; unset: the camera's depth_max_m + the platform's clearance_m, the least that keeps each sub-problem's visibility the district's"""
