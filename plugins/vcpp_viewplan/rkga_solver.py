"""`rkga` solver: random-key GA for the partial multi-cover, started near greedy (thesis ch. 4.2.2)."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from vcpp.options import Annotated, Ge, Interval
from vcpp.stages.base import StageBase, StageContext, Uses
from vcpp.stages.solver import CoverProblem, Selection

from vcpp_algorithms.rkga import GaParameters, RkgaConfig, StallGenerations, TimeLimit, keys_for_order, minimise
from vcpp_algorithms.multicover import CoverTarget, as_csr, prune
from vcpp_viewplan.decoder import decode_order, prefix_lengths, sorted_prefix
from vcpp_viewplan.warm import GREEDY_USE, greedy_start


class RkgaSolver(StageBase):
    """Chromosome = one key per candidate; decoding adds candidates in ascending key order until
    the requirement holds; the cost is that prefix's length (its fractional part ranks ties by how
    close the one-shorter prefix came). ``initial_fraction`` of the first population are copies
    of the greedy cover's chromosome with about ``initial_swaps`` genes moved in and out (the
    greedy chromosome itself is kept, so the result is never worse than greedy); ``polish``
    best decodes per generation drop redundant viewpoints and write the shorter cover back."""

    name: ClassVar[str] = "rkga"
    uses: ClassVar[tuple[Uses, ...]] = (GREEDY_USE,)  # the warm start
    sequencing: ClassVar[bool] = False
    conformance_options: ClassVar[dict] = {"population": 40, "generations": 5}

    @dataclass(frozen=True, kw_only=True)
    class Options(GaParameters):
        stall_generations: StallGenerations = 40
        time_limit_s: TimeLimit = 300.0
        initial_fraction: Annotated[float, Interval(gt=0, le=1)] = 0.5
        """share of the first population that are copies of the greedy cover's chromosome with a few genes moved"""
        initial_swaps: Annotated[float, Ge(0)] = 2.0
        """mean number of genes moved into and out of the cover in each such copy (Poisson)"""
        cap_slack: Annotated[float, Ge(1)] = 1.3
        """decoding stops at this multiple of the best cover length so far (longer prefixes cannot reach the elite)"""
        polish: Annotated[int, Ge(0)] = 32
        """best chromosomes per generation whose covers drop redundant viewpoints, written back (Lamarckian)"""
        prune: bool = True
        """drop viewpoints the final cover does not need"""

        def config(self) -> RkgaConfig:
            return super().config(initial_fraction=0.0, initial_sigma=0.0)  # seeded by ``near`` instead

    def solve(self, problem: CoverProblem, ctx: StageContext) -> Selection:
        start = time.perf_counter()
        vis = as_csr(problem.visibility)
        target = CoverTarget.of(vis, problem.requirement)
        if target.needed == 0:
            return Selection(chosen=np.zeros(0, int), status="optimal", objective=0.0, lower_bound=0.0)
        rng = ctx.child_rng()
        seed_cover, seed_from = greedy_start(problem, ctx, target)
        seed = keys_for_order(seed_cover, vis.shape[0], rng)
        initial = near(seed, len(seed_cover), self.options, rng)
        fitness = _Fitness(vis, target, len(seed_cover), self.options.cap_slack, self.options.polish)
        result = minimise(fitness, vis.shape[0], self.options.config(), rng, initial=initial, label=self.name)
        chosen = decode_order(result.keys, vis, target.gamma, target.needed)
        if len(chosen) == 0 or len(chosen) > len(seed_cover):  # cannot happen: the seed is kept
            chosen = seed_cover
        if self.options.prune:
            chosen = prune(vis, chosen, target)
        return Selection(
            chosen=chosen, status="infeasible" if target.capped else "heuristic",
            objective=float(len(chosen)),
            info={
                "warm_start": seed_from, "warm_start_n": int(len(seed_cover)),
                "generations": result.generations, "evaluations": result.evaluations,
                "stopped": result.stopped, "best_per_generation": [math.floor(c) for c in result.history],
                "requirement_capped": target.capped, "time_s": time.perf_counter() - start,
            },
        )


def near(seed: np.ndarray, k: int, options, rng: np.random.Generator) -> np.ndarray:
    """The first population's share near greedy: the greedy chromosome itself, then copies in
    which a few other genes move into the first ``k`` places (keys among the greedy ones) and
    a few greedy genes move out. (Gaussian noise on every key, the engine's generic option,
    reorders hundreds of genes at once here, so no copy decodes anywhere near greedy.)"""
    n = len(seed)
    m = max(1, int(round(options.initial_fraction * options.population)))
    pop = np.repeat(seed[None, :], m, axis=0)
    head = np.argsort(seed)[:k]
    tail = np.setdiff1d(np.arange(n), head)
    for row in pop[1:]:
        moved_in = rng.choice(tail, size=min(len(tail), 1 + rng.poisson(options.initial_swaps)), replace=False)
        row[moved_in] = rng.uniform(0.0, 0.5, len(moved_in))
        moved_out = rng.choice(head, size=min(k, rng.poisson(options.initial_swaps)), replace=False)
        row[moved_out] = rng.uniform(0.5, 1.0, len(moved_out))
    return pop


class _Fitness:
    """Batch cost of chromosomes; prefixes longer than ``slack`` x the best length so far are
    cut (they are too long to reach the elite) and ranked by their coverage deficit.

    Lamarckian polish: the ``polish`` best decoded chromosomes of each batch drop the viewpoints
    their cover does not need (redundancy removal, as greedy does) and the dropped genes' keys
    move to the back, so the chromosome itself now decodes to the shorter cover.
    """

    def __init__(self, vis, target: CoverTarget, seed_length: int, slack: float, polish: int):
        self.vis, self.target, self.slack, self.polish = vis, target, slack, polish
        self.best = seed_length

    def __call__(self, pop: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        t = self.target
        cap = max(self.best + 1, int(math.ceil(self.slack * self.best)) + 1)
        lengths, covered, before = prefix_lengths(pop, self.vis, t.gamma, t.needed, cap)
        ok = lengths > 0
        cost = np.empty(len(pop))
        # tie-break in [0, 1): how much the prefix one shorter lacked
        cost[ok] = lengths[ok] + 0.999 * (t.needed - before[ok]) / t.needed
        cost[~ok] = cap + 1 + (t.needed - covered[~ok]) / t.needed
        # polished keys are written into the batch itself, which is returned to the engine
        for i in np.argsort(cost)[: self.polish]:
            if ok[i]:
                cost[i] = self._polish(pop[i], int(lengths[i]))
        if ok.any():
            self.best = min(self.best, int(np.floor(cost[ok].min())))
        return cost, pop

    def _polish(self, keys: np.ndarray, length: int) -> float:
        order = sorted_prefix(keys[None, :], length)[0]
        kept = prune(self.vis, order, self.target)
        dropped = np.setdiff1d(order, kept)
        if len(dropped):
            keys[dropped] = 1.0 - 1e-9 * (1.0 + np.arange(len(dropped)))  # to the back, in order
        short = self.target.needed - self.target.covered(self.vis, kept[:-1])
        return len(kept) + 0.999 * max(short, 0) / self.target.needed
