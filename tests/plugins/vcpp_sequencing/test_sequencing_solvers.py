"""Every sequencing solver: feasible, objective = recomputed exact tour time, deterministic."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import synthetic
from conftest import SMALL_GA
from vcpp.errors import MissionError, StageError
from vcpp.options import parse_options
from vcpp.plugins import load_plugins
from vcpp.stages import CoverProblem, StageContext, tour_time_s
from vcpp.testing import check_solver, uses_for

NAMES = ["lkh", "cover-lkh-ls", "rkga-sctsp", "rkga-scgtsp", "rkga-tsp", "greedy-scp+ga-tsp",
         "ga-scp+ga-tsp", "greedy-scp+gtsp", "tsp"]
PLUGINS = load_plugins()
SOLVERS = PLUGINS.solvers


def solve(name, problem, seed=3, **options):
    cls = SOLVERS.get(name)
    table = {**(SMALL_GA if "population" in cls.Options.__dataclass_fields__ else {}), **options}
    solver = cls(parse_options(cls.Options, table, name))
    return solver.solve(problem, StageContext(mission_dir=Path("."), rng=np.random.default_rng(seed),
                                              stages=uses_for(solver, PLUGINS.registries)))


def assert_feasible(problem, sel):
    chosen, nodes = np.asarray(sel.chosen), np.asarray(sel.nodes)
    assert sel.ordered and len(chosen) == len(nodes) == len(np.unique(chosen)) > 0
    assert np.array_equal(problem.travel.node_candidate[nodes], chosen)  # one node per cluster
    counts = np.asarray(problem.visibility[chosen].sum(axis=0)).ravel()
    needed = problem.requirement.patches_needed(problem.visibility.shape[1])
    assert np.count_nonzero(counts >= problem.requirement.multiplicity) >= needed
    # the reported objective is omega_0 * n + the exact tour time, home legs included
    assert sel.objective == pytest.approx(tour_time_s(problem.travel, nodes, exact=True), rel=1e-12)
    assert sel.info["travel_s"] + sel.info["inspection_s"] == pytest.approx(sel.objective)


@pytest.mark.parametrize("name", NAMES)
def test_registered_as_sequencing(name):
    assert SOLVERS.get(name).sequencing is True


@pytest.mark.parametrize("name", NAMES)
def test_feasible_and_exact_objective_flat(name, flat):
    assert_feasible(flat, solve(name, flat))


@pytest.mark.parametrize("name", NAMES)
def test_feasible_and_exact_objective_clustered(name, clustered):
    assert_feasible(clustered, solve(name, clustered))


@pytest.mark.parametrize("name", NAMES)
def test_same_seed_same_plan(name, clustered):
    a, b = solve(name, clustered, seed=7), solve(name, clustered, seed=7)
    assert np.array_equal(a.chosen, b.chosen) and np.array_equal(a.nodes, b.nodes)
    assert a.objective == b.objective


@pytest.mark.parametrize("name", ["rkga-sctsp", "rkga-scgtsp", "cover-lkh-ls"])
def test_multiplicity_two(name):
    problem = synthetic.instance(n=50, m=120, seed=4, gamma=2, ratio=0.95)
    assert_feasible(problem, solve(name, problem))


@pytest.mark.parametrize("name", NAMES)
def test_exact_legs_replace_lower_bounds(name):
    """Legs around 'obstacles' cost up to 2x their lower bound: the reported time is exact, and
    the solver asked the platform for far fewer legs than the full matrix."""
    problem = synthetic.instance(n=50, m=150, seed=5, detour_share=0.3)
    problem.travel.exact_calls = 0
    sel = solve(name, problem)
    assert_feasible(problem, sel)
    lower = tour_time_s(problem.travel, sel.nodes, exact=False)
    assert sel.objective >= lower - 1e-9
    assert problem.travel.exact_calls < 51 * 51 / 4


def test_cover_lkh_ls_not_worse_than_lkh(flat, clustered):
    for problem in (flat, clustered, synthetic.instance(n=120, m=300, seed=9, ratio=0.99)):
        assert solve("cover-lkh-ls", problem, restarts=5).objective <= solve("lkh", problem).objective + 1e-9


def test_cover_lkh_ls_trades_views_for_travel():
    """With a large inspection time the local search drops views the greedy cover kept."""
    problem = synthetic.instance(n=150, m=400, seed=0, inspection_s=30.0, view_cos=0.8)
    ls, lkh = solve("cover-lkh-ls", problem, restarts=5, covers=["greedy"]), solve("lkh", problem)
    assert len(ls.chosen) < len(lkh.chosen)
    assert ls.objective < lkh.objective


def test_cover_lkh_ls_time_limit_stops_the_search_not_the_answer():
    """A budget spent at once: no ILS restart runs, the answer is still a feasible cover with an
    exact, LKH-3-final tour; with room, restarts run and the result is no worse."""
    problem = synthetic.instance(n=120, m=300, seed=9, ratio=0.99, detour_share=0.3)
    rushed = solve("cover-lkh-ls", problem, restarts=5, time_limit_s=1e-6)
    assert_feasible(problem, rushed)
    assert rushed.info["stopped_on_time"] and rushed.info["restarts_run"] == 0 and rushed.info["rounds"] == 1
    calm = solve("cover-lkh-ls", problem, restarts=5, time_limit_s=None)
    assert not calm.info["stopped_on_time"] and calm.info["restarts_run"] % 5 == 0 < calm.info["restarts_run"]  # 5 per exact-leg round
    assert calm.objective <= rushed.objective + 1e-9


def test_scgtsp_uses_redundancy(clustered):
    """Choosing among a cluster's nodes (SC-GTSP) beats a random node per viewpoint (TSP)."""
    gtsp = np.mean([solve("rkga-scgtsp", clustered, seed=s).objective for s in range(3)])
    tsp = np.mean([solve("tsp", clustered, seed=s).objective for s in range(3)])
    assert gtsp < tsp


def test_needs_travel_model(flat):
    bare = CoverProblem(visibility=flat.visibility, requirement=flat.requirement, candidates=flat.candidates)
    with pytest.raises(StageError, match="travel model"):
        solve("rkga-sctsp", bare)


@pytest.mark.parametrize("name", ["lkh", "rkga-sctsp"])
def test_uncoverable_patches_give_a_best_effort_marked_infeasible(name, flat):
    from vcpp.model.requirement import Requirement

    blind = flat.visibility.tolil()
    blind[:, :5] = False  # five patches nobody sees
    hard = CoverProblem(visibility=blind.tocsr(), requirement=Requirement(ratio=1.0),
                        candidates=flat.candidates, travel=flat.travel)
    sel = solve(name, hard)
    assert sel.status == "infeasible"
    assert sel.info["patches_needed"] == 200 and sel.info["patches_coverable"] == 195
    counts = np.asarray(hard.visibility[sel.chosen].sum(axis=0)).ravel()
    assert np.count_nonzero(counts) == 195


def test_no_patch_seen_at_all_is_one_clear_error(flat):
    import scipy.sparse as sp

    empty = CoverProblem(visibility=sp.csr_matrix(flat.visibility.shape, dtype=bool),
                         requirement=flat.requirement, candidates=flat.candidates, travel=flat.travel)
    with pytest.raises(StageError, match="no patch is seen"):
        solve("lkh", empty)


@pytest.mark.parametrize("name,table,field", [
    ("rkga-sctsp", {"population": 1}, "population"),
    ("rkga-scgtsp", {"swap_fraction": 1.5}, "swap_fraction"),
    ("rkga-tsp", {"crossover_prob": 2.0}, "crossover_prob"),
    ("lkh", {"max_trials": 0}, "max_trials"),
    ("cover-lkh-ls", {"exact_rounds": 0}, "exact_rounds"),
    ("cover-lkh-ls", {"time_limit_s": 0}, "time_limit_s"),
    ("lkh", {"costs": "cheap"}, "costs"),
])
def test_bad_options_name_the_field(name, table, field):
    cls = SOLVERS.get(name)
    with pytest.raises(MissionError, match=field):
        parse_options(cls.Options, table, f"solver")


@pytest.mark.parametrize("name", NAMES)
def test_conformance_with_clusters(name, clustered):
    check_solver(SOLVERS.get(name), _Small(clustered), travel=clustered.travel, registries=PLUGINS.registries)


class _Small:
    """Just what check_solver reads from a SmallProblem."""

    def __init__(self, problem):
        self.visibility, self.requirement = problem.visibility, problem.requirement
        self.candidates = problem.candidates


@pytest.mark.parametrize("name", ["rkga-sctsp", "rkga-scgtsp"])
def test_seeding_from_a_cover_never_ends_worse_than_its_tour(name, clustered):
    """The seed chromosome (the greedy cover in its LKH order, with LKH's nodes) is kept verbatim
    by the engine: seeded SC-GTSP ends no worse than lkh's tour (no detours in this instance);
    seeded SCTSP (fixed first nodes) stays feasible."""
    seeded = solve(name, clustered, seed_cover="greedy", generations=5)
    lkh = solve("lkh", clustered)
    assert_feasible(clustered, seeded)
    if name == "rkga-scgtsp":  # same clusters, LKH's node choice: the seed decodes to lkh's tour
        assert seeded.objective <= lkh.objective + 1e-9
