"""Our sequencing solvers: a cover then an LKH-3 tour (``lkh``), plus set local search."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from vcpp import progress
from vcpp.options import Annotated, Ge, Gt, Interval, MinLen
from vcpp.stages.base import StageBase, StageContext, Uses
from vcpp.stages.solver import CoverProblem, Selection
from vcpp_sequencing import ils
from vcpp_sequencing.cover import cover_by_name
from vcpp_sequencing.final import final_selection
from vcpp_sequencing.instance import Instance, build_instance
from vcpp_sequencing.local_search import Tour, improve_set
from vcpp_sequencing.settings import LkhOptions
from vcpp_sequencing.tours import tour_for_set


ILS_SLACK = 0.05
"""A perturbed, repaired and locally improved set is re-toured with LKH only if its cheap
(insertion-built) tour is within this share of the current one."""


class LkhSolver(StageBase):
    """A cover (by the ``cover`` solver, resolved when the mission loads), then the LKH-3 tour
    through it with home as the depot; with clusters (arm configurations) a GTSP by the Noon-Bean transformation,
    node choice re-optimised exactly for the final order. Searches on lower bounds, then makes the
    tour's legs exact (``travel_s``) and re-solves while they were dearer than assumed."""

    name: ClassVar[str] = "lkh"
    sequencing: ClassVar[bool] = True
    uses: ClassVar[tuple[Uses, ...]] = (Uses("solvers", option="cover"),)

    @dataclass(frozen=True, kw_only=True)
    class Options(LkhOptions):
        cover: str = "greedy"
        """solver that picks the viewpoints the LKH-3 tour then visits"""

    def solve(self, problem: CoverProblem, ctx: StageContext) -> Selection:
        inst = build_instance(problem, self.name, self.options.costs)
        seed = int(ctx.child_rng().integers(1, 2**31 - 1))
        chosen = cover_by_name(self.options.cover, problem, inst, ctx)
        best = _lazy(inst, self.options.exact_rounds, lambda: tour_for_set(inst, chosen, self.options, seed))
        return final_selection(inst, *best[1:3], seed=seed, info={"cover": self.options.cover, "rounds": best[3]})


class CoverLkhLs(StageBase):
    """Ours: for each cover in ``covers`` (solvers resolved when the mission loads) the LKH-3
    tour, then drop / swap / merge moves on the viewpoint set (judged on omega_0 * k + tour time), the tour re-solved after each pass; from
    the best, ``restarts`` rounds of iterated local search (drop a ``perturb_share`` of the views,
    repair with a travel-aware greedy, re-tour, improve; keep what is better). Lower bounds
    during the search, exact legs (``travel_s``) for the kept tour. ``time_limit_s`` bounds the
    search (wall clock): restarts, descent passes and exact-leg rounds stop when it is spent
    (``info["stopped_on_time"]``); the covers, their first tours and the final LKH-3 tour always
    run. Without it a 150-viewpoint set spent minutes in restarts repeated for up to
    ``exact_rounds`` rounds."""

    name: ClassVar[str] = "cover-lkh-ls"
    sequencing: ClassVar[bool] = True
    uses: ClassVar[tuple[Uses, ...]] = (Uses("solvers", option="covers"),)

    @dataclass(frozen=True, kw_only=True)
    class Options(LkhOptions):
        covers: Annotated[tuple[str, ...], MinLen(1)] = ("greedy", "lp-round")
        """cover solvers whose covers start the search (each must be installed: checked when the mission loads)"""
        merge: bool = True
        """also try merge moves: two viewpoints close in the tour replaced by one"""
        max_passes: Annotated[int, Ge(1)] = 10
        """drop / swap / merge passes per cover, at most, each followed by a new LKH-3 tour"""
        restarts: Annotated[int, Ge(0)] = 30
        """rounds of iterated local search from the best set (0: none)"""
        perturb_share: Annotated[float, Interval(gt=0, le=1)] = 0.3
        """share of the viewpoints an iterated-local-search round drops before repairing"""
        time_limit_s: Annotated[float, Gt(0)] | None = 30.0
        """wall seconds for the search (restarts, descent passes, exact-leg rounds; none: no
        limit); the covers, their first tours and the final LKH-3 tour always run"""

    def solve(self, problem: CoverProblem, ctx: StageContext) -> Selection:
        inst = build_instance(problem, self.name, self.options.costs)
        rng = ctx.child_rng()
        seed = int(rng.integers(1, 2**31 - 1))
        limit = self.options.time_limit_s
        deadline = time.perf_counter() + (limit if limit is not None else np.inf)
        starts = {n: cover_by_name(n, problem, inst, ctx) for n in self.options.covers}
        stats = {"passes": 0, "restarts_run": 0, "accepted_restarts": 0, "deadline": deadline}
        best = _lazy(inst, self.options.exact_rounds, lambda: self._search(inst, starts, seed, rng, stats),
                     deadline)
        stats["stopped_on_time"] = time.perf_counter() > stats.pop("deadline")
        return final_selection(inst, *best[1:3], seed=seed, info={
            "covers": {name: len(c) for name, c in starts.items()}, "rounds": best[3], **stats})

    def _search(self, inst: Instance, starts: dict[str, np.ndarray], seed: int, rng, stats: dict):
        opts = self.options
        tours = [self._descend(inst, Tour(inst, *tour_for_set(inst, s, opts, seed)), seed, stats)
                 for s in starts.values()]
        current = min(tours, key=Tour.cost)
        for _ in progress.current().iterate(range(opts.restarts), f"{self.name}: ILS restarts", unit="restart"):
            if time.perf_counter() > stats["deadline"]:
                break
            stats["restarts_run"] += 1
            trial = ils.copy(inst, current)
            ils.perturb(trial, rng, opts.perturb_share)
            ils.repair(trial)
            improve_set(trial, merge=opts.merge, deadline=stats["deadline"])
            if trial.cost() >= current.cost() * (1.0 + ILS_SLACK):
                continue  # not promising even before re-touring: skip the LKH work
            trial = self._descend(inst, Tour(inst, *tour_for_set(inst, np.array(trial.candidates), opts, seed,
                                                                 quick=True)), seed, stats)
            if trial.cost() < current.cost() - 1e-9:
                current = trial
                stats["accepted_restarts"] += 1
        if inst.clustered:  # the full GTSP once more for the set kept
            final = Tour(inst, *tour_for_set(inst, np.array(current.candidates), opts, seed))
            if final.cost() < current.cost():
                current = final
        return np.array(current.candidates, int), np.array(current.nodes, int)

    def _descend(self, inst: Instance, tour: Tour, seed: int, stats: dict) -> Tour:
        for _ in range(self.options.max_passes):
            if improve_set(tour, merge=self.options.merge, deadline=stats["deadline"]) == 0:
                break
            stats["passes"] += 1
            new = Tour(inst, *tour_for_set(inst, np.array(tour.candidates), self.options, seed, quick=True))
            if new.cost() < tour.cost():
                tour = new
        return tour


def _lazy(inst: Instance, rounds: int, search, deadline: float = np.inf,
          ) -> tuple[float, np.ndarray, np.ndarray, int]:
    """Run ``search`` on the lazy matrix, make its tour exact; repeat while legs were dearer
    (and, after the first round, while ``deadline`` (perf_counter) has not passed)."""
    best = (np.inf, None, None, 0)
    for r in range(rounds):
        if r > 0 and time.perf_counter() > deadline:
            break
        cands, nodes = search()
        searched = inst.costs.tour_s(nodes)
        exact = inst.costs.tour_exact_s(nodes)
        cost = inst.inspection_s * len(nodes) + exact
        if cost < best[0]:
            best = (cost, cands, nodes, r + 1)
        if exact <= searched + 1e-9:
            break
    return best
