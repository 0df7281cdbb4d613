"""The generic BRKGA engine: convergence, bounds, seeding, determinism, stopping rules."""

import numpy as np
import pytest

from vcpp_algorithms.rkga import RkgaConfig, keys_for_order, minimise


def inversions(pop: np.ndarray) -> np.ndarray:
    """Cost of a sequencing problem: inversions of the decoded order against 0..n-1."""
    order = np.argsort(pop, axis=1)
    n = pop.shape[1]
    i, j = np.triu_indices(n, 1)
    return (order[:, i] > order[:, j]).sum(axis=1).astype(float)


def test_sorts_a_permutation_to_zero_inversions():
    cfg = RkgaConfig(population=200, generations=150, elite_fraction=0.2, mutant_fraction=0.1)
    res = minimise(inversions, 12, cfg, np.random.default_rng(1))
    assert res.cost == 0
    assert np.array_equal(np.argsort(res.keys), np.arange(12))
    assert inversions(res.keys[None])[0] == res.cost


def test_history_is_monotone_and_matches_counts():
    cfg = RkgaConfig(population=60, generations=30)
    res = minimise(inversions, 10, cfg, np.random.default_rng(3))
    assert len(res.history) == res.generations + 1 == 31
    assert np.all(np.diff(res.history) <= 0)
    n_new = cfg.population - cfg.n_elite
    assert res.evaluations == cfg.population + 30 * n_new
    assert res.history[-1] == res.cost
    assert np.all(res.mean_history >= res.history - 1e-12)


def test_same_seed_same_result_and_different_seed_differs():
    cfg = RkgaConfig(population=40, generations=10)
    a = minimise(inversions, 15, cfg, np.random.default_rng(7))
    b = minimise(inversions, 15, cfg, np.random.default_rng(7))
    c = minimise(inversions, 15, cfg, np.random.default_rng(8))
    assert np.array_equal(a.keys, b.keys) and a.cost == b.cost
    assert not np.array_equal(a.keys, c.keys)


def test_per_gene_ranges_are_respected():
    low = np.array([0.0, 1.0, 1.0, 5.0])
    high = np.array([1.0, 3.0, 2.0, 9.0])
    seen = []

    def fitness(pop):
        seen.append(pop.copy())
        return np.abs(pop - (high - 1e-3)).sum(axis=1)  # pushes keys to the upper edges

    cfg = RkgaConfig(population=50, generations=40, initial_sigma=0.5)
    res = minimise(fitness, 4, cfg, np.random.default_rng(0), low=low, high=high,
                   initial=np.array([0.5, 2.0, 1.5, 7.0]))
    allpop = np.concatenate(seen)
    assert np.all(allpop >= low) and np.all(allpop < high)
    assert res.cost < 0.2


def test_initial_seed_is_kept_so_result_never_worse():
    rng = np.random.default_rng(5)
    seed = keys_for_order(np.arange(20), 20, rng)
    assert inversions(seed[None])[0] == 0
    cfg = RkgaConfig(population=30, generations=3)
    res = minimise(inversions, 20, cfg, np.random.default_rng(9), initial=seed)
    assert res.history[0] == 0 and res.cost == 0
    assert res.stopped == "generations"


def test_keys_for_order_puts_order_first():
    rng = np.random.default_rng(2)
    keys = keys_for_order(np.array([7, 3, 9]), 10, rng, low=1.0, high=4.0)
    assert list(np.argsort(keys)[:3]) == [7, 3, 9]
    assert np.all((keys >= 1.0) & (keys < 4.0))
    with pytest.raises(ValueError, match="order"):
        keys_for_order(np.array([1, 1]), 10, rng)


def test_lamarckian_keys_replace_chromosomes():
    def fitness(pop):
        repaired = np.sort(pop, axis=1)  # the decoder "repairs" every chromosome to sorted order
        return inversions(repaired), repaired

    cfg = RkgaConfig(population=20, generations=2)
    res = minimise(fitness, 8, cfg, np.random.default_rng(4))
    assert res.cost == 0 and np.all(np.diff(res.keys) >= 0)


def test_stopping_rules():
    cfg = RkgaConfig(population=40, generations=500, target_cost=0.0)
    res = minimise(inversions, 5, cfg, np.random.default_rng(1))
    assert res.stopped == "target" and res.cost == 0 and res.generations < 500

    flat = lambda pop: np.ones(len(pop))
    res = minimise(flat, 5, RkgaConfig(population=10, generations=500, stall_generations=4),
                   np.random.default_rng(1))
    assert res.stopped == "stall" and res.generations == 4

    res = minimise(flat, 5, RkgaConfig(population=10, generations=10**6, time_limit_s=0.05),
                   np.random.default_rng(1))
    assert res.stopped == "time" and res.generations < 10**6


def test_nan_costs_rank_last_and_bad_fitness_shapes_are_reported():
    def fitness(pop):
        c = pop[:, 0].copy()
        c[pop[:, 1] > 0.5] = np.nan
        return c

    res = minimise(fitness, 2, RkgaConfig(population=50, generations=20), np.random.default_rng(0))
    assert np.isfinite(res.cost) and res.keys[1] <= 0.5
    with pytest.raises(ValueError, match="fitness"):
        minimise(lambda p: np.zeros(3), 2, RkgaConfig(population=10, generations=1), np.random.default_rng(0))


@pytest.mark.parametrize("field,kw", [
    ("population", dict(population=1)),
    ("elite_fraction", dict(elite_fraction=0.0)),
    ("mutant_fraction", dict(elite_fraction=0.5, mutant_fraction=0.5)),
    ("crossover_prob", dict(crossover_prob=1.5)),
    ("initial_sigma", dict(initial_sigma=-1.0)),
])
def test_config_rejects_impossible_values(field, kw):
    with pytest.raises(ValueError, match=field):
        RkgaConfig(**kw)


def test_ga_parameters_are_declared_once_and_checked_with_the_field_named():
    from dataclasses import fields

    from vcpp_algorithms.rkga import GaParameters
    from vcpp_sequencing.settings import GaOptions
    from vcpp_viewplan.rkga_solver import RkgaSolver

    shared = [f.name for f in fields(GaParameters)]
    for cls in (RkgaConfig, RkgaSolver.Options, GaOptions):
        assert issubclass(cls, GaParameters) and all(n in {f.name for f in fields(cls)} for n in shared)
    assert (RkgaSolver.Options().stall_generations, GaOptions().stall_generations, RkgaConfig().stall_generations) == (40, 40, None)
    with pytest.raises(ValueError, match="^population: must be >= 2, got 1"):
        GaOptions(population=1)
    with pytest.raises(ValueError, match="^elite_fraction: must be in"):
        RkgaSolver.Options(elite_fraction=1.0)
    assert RkgaSolver.Options(population=10).config() == RkgaConfig(population=10, stall_generations=40, time_limit_s=300.0,
                                                                      initial_fraction=0.0, initial_sigma=0.0)
