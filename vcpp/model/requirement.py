"""The coverage requirement: every patch seen gamma times, on at least a ratio delta of patches."""

from __future__ import annotations

from dataclasses import dataclass

from vcpp.options import Annotated, Ge, Interval, check_table


@dataclass(frozen=True, kw_only=True)
class Requirement:
    """How often the patches must be seen: multiplicity (gamma) views per patch on at least a
    share ratio (delta) of the patches.

    Also the mission's [requirement] table: its ranges are declared and checked by ``check_table``."""

    multiplicity: Annotated[int, Ge(1)] = 1
    """views each counted patch needs (the thesis's gamma)"""
    ratio: Annotated[float, Interval(gt=0, le=1)] = 1.0
    """share of the patches that must get them (the thesis's delta)"""

    def __post_init__(self) -> None:
        check_table(self, "requirement")

    def patches_needed(self, n_patches: int) -> int:
        """How many patches must reach the multiplicity (rounded up, with a float-safe margin)."""
        import math

        return min(n_patches, math.ceil(self.ratio * n_patches - 1e-9))

    def to_dict(self) -> dict:
        """As plan.json's ``requirement`` section."""
        return {"multiplicity": self.multiplicity, "ratio": self.ratio}
