"""The mission's [district] table: where the sub-problems run and how far each one looks around."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from vcpp.model.mission import Mission, StageSpec
from vcpp.options import Annotated, Check, Ge, Gt, Options, parse_options


def _names_a_sampler(table: dict) -> bool:
    return isinstance(table.get("name"), str)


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
    fallback_sampler: Annotated[dict[str, Any], Check(_names_a_sampler, 'a table with name = "SAMPLER"')] | None = None
    """a sampler table (e.g. { name = "dilation", count = 400 }) that re-samples each sub-problem whose cover misses the requirement with the mission's sampler, the better of the two covers kept; unset: the mission's sampler alone"""

    def fallback_spec(self) -> StageSpec | None:
        if self.fallback_sampler is None:
            return None
        rest = {k: v for k, v in self.fallback_sampler.items() if k != "name"}
        return StageSpec(kind="sampler", name=self.fallback_sampler["name"], options=rest,
                         where="district.fallback_sampler")


def district_options(mission: Mission) -> DistrictOptions:
    """The mission's [district] table (defaults when it has none)."""
    return parse_options(DistrictOptions, mission.raw.get("district"), "district")
