"""A sequencing instance: coverage, lazy costs and clusters from a CoverProblem; the Selection."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np
import scipy.sparse as sp

from vcpp.errors import StageError
from vcpp.stages.solver import CoverProblem, Selection, Status
from vcpp.stages.travel import cluster_nodes
from vcpp_sequencing.costs import LazyCosts
from vcpp_sequencing.coverage import PackedCover


@dataclass(eq=False)
class Instance:
    """coverage : over candidates that have at least one node; costs : LazyCosts over nodes;
    members : (n, l) node table per candidate (padded with the first member); sizes : (n,) int
    (0 for a candidate no node realises)."""

    coverage: PackedCover
    costs: LazyCosts
    members: np.ndarray
    sizes: np.ndarray
    inspection_s: float

    @property
    def n(self) -> int:
        return len(self.sizes)

    @property
    def clustered(self) -> bool:
        return bool(self.sizes.max() > 1)

    def cluster(self, candidate: int) -> np.ndarray:
        return self.members[candidate, : self.sizes[candidate]]

    def fixed_nodes(self, choice: str, rng: np.random.Generator) -> np.ndarray:
        """(n,) one node per candidate: its first member, or a random member ("random")."""
        if choice == "random":
            pick = np.floor(rng.random(self.n) * np.maximum(self.sizes, 1)).astype(int)
            return self.members[np.arange(self.n), pick]
        return self.members[:, 0]


def build_instance(problem: CoverProblem, solver: str, cost_mode: str = "lazy") -> Instance:
    """Check the problem is one a sequencing solver can take, and prepare it."""
    travel = problem.travel
    if travel is None:
        raise StageError(f"solver '{solver}' orders the visit, so it needs a platform with a travel model")
    n = problem.visibility.shape[0]
    if n != len(problem.candidates):
        raise StageError(f"solver '{solver}': visibility has {n} rows for {len(problem.candidates)} candidates")
    node_candidate = np.asarray(travel.node_candidate, int)
    if len(node_candidate) and (node_candidate.min() < 0 or node_candidate.max() >= n):
        raise StageError(f"solver '{solver}': travel model names candidates outside 0..{n - 1}")
    groups = cluster_nodes(travel)
    sizes = np.zeros(n, int)
    for c, g in groups.items():
        sizes[c] = len(g)
    width = max(1, int(sizes.max()) if n else 1)
    members = np.zeros((n, width), int)
    for c, g in groups.items():
        members[c] = np.resize(g, width)
    reachable = sp.diags((sizes > 0).astype(np.int8), dtype=np.int8)
    coverage = PackedCover(sp.csr_matrix(reachable @ problem.visibility.astype(np.int8)) > 0, problem.requirement)
    return Instance(coverage=coverage, costs=LazyCosts(travel, cost_mode), members=members,
                    sizes=sizes, inspection_s=float(travel.inspection_s))


def selection(inst: Instance, candidates: np.ndarray, nodes: np.ndarray, *, status: Status = "heuristic",
              info: Mapping[str, Any] | None = None) -> Selection:
    """The ordered Selection, its objective from exact travel times (the platform's travel_s)."""
    candidates = np.asarray(candidates, int)
    nodes = np.asarray(nodes, int)
    if not inst.coverage.is_met(candidates):
        raise StageError("sequencing produced a visit that misses the coverage requirement (a bug)")
    travel_s = inst.costs.tour_exact_s(nodes)
    inspection_s = inst.inspection_s * len(nodes)
    if not inst.coverage.feasible:
        status = "infeasible"
    details = {"travel_s": travel_s, "inspection_s": inspection_s, "n_viewpoints": int(len(nodes)),
               "exact_legs_queried": int(inst.costs.exact_queries),
               "patches_needed": inst.coverage.required, "patches_coverable": int(np.count_nonzero(inst.coverage.coverable)),
               **(info or {})}
    return Selection(chosen=candidates, status=status, ordered=True, nodes=nodes,
                     objective=inspection_s + travel_s, info=details)
