"""Measure how far LP connectivity cuts lift the connected-cover bound of missions 14/15 (issue 15).

The cover LP is solved, then rooted node-separator cuts are added while any is violated: with
root variables y (sum y = 1, y <= x, roots only among the viewers of the rarest patches), for a
chosen v every set S holding v needs  x_v <= y(S) + x(C)  where C separates S from the other
roots (each is a min cut of a node-split max-flow with capacities x*, y*). Every connected cover
satisfies them, so the LP value after the rounds is a valid lower bound for `connected-ilp`;
its rise per round is what decides whether a cut formulation can close the gap to the best
known connected cover in seconds. Raw record: tools/results/viewplan/connected_bound.json.

    python tools/bench_connected_bound.py [--time-s 120] [missions...]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import highspy
import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order, maximum_flow

ROOT = Path(__file__).resolve().parents[1]
MISSIONS = [ROOT / "missions/15_footprint_connected_ilp.toml", ROOT / "missions/14_footprint_connected_reconstruction.toml"]
SCALE = 10**6
"""Flow capacities are x*, y* scaled to integers (scipy's max flow takes integers)."""


def cover_problem(path: Path):
    """The mission's CoverProblem as the pipeline builds it (stops before its solver runs)."""
    from vcpp import pipeline
    from vcpp.model.mission import load_mission
    from vcpp.plugins import load_plugins

    mission = load_mission(path)
    stages = pipeline.build_stages(mission, load_plugins())
    ctx = pipeline.context(mission)
    grabbed = {}

    class Grabbed(Exception):
        pass

    def grab(problem, _ctx):
        grabbed["problem"] = problem
        raise Grabbed

    stages["solver"].solve = grab
    try:
        pipeline.view_plan(mission, stages, pipeline.build_scene(mission, stages, ctx), ctx, pipeline.Timer())
    except Grabbed:
        pass
    return mission, grabbed["problem"]


def separate(adj: sp.csr_matrix, xs: np.ndarray, ys: np.ndarray, eps: float = 1e-3) -> list:
    """(v, C, R) per violated cut x_v <= x(C) + y(R): node-split graph, i_in = i, i_out = n + i,
    source 2n feeding each i_in with y_i; v's own node arc is not on any path to v_in."""
    n = len(xs)
    a = sp.coo_matrix(adj)
    rows = np.concatenate([np.arange(n), n + a.row, np.full(n, 2 * n)])
    cols = np.concatenate([n + np.arange(n), a.col, np.arange(n)])
    capx = np.round(np.clip(xs, 0, 1) * SCALE).astype(np.int64)
    capy = np.round(np.clip(ys, 0, 1) * SCALE).astype(np.int64)
    data = np.concatenate([capx, np.full(len(a.row), 20 * SCALE), capy]).astype(np.int32)
    g = sp.csr_matrix((data, (rows, cols)), shape=(2 * n + 1, 2 * n + 1))
    cuts = []
    for v in np.argsort(-xs):
        if xs[v] < 0.05:
            break
        res = maximum_flow(g, 2 * n, int(v))
        if res.flow_value >= capx[v] - eps * SCALE:
            continue
        resid = sp.csr_matrix(g - res.flow)
        resid.data = (resid.data > 0).astype(np.int8)
        resid.eliminate_zeros()
        side = np.zeros(2 * n + 1, bool)
        side[breadth_first_order(resid, 2 * n, directed=True, return_predecessors=False)] = True
        cuts.append((int(v), np.flatnonzero(side[:n] & ~side[n:2 * n]), np.flatnonzero(~side[:n])))
    return cuts


def lp_bound_rounds(problem, distance_m: float, min_shared: int, time_s: float) -> dict:
    from vcpp_viewplan.adjacency import adjacency
    from vcpp_viewplan.cover import CoverTarget, as_csr, greedy
    from vcpp_viewplan.highs_cover import cover_model, new_highs, run_mip

    vis = as_csr(problem.visibility)
    target = CoverTarget.of(vis, problem.requirement)
    n = vis.shape[0]
    adj = adjacency(problem.candidates.positions_m, vis, distance_m, min_shared)
    plain = run_mip(cover_model(vis, target), n, None, 60.0)
    lp = cover_model(vis, target)
    h = new_highs()
    h.setOptionValue("threads", 1)
    h.setOptionValue("solve_relaxation", True)
    h.passModel(lp)
    yc = lp.num_col_ + np.arange(n)
    h.addVars(n, np.zeros(n), np.ones(n))
    missable = int(target.seeable.sum() - target.needed)  # a connected cover sees one of these
    seen = np.asarray(vis.sum(axis=0)).ravel().astype(float)
    seen[~target.seeable] = np.inf
    rare = np.argsort(seen, kind="stable")[:missable + 1]
    allowed = np.asarray(vis[:, rare].sum(axis=1)).ravel() > 0
    off = np.flatnonzero(~allowed)
    h.changeColsBounds(len(off), yc[off].astype(np.int32), np.zeros(len(off)), np.zeros(len(off)))
    for i in np.flatnonzero(allowed):
        h.addRow(-highspy.kHighsInf, 0.0, 2, np.array([yc[i], i], np.int32), np.array([1.0, -1.0]))
    h.addRow(1.0, 1.0, n, yc.astype(np.int32), np.ones(n))
    start, trace, n_cuts = time.perf_counter(), [], 0
    while time.perf_counter() - start < time_s:
        h.run()
        sol = np.asarray(h.getSolution().col_value)
        value = float(h.getInfo().objective_function_value)
        cuts = separate(adj, sol[:n], sol[yc])
        trace.append({"round": len(trace), "lp": value, "new_cuts": len(cuts), "t_s": time.perf_counter() - start})
        if not cuts:
            break
        for v, c, r in cuts:
            idx = np.concatenate([c, yc[r], [v]]).astype(np.int32)
            h.addRow(0.0, highspy.kHighsInf, len(idx), idx, np.r_[np.ones(len(idx) - 1), -1.0])
        n_cuts += len(cuts)
    return {"candidates": n, "adjacency_edges": int(adj.nnz // 2), "roots_allowed": int(allowed.sum()),
            "greedy_plain_cover": int(len(greedy(vis, target))), "plain_cover_optimum": int(len(plain.chosen)),
            "plain_cover_status": plain.status, "lp_first": trace[0]["lp"], "lp_last": trace[-1]["lp"],
            "rounds": len(trace), "cuts": n_cuts, "closed": not trace[-1]["new_cuts"], "trace": trace}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("missions", nargs="*", type=Path, default=MISSIONS)
    ap.add_argument("--time-s", type=float, default=120.0, help="cut rounds per mission (wall s)")
    ap.add_argument("--json", type=Path, default=ROOT / "tools/results/viewplan/connected_bound.json")
    args = ap.parse_args(argv)
    import os

    from vcpp_viewplan.connected_ilp import ConnectedIlpSolver
    from vcpp.stages.base import StageContext

    out = []
    for path in args.missions:
        mission, problem = cover_problem(path)
        spec = mission.stages["solver"].options
        d_m, lam = float(spec.get("distance_m", 10.0)), int(spec.get("min_shared", 5))
        rec = {"mission": path.name, "distance_m": d_m, "min_shared": lam, "load_1min": os.getloadavg()[0]}
        rec |= lp_bound_rounds(problem, d_m, lam, args.time_s)
        sel = ConnectedIlpSolver(ConnectedIlpSolver.Options(distance_m=d_m, min_shared=lam, time_limit_s=20.0)).solve(
            problem, StageContext(mission_dir=mission.directory, rng=np.random.default_rng(mission.seed)))
        rec["connected_ilp_20s"] = {"n": int(len(sel.chosen)), "status": sel.status, "lower_bound": sel.lower_bound,
                                    "warm_start_n": sel.info["warm_start_n"], "rounds": sel.info["rounds"]}
        print(json.dumps({k: v for k, v in rec.items() if k != "trace"}), flush=True)
        out.append(rec)
    args.json.write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
