"""Option tables shared by the sequencing solvers (GA parameters, LKH parameters, costs)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from vcpp.options import Annotated, Ge, Options

from vcpp_algorithms.rkga import GaParameters, StallGenerations


@dataclass(frozen=True, kw_only=True)
class CostOptions(Options):
    """costs: "lazy" searches on lower bounds, asking exact legs only for kept tours; "exact"
    asks the platform for every pair first (the thesis's full cost graph). exact_rounds: how often
    a search is repeated on the refined matrix until its best tour uses exact legs only."""

    costs: Literal["lazy", "exact"] = "lazy"
    """travel costs: lower bounds with exact legs only for kept tours ("lazy"), or every pair's exact leg first ("exact")"""
    exact_rounds: Annotated[int, Ge(1)] = 8  # measured: tools/results/arm/exact_rounds_{3,8}.json (BENCHMARKS.md, arm)
    """lazy costs: searches repeated on the refined matrix, at most, until the best tour uses exact legs only"""


@dataclass(frozen=True, kw_only=True)
class GaOptions(GaParameters, CostOptions):
    """BRKGA parameters (declared in ``GaParameters``) and the cost options; the thesis's
    defaults except an early stop after ``stall_generations`` without improvement (ch. 7.4.4:
    the GA converges before 100 generations)."""

    stall_generations: StallGenerations = 40


@dataclass(frozen=True, kw_only=True)
class LkhOptions(CostOptions):
    """LKH-3 through elkai: ``runs`` independent runs, ``max_trials`` trials each (None: LKH's
    default, the number of nodes; capping it keeps 1,000-node tours at a few seconds)."""

    runs: Annotated[int, Ge(1)] = 1
    """independent LKH-3 runs per tour; the best is kept"""
    max_trials: Annotated[int, Ge(1)] | None = 100
    """LKH-3 trials per run (none: LKH's default, the number of nodes)"""


NodeChoice = Literal["first", "random"]
