"""`lp-round` solver: LP relaxation, randomised LP-guided rounding, then drop / swap / re-cover search."""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import scipy.sparse as sp

from vcpp.options import Annotated, Gt, Options
from vcpp.stages.base import StageBase, StageContext, Uses
from vcpp.stages.solver import CoverProblem, Selection

from vcpp_algorithms.multicover import CoverState, CoverTarget, as_csr, greedy
from vcpp_viewplan import row_generation
from vcpp_viewplan.cover_moves import CoverMoves
from vcpp_viewplan.cover_reduce import Reduced, reduce_cover
from vcpp_viewplan.highs_cover import cover_model, lp_relaxation, run_mip
from vcpp_viewplan.warm import GREEDY_USE, greedy_start


@dataclass
class RoundedCover:
    """The best cover found (original candidate indices), the LP bound (ceil of the relaxation,
    0 if it did not finish), the patches whose LP duals are positive (columns of the reduced
    model, None without an LP) and the reduced model it worked on (``cover_reduce``)."""

    chosen: np.ndarray
    lp_bound: float
    lp_value: float | None
    rounds: int
    from_greedy: bool
    binding: np.ndarray | None = None
    reduced: Reduced | None = None


SUPPORT_MIN = 0.05
"""LP value above which a candidate joins the restricted MIP (with the start cover's views)."""
RESTRICTED_SHARE = 0.7
"""Share of the time left after the LP that the restricted MIP may use."""


def lp_round(vis: sp.csr_matrix, target: CoverTarget, start: np.ndarray, time_limit_s: float,
             rng: np.random.Generator, *, lp_time_share: float = 0.8) -> RoundedCover:
    """Improve the cover ``start`` (e.g. greedy's) within ``time_limit_s``: drop dominated
    candidates and patches (``cover_reduce``), then search the reduced model (``search``); the
    answer is never larger than ``start``."""
    t0 = time.perf_counter()
    red = reduce_cover(vis, target)
    left = time_limit_s - (time.perf_counter() - t0)
    out = search(red.vis, red.target, greedy(red.vis, red.target), max(left, 0.1), rng, lp_time_share=lp_time_share)
    out.reduced = red
    chosen = red.cols[out.chosen]
    if len(chosen) < len(start) and target.met(vis, chosen):
        out.chosen = chosen
    else:
        out.chosen, out.from_greedy = np.asarray(start, int), True
    return out


def search(vis: sp.csr_matrix, target: CoverTarget, start: np.ndarray, time_limit_s: float,
           rng: np.random.Generator, *, lp_time_share: float = 0.8) -> RoundedCover:
    """Improve the cover ``start`` within ``time_limit_s``: solve the LP relaxation
    (x in [0, 1]); solve the MIP restricted to the candidates the LP uses (value above
    SUPPORT_MIN) and the start's (a few hundred columns instead of thousands: HiGHS closes it in
    about a second where the full MIP takes tens, measured on Table 3.3's cells); then repeatedly
    round (take the views the LP sets near 1, complete greedily by remaining demand weighted with
    the LP value plus noise) and improve every cover by local search (drop, 2-for-1 swap,
    re-cover); stop early when a cover reaches the LP bound (it is then optimal)."""
    clock = time.perf_counter
    t0 = clock()
    deadline = t0 + time_limit_s
    lp_value, x, binding = relaxation(vis, target, lp_time_share * time_limit_s)
    bound = float(np.ceil(lp_value - 1e-6)) if lp_value is not None else 0.0
    weight = np.zeros(vis.shape[0]) if x is None else x[:vis.shape[0]]
    best = CoverMoves(vis, target, start, weight)
    best.improve(rng, deadline, clock, floor=int(bound))
    from_greedy, rounds = True, 0
    if x is not None and len(best.chosen) > bound and clock() < deadline:
        sub = restricted_cover(vis, target, weight, best.chosen, RESTRICTED_SHARE * (deadline - clock()))
        if sub is not None and len(sub) < len(best.chosen):
            best, from_greedy = CoverMoves(vis, target, sub, weight), False
            best.improve(rng, deadline, clock, floor=int(bound))
    while len(best.chosen) > bound and clock() < deadline:
        noise = 0.3 * rng.random() if rounds else 0.0
        trial = CoverMoves(vis, target, _round(vis, target, weight, noise, rng), weight)
        trial.improve(rng, deadline, clock, floor=int(bound))
        rounds += 1
        if len(trial.chosen) < len(best.chosen) and trial.feasible():
            best, from_greedy = trial, False
        if x is None and rounds >= 3:  # without LP values further rounds only redo greedy
            break
    return RoundedCover(chosen=np.array(best.chosen, int), lp_bound=bound, lp_value=lp_value,
                        rounds=rounds, from_greedy=from_greedy, binding=binding)


DUAL_MIN = 1e-7
"""Row dual above which a patch counts as binding in the LP (starts the ILP's row subset)."""


def relaxation(vis, target, time_limit_s: float) -> tuple[float | None, np.ndarray | None, np.ndarray | None]:
    """(LP optimum, candidate values, binding patches) of the relaxation, by row generation for
    dense full covers. When time ends first: (the last row subset's optimum, a valid bound, and
    None, None)."""
    if not row_generation.worth(vis, target):
        value, x, dual = lp_relaxation(cover_model(vis, target), time_limit_s)
        if x is None:
            return value, None, None
        rows = np.flatnonzero(target.seeable)
        return value, x[:vis.shape[0]], rows[dual[:len(rows)] > DUAL_MIN]
    best = {"value": None, "binding": None}

    def solve(sub, seconds):
        value, x, dual = lp_relaxation(cover_model(vis, sub), seconds)
        if value is not None:
            rows = np.flatnonzero(sub.seeable)
            best.update(value=value, binding=rows[dual[:len(rows)] > DUAL_MIN])
        return x

    x, _, _, complete = row_generation.generate(vis, target, solve, time_limit_s)
    return (best["value"], x, best["binding"]) if complete else (best["value"], None, None)


def restricted_cover(vis, target, weight, incumbent, time_limit_s: float) -> np.ndarray | None:
    """Best cover the MIP finds over the LP's support and ``incumbent`` within the time (None if
    it finds none that meets the target)."""
    cols = np.union1d(np.flatnonzero(weight > SUPPORT_MIN), np.asarray(incumbent, int))
    sub = vis[cols]
    sub_target = dataclasses.replace(target, seeable=target.seeable & (np.asarray(sub.sum(axis=0)).ravel() >= target.gamma))
    if int(sub_target.seeable.sum()) < target.needed:
        return None
    out = run_mip(cover_model(sub, sub_target), len(cols), None, max(time_limit_s, 0.1))
    chosen = cols[out.chosen]
    return chosen if len(chosen) and target.met(vis, chosen) else None


def _round(vis, target, weight, noise: float, rng) -> list[int]:
    """Views with LP value >= 1 - noise-dependent threshold first, then max weighted gain."""
    score = weight + noise * rng.random(len(weight))
    state = CoverState(vis, target)
    for c in np.flatnonzero(score >= 0.99):
        if state.met:
            break
        state.add(int(c))
    factor = 0.2 + score
    while not state.met:
        gain = np.where(state.mask, -1.0, state.gain * factor)
        pick = int(np.argmax(gain))
        if state.gain[pick] <= 0 or state.mask[pick]:
            break
        state.add(pick)
    return state.chosen


class LpRoundSolver(StageBase):
    """Fast near-optimal cover: greedy, the LP relaxation (row generation on dense full covers),
    the MIP restricted to the LP's support, LP-guided randomised rounding and local search (drop redundant, 2-for-1 swap, re-cover three views with two), meeting
    multiplicity gamma on the share delta of the patches. Never worse than greedy. Status
    "optimal" when the cover reaches the LP bound (``lower_bound``), else "heuristic"."""

    name: ClassVar[str] = "lp-round"
    uses: ClassVar[tuple[Uses, ...]] = (GREEDY_USE,)  # the warm start
    sequencing: ClassVar[bool] = False
    conformance_options: ClassVar[dict] = {"time_limit_s": 2.0}

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        time_limit_s: Annotated[float, Gt(0)] = 10.0
        """wall time for the LP, the restricted MIP, rounding and local search together"""

    def solve(self, problem: CoverProblem, ctx: StageContext) -> Selection:
        start = time.perf_counter()
        vis = as_csr(problem.visibility)
        target = CoverTarget.of(vis, problem.requirement)
        if target.needed == 0:
            return Selection(chosen=np.zeros(0, int), status="optimal", objective=0.0, lower_bound=0.0)
        seed, seed_from = greedy_start(problem, ctx, target)
        out = lp_round(vis, target, seed, self.options.time_limit_s, ctx.child_rng())
        n = len(out.chosen)
        status = "infeasible" if target.capped else ("optimal" if n <= out.lp_bound else "heuristic")
        return Selection(chosen=out.chosen, status=status, objective=float(n),
                         lower_bound=min(out.lp_bound, float(n)),
                         info={"greedy_n": int(len(seed)), "warm_start": seed_from, "lp_value": out.lp_value,
                               "rounds": out.rounds, "requirement_capped": target.capped,
                               "time_s": time.perf_counter() - start})
