"""The thesis's GA sequencing solvers and its baselines (ch. 7 Table 7.2-7.3, ch. 8 Table 8.2-8.5).

All search on the lazy cost matrix: the platform's cheap ``lower_bound_s`` inside the fitness
loop, exact ``travel_s`` for the legs of every tour a search keeps and for the reported objective
(see :mod:`vcpp_sequencing.ga`). With ``costs = "exact"`` they search on exact times throughout,
as the thesis did.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from vcpp.options import Annotated, Interval
from vcpp.stages.base import StageBase, StageContext, Uses
from vcpp.stages.solver import CoverProblem, Selection
from vcpp_sequencing import decoders, ga
from vcpp_sequencing.cover import cover_by_name
from vcpp_sequencing.final import final_selection
from vcpp_sequencing.instance import Instance, build_instance
from vcpp_sequencing.settings import GaOptions, LkhOptions, NodeChoice
from vcpp_sequencing.tours import tour_for_set


class _GaSolver(StageBase):
    sequencing: ClassVar[bool] = True
    uses: ClassVar[tuple[Uses, ...]] = (Uses("solvers", option="seed_cover"),)
    conformance_options: ClassVar[dict] = {"population": 60, "generations": 30, "stall_generations": 10}

    def _prepare(self, problem: CoverProblem) -> Instance:
        return build_instance(problem, self.name, self.options.costs)

    def _initial(self, problem, inst, ctx, rng) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """(keys in [0, 1), candidates, nodes): keys that decode to the ``seed_cover`` solver's
        selection in the order of its LKH-3 tour, and that tour (None without a seed cover)."""
        name = getattr(self.options, "seed_cover", None)
        if not name:
            return None
        chosen = cover_by_name(name, problem, inst, ctx)
        order, nodes = tour_for_set(inst, chosen, LkhOptions(), seed=1)
        return ga.seed_keys(order, inst.n, rng), order, nodes


class RkgaSctsp(_GaSolver):
    """Thesis Alg. 5 (SCTSP): sorted keys, viewpoints added until the requirement holds, fitness
    omega_0 * n + travel home -> sequence -> home. One node per candidate (``node_choice``)."""

    name: ClassVar[str] = "rkga-sctsp"

    @dataclass(frozen=True, kw_only=True)
    class Options(GaOptions):
        node_choice: NodeChoice = "first"
        """which node of each candidate's cluster the tour visits: its first, or a random one"""
        seed_cover: str | None = None
        """solver whose cover, in its LKH-3 tour order, seeds the first population (none: random keys only)"""

    def solve(self, problem: CoverProblem, ctx: StageContext) -> Selection:
        inst = self._prepare(problem)
        rng = ctx.child_rng()
        node_of = inst.fixed_nodes(self.options.node_choice, rng)
        seed = self._initial(problem, inst, ctx, rng)
        found = ga.sctsp(inst, self.options.config(), self.options.exact_rounds, rng, node_of,
                         None if seed is None else seed[0])
        return final_selection(inst, found.candidates, found.nodes, info=found.info)


class Tsp(RkgaSctsp):
    """Thesis ch. 8 baseline "TSP": SCTSP ignoring redundancy, a random valid node per viewpoint."""

    name: ClassVar[str] = "tsp"

    @dataclass(frozen=True, kw_only=True)
    class Options(RkgaSctsp.Options):
        node_choice: NodeChoice = "random"


class RkgaScgtsp(_GaSolver):
    """Thesis Alg. 6 (SC-GTSP): keys in [1, l + 1), integer part picks the cluster member,
    fractional part orders; the best ``swap_fraction`` of each batch get Snyder & Daskin's swap
    improvement, written back into their keys."""

    name: ClassVar[str] = "rkga-scgtsp"

    @dataclass(frozen=True, kw_only=True)
    class Options(GaOptions):
        swap_fraction: Annotated[float, Interval(ge=0, le=1)] = 0.05
        """share of each batch, the best, improved by Snyder & Daskin's swap and written back (0: none)"""
        seed_cover: str | None = None
        """solver whose cover, in its LKH-3 tour order, seeds the first population (none: random keys only)"""

    def solve(self, problem: CoverProblem, ctx: StageContext) -> Selection:
        inst = self._prepare(problem)
        rng = ctx.child_rng()
        seed = self._initial(problem, inst, ctx, rng)
        initial = None
        if seed is not None:  # integer parts: the tour's nodes for the seed, random elsewhere
            keys, order, nodes = seed
            l_max = inst.members.shape[1]
            member = np.floor(rng.random(inst.n) * np.maximum(inst.sizes, 1)).astype(int)
            member[order] = [int(np.flatnonzero(inst.cluster(c) == n)[0]) for c, n in zip(order, nodes)]
            initial = decoders.keys_with_members(keys, member, np.maximum(inst.sizes, 1), l_max)
        found = ga.scgtsp(inst, self.options.config(), self.options.exact_rounds, rng,
                          self.options.swap_fraction, initial)
        return final_selection(inst, found.candidates, found.nodes, info=found.info)


class RkgaTsp(_GaSolver):
    """The thesis's GA for the TSP on a fixed cover (by default the ``greedy`` solver's)."""

    name: ClassVar[str] = "rkga-tsp"
    uses: ClassVar[tuple[Uses, ...]] = (Uses("solvers", option="cover"),)

    @dataclass(frozen=True, kw_only=True)
    class Options(GaOptions):
        cover: str = "greedy"
        """solver that picks the viewpoints the GA then orders"""
        node_choice: NodeChoice = "first"
        """which node of each candidate's cluster the tour visits: its first, or a random one"""

    def solve(self, problem: CoverProblem, ctx: StageContext) -> Selection:
        inst = self._prepare(problem)
        rng = ctx.child_rng()
        chosen = self._cover(problem, inst, ctx, rng)
        nodes = inst.fixed_nodes(self.options.node_choice, rng)[chosen]
        found = ga.tsp(inst, self.options.config(), self.options.exact_rounds, rng, chosen, nodes)
        return final_selection(inst, found.candidates, found.nodes, info=found.info)

    def _cover(self, problem, inst, ctx, rng) -> np.ndarray:
        return cover_by_name(self.options.cover, problem, inst, ctx)


class GreedyScpGaTsp(RkgaTsp):
    """Thesis ch. 7 baseline Greedy-SCP-GA-TSP: greedy cover, then the GA-TSP."""

    name: ClassVar[str] = "greedy-scp+ga-tsp"


class GaScpGaTsp(RkgaTsp):
    """Thesis ch. 7 baseline GA-SCP-GA-TSP: the ch. 4 GA for the fewest viewpoints (seeded near
    the ``seed_cover`` solution, as ch. 4 does with greedy), then the GA-TSP."""

    name: ClassVar[str] = "ga-scp+ga-tsp"
    uses: ClassVar[tuple[Uses, ...]] = (Uses("solvers", option="seed_cover"),)

    @dataclass(frozen=True, kw_only=True)
    class Options(GaOptions):
        seed_cover: str | None = "greedy"
        """solver whose cover seeds the cover GA's first population (none: random keys only)"""
        node_choice: NodeChoice = "first"
        """which node of each candidate's cluster the tour visits: its first, or a random one"""

    def _cover(self, problem, inst, ctx, rng) -> np.ndarray:
        seed = self._initial(problem, inst, ctx, rng)
        return ga.scp(inst, self.options.config(), rng, None if seed is None else seed[0])


class GreedyScpGtsp(_GaSolver):
    """Thesis ch. 8 baseline "GTSP": greedy cover, then the Snyder & Daskin GA for the GTSP over
    the chosen clusters (with the swap improvement)."""

    name: ClassVar[str] = "greedy-scp+gtsp"
    uses: ClassVar[tuple[Uses, ...]] = (Uses("solvers", option="cover"),)

    @dataclass(frozen=True, kw_only=True)
    class Options(GaOptions):
        cover: str = "greedy"
        """solver that picks the viewpoints whose clusters the GA then orders"""
        swap_fraction: Annotated[float, Interval(ge=0, le=1)] = 0.05
        """share of each batch, the best, improved by Snyder & Daskin's swap and written back (0: none)"""

    def solve(self, problem: CoverProblem, ctx: StageContext) -> Selection:
        inst = self._prepare(problem)
        rng = ctx.child_rng()
        chosen = cover_by_name(self.options.cover, problem, inst, ctx)
        found = ga.gtsp(inst, self.options.config(), self.options.exact_rounds, rng, chosen,
                        self.options.swap_fraction)
        return final_selection(inst, found.candidates, found.nodes, info=found.info)
