"""The coverage requirement on a visibility matrix: checks and the batch prefix decoder."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from vcpp.errors import StageError
from vcpp.model.requirement import Requirement

from vcpp_algorithms.multicover import CoverTarget, as_csr


class PackedCover:
    """The multi-cover target (``vcpp_algorithms.multicover.CoverTarget``: a patch is
    *satisfied* when at least ``gamma`` chosen candidates see it; the requirement holds when
    ``needed`` patches are) with the rows bit-packed for the sequencing GAs' batch prefix decoder.

    visibility : (n, m) bool csr, candidates x patches. When fewer than ``required`` patches can
    be satisfied at all (``feasible`` False), ``needed`` is lowered to all those that can: the
    solvers then return their best effort as "infeasible"."""

    def __init__(self, visibility: sp.csr_matrix, requirement: Requirement):
        self.csr = as_csr(visibility)
        self.n, self.m = self.csr.shape
        target = CoverTarget.of(self.csr, requirement)
        self.gamma, self.needed, self.feasible = target.gamma, target.needed, not target.capped
        self.required = requirement.patches_needed(self.m)
        self.coverable = target.seeable
        if self.needed == 0:
            raise StageError(f"no patch is seen by >= {self.gamma} of the candidates the platform can reach")
        # bit-packed rows (uint64 words over the coverable patches) for the prefix decoder
        dense = self.csr[:, np.flatnonzero(self.coverable)].toarray()
        pad = (-dense.shape[1]) % 64
        dense = np.pad(dense, ((0, 0), (0, pad)))
        self._bits = np.packbits(dense, axis=1, bitorder="little").view(np.uint64)
        self.rows_int = self.csr.astype(np.int32)

    def counts(self, chosen: np.ndarray) -> np.ndarray:
        """(m,) int: how many of ``chosen`` see each patch."""
        mask = np.zeros(self.n, np.int32)
        np.add.at(mask, np.asarray(chosen, int), 1)
        return self.rows_int.T @ mask

    def satisfied(self, chosen: np.ndarray) -> int:
        return int(np.count_nonzero(self.counts(chosen) >= self.gamma))

    def is_met(self, chosen: np.ndarray) -> bool:
        return self.satisfied(chosen) >= self.needed

    def prefix_lengths(self, order: np.ndarray) -> np.ndarray:
        """(P,) int: for each row of ``order`` ((P, n) candidates in visiting order), the length
        of the shortest prefix that meets the requirement (Alg. 5 lines 5-12, vectorised over the
        population: per patch a bit-sliced saturating counter up to gamma, advanced one visiting
        position at a time for the rows not yet done)."""
        order = np.asarray(order)
        out = np.full(len(order), order.shape[1], np.int64)
        if self.needed == 0:
            return np.zeros(len(order), np.int64)
        active = np.arange(len(order))
        words = self._bits.shape[1]
        levels = np.zeros((self.gamma, len(order), words), np.uint64)
        for i in range(order.shape[1]):
            row = self._bits[order[active, i]]
            for g in range(self.gamma - 1, 0, -1):
                levels[g] |= levels[g - 1] & row
            levels[0] |= row
            done = np.bitwise_count(levels[-1]).sum(axis=1, dtype=np.int64) >= self.needed
            if np.any(done):
                out[active[done]] = i + 1
                keep = ~done
                active, levels = active[keep], levels[:, keep]
                if len(active) == 0:
                    break
        return out

    def redundancy(self, chosen: np.ndarray) -> np.ndarray:
        """(k,) int: for each chosen candidate, how many satisfied patches would drop below gamma
        without it (0: it can go if the others still meet the requirement)."""
        chosen = np.asarray(chosen, int)
        critical = (self.counts(chosen) == self.gamma).astype(np.int32)
        return self.rows_int[chosen] @ critical
