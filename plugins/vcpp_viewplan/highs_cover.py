"""The min-cardinality partial multi-cover as a HiGHS MIP, solved under a wall-clock guard."""

from __future__ import annotations

import os
import sys
import threading
import time
from dataclasses import dataclass, field

import highspy
import numpy as np
import scipy.sparse as sp

from vcpp.progress import current

from vcpp_algorithms.multicover import CoverTarget

GRACE_S = 2.0
"""Extra wall time HiGHS gets to stop after an interrupt before its thread is abandoned."""

_ABANDONED: list = []
"""Solves that ignored the limit, kept referenced so they are not destroyed while running."""


@dataclass
class MipOutcome:
    """What one guarded HiGHS run found: the best cover seen (never worse than the warm start),
    HiGHS's proved lower bound, and how it ended."""

    chosen: np.ndarray
    lower_bound: float
    status: str  # "optimal" | "feasible" | "timeout"
    model_status: str
    elapsed_s: float
    improvements: int = 0
    abandoned: bool = False
    info: dict = field(default_factory=dict)


def cover_model(vis: sp.csr_matrix, target: CoverTarget, extra_rows=()) -> highspy.HighsLp:
    """x_i (candidates) binary, cost 1. Full cover: A_S^T x >= gamma on seeable patches S.
    Partial cover: indicator y_j per seeable patch, A_S^T x - gamma y >= 0 and sum y >= needed.
    ``extra_rows``: (coefficients dict{col: value}, lower) rows over x, e.g. connectivity cuts."""
    n = vis.shape[0]
    seeable = np.flatnonzero(target.seeable)
    a = vis[:, seeable].T.tocsc().astype(float)  # (|S|, n)
    partial = target.needed < len(seeable)
    blocks = [a]
    n_cols = n
    row_lower = [np.full(len(seeable), 0.0 if partial else float(target.gamma))]
    if partial:
        blocks = [sp.hstack([a, -target.gamma * sp.identity(len(seeable), format="csc")])]
        blocks.append(sp.hstack([sp.csc_matrix((1, n)), sp.csc_matrix(np.ones((1, len(seeable))))]))
        row_lower.append(np.array([float(target.needed)]))
        n_cols = n + len(seeable)
    if extra_rows:
        r = np.concatenate([np.full(len(c), i) for i, (c, _) in enumerate(extra_rows)])
        c = np.concatenate([np.fromiter(c.keys(), int, len(c)) for c, _ in extra_rows])
        v = np.concatenate([np.fromiter(c.values(), float, len(c)) for c, _ in extra_rows])
        blocks.append(sp.csc_matrix((v, (r, c)), shape=(len(extra_rows), n_cols)))
        row_lower.append(np.array([float(lo) for _, lo in extra_rows]))
    m = sp.vstack(blocks).tocsc()
    m.sort_indices()
    lp = highspy.HighsLp()
    lp.num_col_, lp.num_row_ = n_cols, m.shape[0]
    lp.col_cost_ = np.concatenate([np.ones(n), np.zeros(n_cols - n)])
    lp.col_lower_ = np.zeros(n_cols)
    lp.col_upper_ = np.ones(n_cols)
    lp.row_lower_ = np.concatenate(row_lower)
    lp.row_upper_ = np.full(m.shape[0], highspy.kHighsInf)
    lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    lp.a_matrix_.start_ = m.indptr.astype(np.int32)
    lp.a_matrix_.index_ = m.indices.astype(np.int32)
    lp.a_matrix_.value_ = m.data.astype(float)
    lp.integrality_ = [highspy.HighsVarType.kInteger] * n_cols
    return lp


_BANNER_SILENCED = False


def new_highs() -> highspy.Highs:
    """A quiet HiGHS instance. The library prints its banner to the C stdout on the first
    construction in a process, whatever its options, so that one is built with fd 1 on /dev/null."""
    global _BANNER_SILENCED
    if _BANNER_SILENCED:
        h = highspy.Highs()
    else:
        sys.stdout.flush()
        saved = os.dup(1)
        try:
            with open(os.devnull, "w") as null:
                os.dup2(null.fileno(), 1)
                h = highspy.Highs()
        finally:
            os.dup2(saved, 1)
            os.close(saved)
        _BANNER_SILENCED = True
    h.setOptionValue("output_flag", False)
    return h


LP_METHOD = "choose"
"""HiGHS's LP method for the relaxation (its default: dual simplex here). Measured after
cover_reduce on five Table 3.3 dilation instances (load ~9-10): simplex 4.9 / 1.4 / 2.7 / 4.3 /
7.2 s, interior point with crossover 3.9 / 2.6 / 2.5 / 8.2 / 3.0 s: neither is the faster."""


def lp_relaxation(lp: highspy.HighsLp, time_limit_s: float) -> tuple[float | None, np.ndarray | None, np.ndarray | None]:
    """(optimum, column values, row duals) of the LP relaxation (x in [0, 1]); (None, None, None)
    when it does not finish in time."""
    h = new_highs()
    h.setOptionValue("time_limit", float(time_limit_s))
    h.setOptionValue("threads", 1)
    h.setOptionValue("solve_relaxation", True)
    h.setOptionValue("solver", LP_METHOD)
    h.passModel(lp)
    h.run()
    if h.modelStatusToString(h.getModelStatus()) != "Optimal":
        return None, None, None
    sol = h.getSolution()
    return float(h.getInfo().objective_function_value), np.asarray(sol.col_value), np.asarray(sol.row_dual)


def run_mip(lp, n_x: int, warm: np.ndarray | None, time_limit_s: float, ipm_root: bool = False,
            threads: int = 1) -> MipOutcome:
    """One guarded HiGHS solve (presolve on unless ``warm`` is given)."""
    return _run(lp, n_x, warm, time_limit_s, ipm_root, threads)[0]


def _wait_showing_progress(thread, start: float, wait_s: float, state: dict, lock) -> None:
    """Join the solve thread, showing elapsed time, best cover and bound while it runs."""
    with current().bar(round(wait_s, 1), "ilp (HiGHS)", unit="s") as bar:
        done = 0.0
        while thread.is_alive() and done < wait_s:
            thread.join(timeout=min(0.5, wait_s - done))
            now = round(time.perf_counter() - start, 1)
            with lock:
                figures = {"best": state["n"], "bound": max(0, int(np.ceil(state["bound"] - 1e-6)))}
            bar.update(max(now - done, 0.0), **figures)
            done = max(now, done)


def _run(lp, n_x: int, warm: np.ndarray | None, time_limit_s: float, ipm_root: bool, threads: int,
         ) -> tuple[MipOutcome, float]:
    """One guarded HiGHS solve: (outcome, the objective HiGHS reports for its incumbent)."""
    h = new_highs()
    h.setOptionValue("time_limit", float(time_limit_s))
    h.setOptionValue("mip_rel_gap", 0.0)
    h.setOptionValue("mip_abs_gap", 1.0 - 1e-6)  # integer objective: gap < 1 proves optimality
    h.setOptionValue("threads", int(threads))
    h.setOptionValue("random_seed", 0)
    if ipm_root:
        h.setOptionValue("mip_lp_solver", "ipm")
    h.passModel(lp)
    if warm is not None:
        h.setOptionValue("presolve", "off")
        h.setSolution(len(warm), np.arange(len(warm), dtype=np.int32), np.asarray(warm, float))
    empty = np.zeros(n_x, bool)
    state = {"x": warm[:n_x] > 0.5 if warm is not None else empty, "bound": 0.0, "improvements": 0}
    state["n"] = int(state["x"].sum()) if warm is not None else np.inf
    start = time.perf_counter()
    deadline = start + time_limit_s
    lock = threading.Lock()

    def on_improve(e):
        sol = np.asarray(e.data_out.mip_solution)[:n_x] > 0.5
        with lock:  # judge by the vector itself (HiGHS 1.16 misreports some warm-started objectives)
            if sol.sum() < state["n"]:
                state.update(x=sol, n=int(sol.sum()), improvements=state["improvements"] + 1)
            state["bound"] = max(state["bound"], float(e.data_out.mip_dual_bound))

    def on_interrupt(e):
        if time.perf_counter() > deadline:
            e.interrupt()

    h.cbMipImprovingSolution += on_improve
    for cb in (h.cbMipInterrupt, h.cbIpmInterrupt, h.cbSimplexInterrupt):
        cb += on_interrupt
    # our own thread around the blocking run(): highspy's startSolve() uses a lock that a solve
    # left running makes every later Highs object refuse ("Solver is already running")
    thread = threading.Thread(target=h.run, daemon=True)
    thread.start()
    _wait_showing_progress(thread, start, time_limit_s + 2 * GRACE_S, state, lock)
    elapsed = time.perf_counter() - start
    if thread.is_alive():  # HiGHS ignored every interrupt: keep what the callbacks saw
        _ABANDONED.append((h, thread))  # the object must outlive its running solve
        with lock:
            bound = float(np.ceil(state["bound"] - 1e-6))
            return MipOutcome(chosen=np.flatnonzero(state["x"]), lower_bound=bound, status="timeout",
                              model_status="abandoned", elapsed_s=elapsed,
                              improvements=state["improvements"], abandoned=True), np.inf
    model_status = h.modelStatusToString(h.getModelStatus())
    info = h.getInfo()
    with lock:
        best = state["x"]
        bound = max(state["bound"], float(info.mip_dual_bound) if np.isfinite(info.mip_dual_bound) else 0.0)
    reported = float(info.objective_function_value) if info.primal_solution_status == 2 else np.inf
    if info.primal_solution_status == 2:
        x = np.asarray(h.getSolution().col_value)[:n_x] > 0.5
        if not best.any() or x.sum() <= best.sum():
            best = x
    bound = float(np.ceil(bound - 1e-6))
    limited = any(w in model_status.lower() for w in ("limit", "interrupt"))
    status = "optimal" if model_status == "Optimal" and best.sum() <= bound else \
        ("timeout" if limited else "feasible")
    outcome = MipOutcome(chosen=np.flatnonzero(best), lower_bound=min(bound, float(best.sum())) if best.any() else bound,
                         status=status, model_status=model_status, elapsed_s=elapsed,
                         improvements=state["improvements"], info={"mip_nodes": int(info.mip_node_count)})
    return outcome, reported
