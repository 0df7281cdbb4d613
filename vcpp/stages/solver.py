"""Solvers: choose viewpoints meeting the requirement (and, for sequencing solvers, their order)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal, Mapping, Protocol

import numpy as np
import scipy.sparse as sp

from vcpp.model.requirement import Requirement
from vcpp.model.viewpoints import Viewpoints
from vcpp.options import Options
from vcpp.stages.base import StageContext
from vcpp.stages.travel import TravelModel

Status = Literal["optimal", "feasible", "timeout", "infeasible", "heuristic"]


@dataclass(frozen=True, kw_only=True, eq=False)
class CoverProblem:
    """visibility : (candidates, patches) bool CSR. ``travel`` is the platform's travel model when
    the platform provides one (sequencing solvers need it; pure cover solvers may ignore it)."""

    visibility: sp.csr_matrix
    requirement: Requirement
    candidates: Viewpoints
    travel: TravelModel | None = None


@dataclass(frozen=True, kw_only=True, eq=False)
class Selection:
    """The solver's answer.

    chosen : (k,) int candidate indices; in visiting order when ``ordered``
    nodes  : (k,) int travel-model nodes chosen for them (one per chosen cluster), or None
    objective / lower_bound : in the solver's own units (viewpoints, or seconds), when known
    """

    chosen: np.ndarray
    status: Status
    ordered: bool = False
    nodes: np.ndarray | None = None
    objective: float | None = None
    lower_bound: float | None = None
    info: Mapping[str, Any] = field(default_factory=dict)

    @property
    def gap(self) -> float | None:
        """Relative gap (objective - lower bound) / objective, None without a bound."""
        if self.objective is None or self.lower_bound is None or self.objective == 0:
            return None
        return max(0.0, (self.objective - self.lower_bound) / self.objective)


class Solver(Protocol):
    """``sequencing`` True means the solver orders the visit itself (it needs ``travel``)."""

    name: ClassVar[str]
    Options: ClassVar[type[Options]]
    sequencing: ClassVar[bool]

    def solve(self, problem: CoverProblem, ctx: StageContext) -> Selection:
        """The chosen candidates meeting ``problem.requirement`` (ordered if ``sequencing``)."""
        ...
