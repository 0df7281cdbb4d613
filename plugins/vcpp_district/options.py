"""The mission's [district] table: where the sub-problems run and how far each one looks around."""

from __future__ import annotations

from dataclasses import dataclass

from vcpp.options import Options


@dataclass(frozen=True, kw_only=True)
class DistrictOptions(Options):
    """A mission with a [district] table is planned as a district by `vcpp plan` (and `vcpp
    district`, whose --scheduler / --workers override these)."""

    scheduler: str | None = None
    """Dask scheduler address (tcp://HOST:PORT), or "serial" to run in this process; unset: the Dask config's scheduler-address, else an embedded LocalCluster"""
    workers: int = 2
    """single-threaded worker processes of the embedded LocalCluster"""
    reach_m: float | None = None
    """neighbours kept as occluders around each building; unset: the camera's depth_max_m + the platform's clearance_m, the least that keeps each sub-problem's visibility the district's"""

    def __post_init__(self) -> None:
        if self.workers < 1:
            raise ValueError(f"workers: must be >= 1, got {self.workers}")
        if self.reach_m is not None and not self.reach_m > 0:
            raise ValueError(f"reach_m: must be > 0, got {self.reach_m}")
        if self.scheduler is not None and not self.scheduler.strip():
            raise ValueError("scheduler: empty; leave it out for an embedded LocalCluster")
