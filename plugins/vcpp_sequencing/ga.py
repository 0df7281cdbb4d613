"""The thesis's random-key GA searches (SCTSP, SC-GTSP, TSP, GTSP, SCP) on the shared engine.

Fitness is evaluated on the lazy cost matrix (exact where known, the platform's lower bound
elsewhere); after each search the best tour's legs are made exact and, if any was not, the search
is repeated from that chromosome (``exact_rounds``), so the reported tour is judged exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from vcpp_algorithms.rkga import RkgaConfig, keys_for_order, minimise
from vcpp_algorithms.lkh import best_members, tsp_order
from vcpp_sequencing import decoders
from vcpp_sequencing.instance import Instance
from vcpp_sequencing.swap import swap_improve


@dataclass
class Found:
    """Best visit so far: candidates and nodes in order, exact cost (s), GA bookkeeping."""

    candidates: np.ndarray
    nodes: np.ndarray
    cost_s: float = math.inf
    info: dict = field(default_factory=lambda: {"generations": 0, "evaluations": 0, "rounds": 0})


Search = Callable[[np.ndarray | None], tuple[np.ndarray, np.ndarray, np.ndarray, object]]
"""initial keys or None -> (best keys, candidates in order, nodes in order, RkgaResult)."""


def lazy_rounds(inst: Instance, rounds: int, search: Search) -> Found:
    """Run ``search``, make its best tour exact, repeat from it while it used lower bounds."""
    found = Found(np.zeros(0, int), np.zeros(0, int))
    keys = None
    for _ in range(rounds):
        keys, cands, nodes, result = search(keys)
        searched = inst.costs.tour_s(nodes)  # what the search saw (lower bounds where unknown)
        exact = inst.costs.tour_exact_s(nodes)
        cost = inst.inspection_s * len(nodes) + exact
        found.info["generations"] += result.generations
        found.info["evaluations"] += result.evaluations
        found.info["rounds"] += 1
        if cost < found.cost_s:
            found.candidates, found.nodes, found.cost_s = cands, nodes, cost
        if exact <= searched + 1e-9:  # its legs were as cheap as the search assumed: done
            break
    return found


LKH_POLISH_TRIALS = 50
"""LKH-3 trials for the per-generation tour of the batch's best chromosome (tens of nodes: ms)."""


def lkh_reorder(keys: np.ndarray, genes: np.ndarray, nodes: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """``keys`` with the values of ``genes`` (in their decoded order) permuted so that they decode
    in the order of LKH-3's tour through ``nodes`` (Lamarckian: the set is kept, its order
    becomes LKH's)."""
    if len(nodes) < 3:
        return keys
    sub = np.r_[nodes, -1]
    order = tsp_order(matrix[np.ix_(sub, sub)], max_trials=LKH_POLISH_TRIALS)
    out = keys.copy()
    out[genes[order]] = np.sort(keys[genes])
    return out


def sctsp(inst: Instance, config: RkgaConfig, rounds: int, rng: np.random.Generator,
          node_of: np.ndarray, initial: np.ndarray | None = None) -> Found:
    """Alg. 5: keys in [0, 1) over all candidates, fixed node per candidate. Each batch's best
    chromosome gets LKH-3's order of the viewpoints it selects (Lamarckian, kept if better): the
    key order alone judges a set by a poor tour of it."""
    def decode(keys):
        return decoders.decode_sctsp(keys, inst.coverage, node_of, inst.costs.matrix, inst.inspection_s)

    def fitness(keys):
        dec = decode(keys)
        costs = dec.costs.copy()
        i = int(np.argmin(costs))
        genes, nodes = dec.visit(i)
        if len(nodes) < 3:
            return costs
        new_keys = keys.copy()
        new_keys[i] = lkh_reorder(keys[i], genes, nodes, inst.costs.matrix)
        again = decode(new_keys[i:i + 1]).costs[0]
        if again < costs[i]:
            costs[i] = again
            return costs, new_keys
        return costs

    def search(keys):
        res = minimise(fitness, inst.n, config, rng, initial=keys if keys is not None else initial)
        best = decoders.decode_sctsp(res.keys[None], inst.coverage, node_of, inst.costs.matrix, inst.inspection_s)
        return (res.keys, *best.visit(0), res)

    return lazy_rounds(inst, rounds, search)


def scgtsp(inst: Instance, config: RkgaConfig, rounds: int, rng: np.random.Generator,
           swap_fraction: float, initial: np.ndarray | None = None) -> Found:
    """Alg. 6: keys in [1, l + 1) over all candidates, plus the swap improvement written back
    into the improved chromosomes (Lamarckian)."""
    l_max = inst.members.shape[1]

    def decode(keys):
        return decoders.decode_scgtsp(keys, inst.coverage, inst.members, inst.sizes,
                                      inst.costs.matrix, inst.inspection_s)

    def fitness(keys):
        dec = decode(keys)
        if swap_fraction <= 0:
            return dec.costs
        return improve(keys, dec, decode, inst, swap_fraction, l_max)

    def search(keys):
        res = minimise(fitness, inst.n, config, rng, low=1.0, high=float(l_max + 1),
                       initial=keys if keys is not None else initial)
        return (res.keys, *decode(res.keys[None]).visit(0), res)

    return lazy_rounds(inst, rounds, search)


def improve(keys, dec, decode, inst: Instance, fraction: float, l_max: int):
    """Swap-improve the best ``fraction`` of a decoded batch; returns (costs, keys), keeping an
    improved chromosome only where its re-decoded cost is not worse."""
    top = np.argsort(dec.costs, kind="stable")[: max(1, math.ceil(fraction * len(keys)))]
    new_keys = keys.copy()
    for i in top:
        cands, nodes = dec.visit(i)
        pos, new_nodes = swap_improve(inst.costs.matrix, nodes, [inst.cluster(c) for c in cands])
        if np.array_equal(new_nodes, nodes):
            continue
        new_cands = cands[pos]
        frac = np.sort(keys[i, cands] - np.floor(keys[i, cands]))
        member = np.array([np.flatnonzero(inst.cluster(c) == n)[0] for c, n in zip(new_cands, new_nodes)])
        new_keys[i, new_cands] = decoders.keys_with_members(frac, member, inst.sizes[new_cands], l_max)
    changed = np.flatnonzero(np.any(new_keys != keys, axis=1))
    costs = dec.costs.copy()
    if len(changed):
        again = decode(new_keys[changed]).costs
        better = again <= costs[changed]
        costs[changed[better]] = again[better]
        new_keys[changed[~better]] = keys[changed[~better]]
    return costs, new_keys


def tsp(inst: Instance, config: RkgaConfig, rounds: int, rng: np.random.Generator,
        candidates: np.ndarray, nodes: np.ndarray) -> Found:
    """GA-TSP on a fixed set: Bean's random keys order ``nodes``."""
    if len(nodes) <= 1:
        return _fixed(inst, candidates, nodes)

    def fitness(keys):  # the batch's best gets LKH-3's order (as in sctsp)
        costs = decoders.decode_permutation(keys, nodes, inst.costs.matrix, inst.inspection_s).costs
        i = int(np.argmin(costs))
        genes = np.argsort(keys[i], kind="stable")
        new_keys = keys.copy()
        new_keys[i] = lkh_reorder(keys[i], genes, nodes[genes], inst.costs.matrix)
        again = decoders.decode_permutation(new_keys[i:i + 1], nodes, inst.costs.matrix, inst.inspection_s).costs[0]
        if again < costs[i]:
            costs = costs.copy()
            costs[i] = again
            return costs, new_keys
        return costs

    def search(keys):
        res = minimise(fitness, len(nodes), config, rng, initial=keys)
        order = np.argsort(res.keys, kind="stable")
        return res.keys, candidates[order], nodes[order], res

    return lazy_rounds(inst, rounds, search)


def gtsp(inst: Instance, config: RkgaConfig, rounds: int, rng: np.random.Generator,
         candidates: np.ndarray, swap_fraction: float) -> Found:
    """GA-GTSP on a fixed set of clusters (Snyder & Daskin keys, with the swap improvement)."""
    if len(candidates) <= 1:
        nodes = best_members(inst.costs.matrix, [inst.cluster(c) for c in candidates])
        return _fixed(inst, candidates, nodes)
    sub_members, sub_sizes = inst.members[candidates], inst.sizes[candidates]
    l_max = inst.members.shape[1]

    def decode(keys):  # order in local gene indices
        whole = np.floor(keys)
        order = np.argsort(keys - whole, axis=1, kind="stable")
        pick = np.minimum(((whole - 1.0) * sub_sizes / l_max).astype(np.int64), sub_sizes - 1)
        rows = np.arange(len(keys))[:, None]
        nodes = sub_members[order, pick[rows, order]]
        k = np.full(len(keys), len(candidates), np.int64)
        costs = decoders.prefix_costs(inst.costs.matrix, nodes, k, inst.inspection_s)
        return decoders.Decoded(costs=costs, order=order, nodes=nodes, k=k)

    view = _SubInstance(inst, candidates)

    def fitness(keys):
        dec = decode(keys)
        if swap_fraction <= 0:
            return dec.costs
        return improve(keys, dec, decode, view, swap_fraction, l_max)

    def search(keys):
        res = minimise(fitness, len(candidates), config, rng, low=1.0, high=float(l_max + 1), initial=keys)
        order, nodes = decode(res.keys[None]).visit(0)
        return res.keys, candidates[order], nodes, res

    return lazy_rounds(inst, rounds, search)


class _SubInstance:
    """The clusters of a fixed candidate subset, indexed locally (for :func:`improve`)."""

    def __init__(self, inst: Instance, candidates: np.ndarray):
        self.costs = inst.costs
        self.sizes = inst.sizes[candidates]
        self._members = inst.members[candidates]

    def cluster(self, j: int) -> np.ndarray:
        return self._members[j, : self.sizes[j]]


def scp(inst: Instance, config: RkgaConfig, rng: np.random.Generator,
        initial: np.ndarray | None = None) -> np.ndarray:
    """GA-SCP (thesis ch. 4): fewest viewpoints meeting the requirement; returns candidates."""
    def fitness(keys):
        return decoders.decode_scp(keys, inst.coverage)[0]

    res = minimise(fitness, inst.n, config, rng, initial=initial)
    k, order = decoders.decode_scp(res.keys[None], inst.coverage)
    return order[0, : int(k[0])]


def seed_keys(order: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    """Keys in [0, 1) that decode to ``order`` first (for seeding from a cover)."""
    return keys_for_order(order, n, rng)


def _fixed(inst: Instance, candidates: np.ndarray, nodes: np.ndarray) -> Found:
    cost = inst.inspection_s * len(nodes) + inst.costs.tour_exact_s(nodes)
    return Found(np.asarray(candidates, int), np.asarray(nodes, int), cost)
