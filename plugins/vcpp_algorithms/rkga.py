"""A vectorised biased random-key genetic algorithm (BRKGA) that minimises a batch fitness.

The engine knows nothing about the problem: a chromosome is a row of real keys, one per gene,
each in ``[low, high)`` (scalars or per-gene arrays, e.g. ``[1, l_i + 1)`` for GTSP clusters);
``fitness(population) -> costs`` evaluates a whole ``(m, n_genes)`` batch at once. Each
generation keeps the elite, adds fresh random mutants and fills the rest with biased crossover of
an elite and a non-elite parent (Goncalves & Resende 2011; thesis ch. 4.2.2 and 7.3.3).

``fitness`` may also return ``(costs, keys)``: the keys (same shape as the batch) replace the
chromosomes, so a decoder can write back a repaired or locally improved solution (Lamarckian
learning, e.g. the swap improvement of Snyder & Daskin used for GTSP).

    config = RkgaConfig(population=2000, generations=240, mutant_fraction=0.3, crossover_prob=0.7)
    result = minimise(fitness, n_genes, config, rng, initial=seed_keys)
    result.keys, result.cost, result.history
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, fields
from typing import Callable, Literal

import numpy as np

from vcpp.options import Annotated, Ge, Gt, Interval, Options
from vcpp.progress import current

Fitness = Callable[[np.ndarray], "np.ndarray | tuple[np.ndarray, np.ndarray]"]
"""(m, n_genes) float keys -> (m,) float costs, or (costs, replacement keys)."""

StopReason = Literal["generations", "stall", "time", "target"]

StallGenerations = Annotated[int, Ge(1)] | None
"""The type of ``stall_generations``, for a solver that changes its default (keeps the range)."""
TimeLimit = Annotated[float, Gt(0)] | None
"""The type of ``time_limit_s``, for a solver that changes its default (keeps the range)."""


@dataclass(frozen=True, kw_only=True)
class GaParameters(Options):
    """The BRKGA's search parameters, declared once: the engine's ``RkgaConfig`` and every GA
    solver's ``Options`` extend this table (a solver may change a default, e.g. stop on a stall).
    Defaults follow the GA of the thesis's chapter 4 where it gives them (sec. 4.2.2: 2,000 chromosomes,
    240 iterations, mutation rate 0.3 (here the mutants' share), crossover rate 0.7); the elite share 0.2
    is ours (the thesis gives none; chapters 7 and 8 give no GA size either)."""

    population: Annotated[int, Ge(2)] = 2000
    """chromosomes per generation"""
    generations: Annotated[int, Ge(0)] = 240
    """generations after the initial one (an upper bound)"""
    elite_fraction: Annotated[float, Interval(gt=0, lt=1)] = 0.2
    """share of the population kept unchanged each generation"""
    mutant_fraction: Annotated[float, Interval(ge=0, lt=1)] = 0.3
    """share replaced by fresh random chromosomes each generation"""
    crossover_prob: Annotated[float, Interval(ge=0, le=1)] = 0.7
    """probability that an offspring gene comes from its elite parent (> 0.5 biases towards the elite)"""
    stall_generations: StallGenerations = None
    """stop after this many generations without improvement (none: never)"""
    time_limit_s: TimeLimit = None
    """stop after this wall time, checked between generations (none: never)"""

    def __post_init__(self) -> None:  # the one check across the GA fields (each range is declared)
        _need(self.elite_fraction + self.mutant_fraction < 1, "mutant_fraction",
              f"elite_fraction + mutant_fraction must be < 1, got {self.elite_fraction + self.mutant_fraction:g}")

    def config(self, **engine) -> RkgaConfig:
        """The engine configuration with these parameters (``engine``: the seeding and target fields)."""
        return RkgaConfig(**{f.name: getattr(self, f.name) for f in fields(GaParameters)}, **engine)


@dataclass(frozen=True, kw_only=True)
class RkgaConfig(GaParameters):
    """The engine's whole configuration: the search parameters plus how the first population is
    seeded and when a known bound ends the search.

    initial_fraction : share of the initial population drawn around ``initial`` (if given)
    initial_sigma    : std of the Gaussian noise added to ``initial`` keys, as a fraction of
                       ``high - low``
    target_cost      : stop as soon as the best cost is <= this (e.g. a known lower bound)
    """

    initial_fraction: Annotated[float, Interval(ge=0, le=1)] = 0.5
    initial_sigma: Annotated[float, Ge(0)] = 0.1
    target_cost: float | None = None

    @property
    def n_elite(self) -> int:
        return max(1, int(round(self.elite_fraction * self.population)))

    @property
    def n_mutant(self) -> int:
        return min(self.population - self.n_elite - 1, int(round(self.mutant_fraction * self.population)))


@dataclass(frozen=True, kw_only=True, eq=False)
class RkgaResult:
    """The best chromosome found and how the search went.

    keys         : (n_genes,) float   best chromosome
    cost         : float              its cost
    history      : (g + 1,) float     best cost after the initial population and each generation
    mean_history : (g + 1,) float     mean cost of each generation (finite costs only)
    generations  : int                generations run (g)
    evaluations  : int                chromosomes evaluated
    stopped      : why the loop ended
    """

    keys: np.ndarray
    cost: float
    history: np.ndarray
    mean_history: np.ndarray
    generations: int
    evaluations: int
    stopped: StopReason
    elapsed_s: float


Callback = Callable[[int, float], None]
"""Called after each generation with (generation index, best cost)."""


def minimise(fitness: Fitness, n_genes: int, config: RkgaConfig, rng: np.random.Generator, *,
             callback: Callback | None = None, label: str = "GA", **kwargs) -> RkgaResult:
    """``_minimise`` with a progress bar of the generations and the best cost so far (shown
    when the running command's progress is on, see ``vcpp.progress.current``)."""
    with current().bar(config.generations, f"{label}: generations", unit="gen") as bar:
        def report(generation: int, best: float) -> None:
            bar.update(1, best=best)
            if callback is not None:
                callback(generation, best)

        result = _minimise(fitness, n_genes, config, rng, callback=report, **kwargs)
        bar.set(best=result.cost)  # also when the search stops before its first generation
        return result


def _minimise(
    fitness: Fitness,
    n_genes: int,
    config: RkgaConfig,
    rng: np.random.Generator,
    *,
    low: float | np.ndarray = 0.0,
    high: float | np.ndarray = 1.0,
    initial: np.ndarray | None = None,
    callback: Callback | None = None,
) -> RkgaResult:
    """Run the BRKGA; ``initial`` is (k, n_genes) (or (n_genes,)) keys the search starts near.

    The initial chromosomes themselves are kept verbatim (so the result is never worse than the
    best of them); ``initial_fraction`` of the first population are noisy copies of them.
    """
    _need(n_genes >= 1, "n_genes", f"must be >= 1, got {n_genes}")
    low, high = _bounds(low, high, n_genes)
    start = time.perf_counter()
    pop = _initial_population(n_genes, config, rng, low, high, initial)
    costs, pop = _evaluate(fitness, pop, low, high)
    evaluations = len(pop)
    history, means = [float(costs.min())], [_finite_mean(costs)]
    n_elite, n_mutant = config.n_elite, config.n_mutant
    n_cross = config.population - n_elite - n_mutant
    stopped: StopReason = "generations"
    stall = 0
    generation = 0
    for generation in range(1, config.generations + 1):
        reason = _stop_reason(config, history[-1], stall, start)
        if reason is not None:
            stopped, generation = reason, generation - 1
            break
        order = np.argsort(costs, kind="stable")
        elite, rest = order[:n_elite], order[n_elite:]
        children = np.concatenate([
            _random_keys(n_mutant, low, high, rng),
            _crossover(pop, elite, rest, n_cross, config.crossover_prob, rng),
        ])
        child_costs, children = _evaluate(fitness, children, low, high)
        evaluations += len(children)
        pop = np.concatenate([pop[elite], children])
        costs = np.concatenate([costs[elite], child_costs])
        best = float(costs.min())
        stall = stall + 1 if best >= history[-1] else 0
        history.append(best)
        means.append(_finite_mean(costs))
        if callback is not None:
            callback(generation, best)
    else:
        reason = _stop_reason(config, history[-1], stall, start)
        stopped = reason if reason in ("target", "stall") else "generations"
    i = int(np.argmin(costs))
    return RkgaResult(
        keys=pop[i].copy(), cost=float(costs[i]), history=np.array(history), mean_history=np.array(means),
        generations=generation, evaluations=evaluations, stopped=stopped,
        elapsed_s=time.perf_counter() - start,
    )


def keys_for_order(
    order: np.ndarray, n_genes: int, rng: np.random.Generator, *, low: float = 0.0, high: float = 1.0,
) -> np.ndarray:
    """(n_genes,) keys whose ascending sort starts with ``order`` (in that order), then the other
    genes in random order: the chromosome that decodes to a given (e.g. greedy) solution."""
    order = np.asarray(order, int)
    if len(np.unique(order)) != len(order) or (len(order) and (order.min() < 0 or order.max() >= n_genes)):
        raise ValueError("order: must be distinct gene indices in [0, n_genes)")
    span = high - low
    keys = low + span * (0.5 + 0.5 * rng.random(n_genes))
    keys[order] = low + span * 0.5 * (np.arange(len(order)) + 0.5) / max(len(order), 1)
    return np.minimum(keys, np.nextafter(high, low))


def _initial_population(n_genes, config, rng, low, high, initial) -> np.ndarray:
    pop = _random_keys(config.population, low, high, rng)
    if initial is None:
        return pop
    seeds = np.atleast_2d(np.asarray(initial, float))
    if seeds.shape[1] != n_genes:
        raise ValueError(f"initial: expected {n_genes} genes per chromosome, got {seeds.shape[1]}")
    seeds = _clip(seeds[: config.population], low, high)
    n_near = max(len(seeds), int(round(config.initial_fraction * config.population)))
    n_near = min(n_near, config.population)
    near = seeds[np.arange(n_near) % len(seeds)]
    noise = rng.normal(0.0, config.initial_sigma, size=near.shape) * (high - low)
    near = _clip(near + noise, low, high)
    near[: len(seeds)] = seeds
    pop[:n_near] = near
    return pop


def _crossover(pop, elite, rest, n, prob, rng) -> np.ndarray:
    a = pop[elite[rng.integers(0, len(elite), n)]]
    b = pop[rest[rng.integers(0, len(rest), n)]]
    return np.where(rng.random(a.shape) < prob, a, b)


def _evaluate(fitness: Fitness, pop: np.ndarray, low, high) -> tuple[np.ndarray, np.ndarray]:
    if len(pop) == 0:
        return np.zeros(0), pop
    out = fitness(pop)
    if isinstance(out, tuple):
        costs, keys = out
        keys = np.asarray(keys, float)
        if keys.shape != pop.shape:
            raise ValueError(f"fitness: returned keys of shape {keys.shape}, expected {pop.shape}")
        pop = _clip(keys, low, high, inplace=True)  # the fitness hands over its returned keys
    else:
        costs = out
    costs = np.asarray(costs, float).reshape(-1)
    if costs.shape != (len(pop),):
        raise ValueError(f"fitness: returned {costs.shape[0]} costs for {len(pop)} chromosomes")
    costs = np.where(np.isnan(costs), np.inf, costs)
    return costs, pop


def _stop_reason(config: RkgaConfig, best: float, stall: int, start: float) -> StopReason | None:
    if config.target_cost is not None and best <= config.target_cost:
        return "target"
    if config.stall_generations is not None and stall >= config.stall_generations:
        return "stall"
    if config.time_limit_s is not None and time.perf_counter() - start >= config.time_limit_s:
        return "time"
    return None


def _random_keys(n: int, low, high, rng) -> np.ndarray:
    keys = rng.random((n, len(low)))
    keys *= high - low
    keys += low
    return _clip(keys, low, high, inplace=True)


def _clip(keys: np.ndarray, low, high, inplace: bool = False) -> np.ndarray:
    # keys live in the half-open [low, high)
    return np.clip(keys, low, np.nextafter(high, low), out=keys if inplace else None)


def _bounds(low, high, n_genes: int) -> tuple[np.ndarray, np.ndarray]:
    low = np.broadcast_to(np.asarray(low, float), (n_genes,)).copy()
    high = np.broadcast_to(np.asarray(high, float), (n_genes,)).copy()
    if not np.all(high > low):
        raise ValueError("high: every gene's upper bound must exceed its lower bound")
    return low, high


def _finite_mean(costs: np.ndarray) -> float:
    finite = costs[np.isfinite(costs)]
    return float(finite.mean()) if len(finite) else math.inf


def _need(ok: bool, field: str, message: str) -> None:
    if not ok:
        raise ValueError(f"{field}: {message}")
