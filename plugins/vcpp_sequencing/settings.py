"""Option tables shared by the sequencing solvers (GA parameters, LKH parameters, costs)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from vcpp.options import Options

from vcpp_algorithms.rkga import GaParameters


@dataclass(frozen=True, kw_only=True)
class CostOptions(Options):
    """costs: "lazy" searches on lower bounds, asking exact legs only for kept tours; "exact"
    asks the platform for every pair first (the thesis's full cost graph). exact_rounds: how often
    a search is repeated on the refined matrix until its best tour uses exact legs only."""

    costs: Literal["lazy", "exact"] = "lazy"
    exact_rounds: int = 8  # measured: tools/results/arm/exact_rounds_{3,8}.json (BENCHMARKS.md, arm)

    def __post_init__(self) -> None:
        if self.exact_rounds < 1:
            raise ValueError(f"exact_rounds: must be >= 1, got {self.exact_rounds}")


@dataclass(frozen=True, kw_only=True)
class GaOptions(GaParameters, CostOptions):
    """BRKGA parameters (declared in ``GaParameters``) and the cost options; the thesis's
    defaults except an early stop after ``stall_generations`` without improvement (ch. 7.4.4:
    the GA converges before 100 generations)."""

    stall_generations: int | None = 40

    def __post_init__(self) -> None:
        CostOptions.__post_init__(self)
        GaParameters.__post_init__(self)


@dataclass(frozen=True, kw_only=True)
class LkhOptions(CostOptions):
    """LKH-3 through elkai: ``runs`` independent runs, ``max_trials`` trials each (None: LKH's
    default, the number of nodes; capping it keeps 1,000-node tours at a few seconds)."""

    runs: int = 1
    max_trials: int | None = 100

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.runs < 1:
            raise ValueError(f"runs: must be >= 1, got {self.runs}")
        if self.max_trials is not None and self.max_trials < 1:
            raise ValueError(f"max_trials: must be >= 1, got {self.max_trials}")


NodeChoice = Literal["first", "random"]
