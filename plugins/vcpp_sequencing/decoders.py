"""Random-key decoders (batch: population x keys -> costs), thesis Alg. 5 and Alg. 6."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vcpp.stages.travel import HOME
from vcpp_sequencing.coverage import PackedCover


@dataclass(frozen=True, kw_only=True, eq=False)
class Decoded:
    """costs : (P,) seconds; order : (P, n) candidates by key; nodes : (P, n) node of each
    ordered candidate; k : (P,) how many of them the visit takes."""

    costs: np.ndarray
    order: np.ndarray
    nodes: np.ndarray
    k: np.ndarray

    def visit(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """(candidates, nodes) of row i in visiting order."""
        return self.order[i, : self.k[i]], self.nodes[i, : self.k[i]]


def prefix_costs(matrix: np.ndarray, nodes: np.ndarray, k: np.ndarray, inspection_s: float) -> np.ndarray:
    """(P,) omega_0 * k + travel home -> nodes[:k] -> home on ``matrix`` (home = last index).

    nodes : (P, n) int node indices in visiting order; k : (P,) int >= 1 prefix lengths
    """
    width = int(k.max())
    nodes = nodes[:, :width]
    rows = np.arange(len(nodes))
    legs = np.zeros((len(nodes), width))
    if width > 1:
        legs[:, 1:] = np.cumsum(matrix[nodes[:, :-1], nodes[:, 1:]], axis=1)
    last = nodes[rows, k - 1]
    travel = matrix[HOME, nodes[:, 0]] + legs[rows, k - 1] + matrix[last, HOME]
    return inspection_s * k + travel


def ranks_of(order: np.ndarray) -> np.ndarray:
    """(P, n) position of each candidate in each row's order (the inverse permutation)."""
    ranks = np.empty_like(order)
    rows = np.arange(order.shape[0])[:, None]
    ranks[rows, order] = np.arange(order.shape[1])[None, :]
    return ranks


def decode_sctsp(keys: np.ndarray, coverage: PackedCover, node_of: np.ndarray, matrix: np.ndarray,
                 inspection_s: float) -> Decoded:
    """Alg. 5: sort the keys, take viewpoints in that order until the requirement holds; cost =
    omega_0 * n_x + travel home -> x_1 -> ... -> x_n -> home. ``node_of`` (n,) fixes the node
    realising each candidate."""
    order = np.argsort(keys, axis=1, kind="stable")
    k = np.maximum(coverage.prefix_lengths(order), 1)
    nodes = node_of[order]
    return Decoded(costs=prefix_costs(matrix, nodes, k, inspection_s), order=order, nodes=nodes, k=k)


def decode_scgtsp(keys: np.ndarray, coverage: PackedCover, members: np.ndarray, sizes: np.ndarray,
                  matrix: np.ndarray, inspection_s: float) -> Decoded:
    """Alg. 6 with Snyder & Daskin keys in [1, l + 1): the fractional parts order the clusters,
    the integer part picks the member (scaled when a cluster has fewer than l members).

    members : (n, l) int node table (row c: the nodes of candidate c, padded); sizes : (n,) int
    """
    whole = np.floor(keys)
    order = np.argsort(keys - whole, axis=1, kind="stable")
    k = np.maximum(coverage.prefix_lengths(order), 1)
    l_max = members.shape[1]
    pick = np.minimum(((whole - 1.0) * sizes[None, :] / l_max).astype(np.int64), sizes[None, :] - 1)
    rows = np.arange(len(keys))[:, None]
    nodes = members[order, pick[rows, order]]
    return Decoded(costs=prefix_costs(matrix, nodes, k, inspection_s), order=order, nodes=nodes, k=k)


def decode_permutation(keys: np.ndarray, nodes_fixed: np.ndarray, matrix: np.ndarray,
                       inspection_s: float) -> Decoded:
    """GA-TSP (Bean's random keys): the whole fixed node set, in key order."""
    order = np.argsort(keys, axis=1, kind="stable")
    nodes = nodes_fixed[order]
    k = np.full(len(keys), keys.shape[1], np.int64)
    return Decoded(costs=prefix_costs(matrix, nodes, k, inspection_s), order=order, nodes=nodes, k=k)


def decode_scp(keys: np.ndarray, coverage: PackedCover) -> tuple[np.ndarray, np.ndarray]:
    """GA-SCP (thesis ch. 4): sorted keys, viewpoints added until the requirement holds; cost =
    the number of viewpoints. Returns (costs, order)."""
    order = np.argsort(keys, axis=1, kind="stable")
    k = np.maximum(coverage.prefix_lengths(order), 1)
    return k.astype(float), order


def keys_with_members(order_keys: np.ndarray, member: np.ndarray, sizes: np.ndarray,
                      l_max: int) -> np.ndarray:
    """SC-GTSP keys whose fractional parts are ``order_keys`` ([0, 1)) and whose integer parts
    pick ``member`` (inverse of the scaling in :func:`decode_scgtsp`)."""
    whole = np.ceil(member * l_max / sizes - 1e-9) + 1.0
    return whole + np.minimum(order_keys, np.nextafter(1.0, 0.0))
