"""The `lp-round` heuristic: meets gamma and delta, never worse than greedy, optimal only when proved."""

import numpy as np
import pytest

from vcpp.model.plan import Coverage
from vcpp.model.requirement import Requirement

from vcpp_algorithms.multicover import CoverTarget, as_csr
from vcpp_viewplan.cover_moves import CoverMoves
from vcpp_viewplan.lp_round import LpRoundSolver


@pytest.mark.parametrize("gamma,ratio", [(1, 1.0), (2, 1.0), (3, 0.9), (2, 0.75)])
def test_meets_gamma_and_delta_and_never_loses_to_greedy(kit, plugins, gamma, ratio):
    rng = np.random.default_rng(gamma * 100 + int(100 * ratio))
    for trial in range(3):
        vis = kit.banded(300, 250, rng, lo=8, hi=40)
        req = Requirement(multiplicity=gamma, ratio=ratio)
        prob = kit.problem(vis, req)
        sel = LpRoundSolver(LpRoundSolver.Options(time_limit_s=2.0)).solve(prob, kit.ctx(trial))
        greedy = plugins.solvers.get("greedy")().solve(prob, kit.ctx(trial))
        cov = Coverage.of(vis, sel.chosen, req)
        assert cov.met, (trial, cov.covered_ratio)
        seen = np.asarray(vis[sel.chosen].sum(axis=0)).ravel()
        assert (seen >= gamma).sum() >= req.patches_needed(vis.shape[1])
        assert len(set(sel.chosen.tolist())) == len(sel.chosen)
        assert len(sel.chosen) <= len(greedy.chosen)
        assert sel.lower_bound <= len(sel.chosen)


@pytest.mark.parametrize("gamma,ratio", [(1, 1.0), (2, 0.8)])
def test_optimal_only_when_it_is(kit, gamma, ratio):
    rng = np.random.default_rng(7 + gamma)
    for trial in range(8):
        vis = rng.random((10, 16)) < 0.3
        req = Requirement(multiplicity=gamma, ratio=ratio)
        needed = min(req.patches_needed(16), int((vis.sum(axis=0) >= gamma).sum()))
        best = kit.brute_force_min(vis, gamma, needed)
        sel = LpRoundSolver(LpRoundSolver.Options(time_limit_s=1.0)).solve(kit.problem(vis, req), kit.ctx())
        assert sel.lower_bound <= best <= len(sel.chosen)
        if sel.status == "optimal":
            assert len(sel.chosen) == best
        assert ((vis[sel.chosen].sum(axis=0) >= gamma).sum()) >= needed


def test_two_for_one_swap_finds_the_single_view():
    """Views 0 and 1 each see half the patches, view 2 sees all: the swap must replace 0 + 1 by 2."""
    vis = np.zeros((3, 6), bool)
    vis[0, :3] = vis[1, 3:] = vis[2, :] = True
    vis = as_csr(vis)
    target = CoverTarget.of(vis, Requirement(multiplicity=1, ratio=1.0))
    moves = CoverMoves(vis, target, [0, 1])
    assert moves.drop_redundant() == 0
    assert moves.swap_two_for_one(np.random.default_rng(0))
    assert moves.chosen == [2] and moves.feasible()


def test_options_reject_impossible_values():
    with pytest.raises(ValueError, match="time_limit_s"):
        LpRoundSolver.Options(time_limit_s=0.0)
