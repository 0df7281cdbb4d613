"""Battery split: cut a fixed visiting order into sorties from home that each fit the budget."""

from __future__ import annotations

import numpy as np

from vcpp.errors import StageError


def usable_s(battery_s: float, reserve: float) -> float:
    """The flight time a sortie may use: the battery less its reserve fraction."""
    return float(battery_s) * (1.0 - float(reserve))


def split_sorties(n: int, from_home_s: np.ndarray, to_home_s: np.ndarray, between_s: np.ndarray,
                  hover_s: float, budget_s: float) -> list[tuple[int, int]]:
    """Optimal split (Beasley's route-first, cluster-second DP) of visits 0..n-1, in order, into
    consecutive [start, stop) sorties minimising total time with every sortie <= ``budget_s``
    (pass ``usable_s(battery_s, reserve)``; the times should be flown times, take-off and landing
    in the home legs, e.g. ``MultirotorTravel.travel_s``).

    from_home_s / to_home_s : (n,) home -> visit i, visit i -> home
    between_s               : (n-1,) visit i -> visit i+1
    """
    if n == 0:
        return []
    alone = from_home_s + hover_s + to_home_s
    if np.any(alone > budget_s):
        i = int(np.argmax(alone > budget_s))
        raise StageError(f"viewpoint {i} alone needs {alone[i]:.0f} s from home and back, "
                         f"more than the usable {budget_s:g} s of a battery")
    prefix = np.concatenate([[0.0], np.cumsum(between_s)])
    best = np.full(n + 1, np.inf)
    best[0] = 0.0
    cut = np.zeros(n + 1, int)
    for stop in range(1, n + 1):
        for start in range(stop - 1, -1, -1):
            inner = prefix[stop - 1] - prefix[start] + hover_s * (stop - start)
            if inner > budget_s:
                break
            t = from_home_s[start] + inner + to_home_s[stop - 1]
            if t <= budget_s and best[start] + t < best[stop]:
                best[stop], cut[stop] = best[start] + t, start
    if not np.isfinite(best[n]):  # unreachable: single visits always fit
        raise StageError(f"no split of the tour fits the usable {budget_s:g} s of a battery")
    out, stop = [], n
    while stop > 0:
        out.append((int(cut[stop]), stop))
        stop = int(cut[stop])
    return out[::-1]
