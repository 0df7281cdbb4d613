"""The `ilp` solver: exact on tiny instances, honest status/bound/gap, time limit enforced."""

import numpy as np
import pytest
import scipy.sparse as sp

from vcpp.model.plan import Coverage
from vcpp.model.requirement import Requirement

from vcpp_viewplan.ilp_solver import IlpSolver


@pytest.mark.parametrize("gamma,ratio", [(1, 1.0), (2, 1.0), (1, 0.75), (2, 0.8)])
def test_ilp_matches_brute_force(kit, gamma, ratio):
    rng = np.random.default_rng(gamma * 10 + int(ratio * 100))
    for trial in range(6):
        vis = rng.random((9, 14)) < 0.35
        req = Requirement(multiplicity=gamma, ratio=ratio)
        seeable = (vis.sum(axis=0) >= gamma).sum()
        needed = min(req.patches_needed(14), seeable)
        best = kit.brute_force_min(vis, gamma, needed)
        sel = IlpSolver().solve(kit.problem(vis, req), kit.ctx())
        assert len(sel.chosen) == best, (trial, sel.info)
        assert sel.lower_bound == best and sel.objective == best
        assert sel.status == ("infeasible" if needed < req.patches_needed(14) else "optimal")
        assert ((vis[sel.chosen].sum(axis=0) >= gamma).sum()) >= needed


def test_ilp_beats_or_ties_greedy_and_reports_gap(kit, plugins):
    vis = kit.banded(120, 100, np.random.default_rng(3), lo=5, hi=20)
    req = Requirement(multiplicity=2, ratio=0.95)
    prob = kit.problem(vis, req)
    greedy = plugins.solvers.get("greedy")().solve(prob, kit.ctx())
    sel = IlpSolver(IlpSolver.Options(time_limit_s=5.0)).solve(prob, kit.ctx())
    assert Coverage.of(vis, sel.chosen, req).met
    assert len(sel.chosen) <= len(greedy.chosen)
    assert sel.lower_bound <= len(sel.chosen)
    assert sel.status in ("optimal", "timeout")
    if sel.status == "optimal":
        assert sel.gap == 0.0


def test_time_limit_is_enforced_and_incumbent_is_feasible(kit):
    vis = kit.banded(3000, 2500, np.random.default_rng(0))
    req = Requirement(multiplicity=2, ratio=0.99)
    sel = IlpSolver(IlpSolver.Options(time_limit_s=1.0)).solve(kit.problem(vis, req), kit.ctx())
    assert sel.status in ("timeout", "optimal")
    if sel.status == "timeout":
        # the clock ended it: inside HiGHS on a patch subset (its limit), between subsets (the last
        # subset solved to its optimum, the bound still below the cover), or (heavy load) in the
        # heuristic before any MIP ran; never a proof, never HiGHS giving up
        assert sel.info.get("ended", "time") == "time"
        assert sel.info["model_status"] in ("Time limit reached", "Interrupted by user", "Optimal", "not run")
        assert sel.lower_bound < len(sel.chosen)
    assert Coverage.of(vis, sel.chosen, req).met
    assert sel.lower_bound <= len(sel.chosen)
    assert sel.info["warm_start_n"] >= len(sel.chosen)


def test_unreachable_requirement_is_reported_infeasible(kit):
    vis = np.array([[1, 1, 0], [0, 1, 0]], bool)  # patch 2 is seen by nobody
    sel = IlpSolver().solve(kit.problem(vis, Requirement(multiplicity=1, ratio=1.0)), kit.ctx())
    assert sel.status == "infeasible" and sel.info["requirement_capped"]
    assert list(sel.chosen) == [0]


def test_options_reject_impossible_values():
    with pytest.raises(ValueError, match="time_limit_s"):
        IlpSolver.Options(time_limit_s=0.0)


def test_warm_start_never_hides_the_true_optimum(small, kit):
    """HiGHS 1.16 mis-maps some warm starts (reports a too-small objective, returns the start);
    the solver must still end at the optimum a cold solve proves."""
    import highspy

    from vcpp_algorithms.multicover import CoverTarget, as_csr
    from vcpp_viewplan.highs_cover import cover_model

    vis = as_csr(small.visibility)
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.passModel(cover_model(vis, CoverTarget.of(vis, small.requirement)))
    h.run()
    optimum = round(sum(h.getSolution().col_value))
    sel = IlpSolver().solve(kit.problem(small.visibility, small.requirement), kit.ctx())
    assert len(sel.chosen) == optimum and sel.status == "optimal" and sel.lower_bound == optimum


@pytest.mark.parametrize("limit_s", [0.3, 2.0])
def test_optimal_reported_only_when_it_is_and_never_above_greedy(kit, plugins, limit_s):
    """Short limits too: whatever stops the search, "optimal" means the brute-force optimum, the
    bound never exceeds it and the cover is never larger than greedy's."""
    rng = np.random.default_rng(int(limit_s * 10))
    for trial in range(6):
        vis = rng.random((11, 18)) < 0.28
        req = Requirement(multiplicity=1 + trial % 2, ratio=0.9 if trial % 3 else 1.0)
        gamma = req.multiplicity
        needed = min(req.patches_needed(18), int((vis.sum(axis=0) >= gamma).sum()))
        best = kit.brute_force_min(vis, gamma, needed)
        prob = kit.problem(vis, req)
        sel = IlpSolver(IlpSolver.Options(time_limit_s=limit_s)).solve(prob, kit.ctx())
        greedy = plugins.solvers.get("greedy")().solve(prob, kit.ctx())
        assert len(sel.chosen) <= len(greedy.chosen)
        assert sel.lower_bound <= best <= len(sel.chosen)
        if sel.status == "optimal":
            assert len(sel.chosen) == best
        assert ((vis[sel.chosen].sum(axis=0) >= gamma).sum()) >= needed


def test_lazy_rows_prove_the_brute_force_optimum(kit):
    """Row generation on the MIP: starting from a few patches, the bound it proves never exceeds the
    brute-force optimum and, given time, reaches it (status optimal, cover of that size)."""
    from vcpp_algorithms.multicover import CoverTarget, as_csr, greedy
    from vcpp_viewplan.ilp_solver import lazy_mip

    rng = np.random.default_rng(7)
    for trial in range(6):
        dense = rng.random((12, 30)) < 0.2
        gamma, ratio = (1, 1.0) if trial % 2 else (2, 0.9)
        vis = as_csr(sp.csr_matrix(dense))
        target = CoverTarget.of(vis, Requirement(multiplicity=gamma, ratio=ratio))
        best = kit.brute_force_min(dense, gamma, target.needed)
        start = greedy(vis, target)
        found, bound, info = lazy_mip(vis, target, len(start), np.flatnonzero(target.seeable)[:3], 20.0)
        n = len(start) if found is None else len(found)
        assert bound <= best <= n
        assert found is None or (target.met(vis, found) and len(found) < len(start))
        assert info["ended"] == "proved" and n == best, (trial, info, bound, best, n)


def test_never_larger_than_the_heuristic_it_ran(kit, plugins):
    """The answer is the smallest cover the solve saw: never above its own lp-round cover."""
    rng = np.random.default_rng(3)
    vis = kit.banded(300, 400, rng, 20, 60)
    prob = kit.problem(vis, Requirement(multiplicity=2, ratio=0.97))
    sel = IlpSolver(IlpSolver.Options(time_limit_s=1.0)).solve(prob, kit.ctx())
    greedy_n = len(plugins.solvers.get("greedy")().solve(prob, kit.ctx()).chosen)
    assert len(sel.chosen) <= sel.info["heuristic_n"] <= greedy_n
    assert sel.lower_bound <= len(sel.chosen)
