"""Benchmark: the structure of the thesis's view-planning experiments (Tables 3.3, 3.4, 5.2, Fig. 4.9).

Every scene is built from the installed stages looked up by name (targets box/boxes/mesh/osm,
patcher uniform, visibility pinhole, platform multirotor). For each cell, seed and sampler it
samples candidates (with the sampler's refinement rounds, solved by greedy as in the thesis),
computes the visibility, then runs every solver on the same candidates and records n_res, the
coverage ratio delta, the time of each stage and the ILP's proved lower bound, so that every
method's gap to optimal on that candidate set is visible.

    python tools/bench_viewplan.py --quick                 # a few minutes
    python tools/bench_viewplan.py --seeds 10 --json out.json --markdown out.md
    python tools/bench_viewplan.py --tables 3.3 --seeds 3
    python tools/bench_viewplan.py --tables 4.9 --json tools/results/viewplan/fig_4_9_sweep.jsonl --resume
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from vcpp import testing
from vcpp.model.camera import Camera
from vcpp.model.plan import Coverage
from vcpp.model.requirement import Requirement
from vcpp.model.viewpoints import Viewpoints
from vcpp.plugins import load_plugins
from vcpp.stages import CoverProblem, PatchProblem, SamplingProblem, visibility_matrix

ROOT = Path(__file__).resolve().parents[1]
DATA = Path(os.environ.get("VCPP_DATA", ROOT.parent / "shared" / "data"))  # a worktree sets it
BUNNY = DATA / "meshes" / "bunny_3k_derived.ply"
FOOTPRINTS = ROOT / "missions" / "14_footprints.geojson"
PLUGINS = load_plugins()

TOWER = [{"size_m": [85, 100, 30]}, {"size_m": [50, 60, 150], "base_z_m": 30}]
BUILDING_SETS = {  # bounding boxes as in thesis Fig. 4.8 (our own shapes of that size)
    "set1 64x79x13": [{"size_m": [64, 20, 13], "center_xy_m": [0, 29.5]},
                      {"size_m": [20, 59, 10], "center_xy_m": [-22, -10]},
                      {"size_m": [24, 24, 8], "center_xy_m": [18, -20]}],
    "set2 106x71x15": [{"size_m": [106, 18, 15], "center_xy_m": [0, 26.5]},
                       {"size_m": [18, 53, 15], "center_xy_m": [-44, -9]},
                       {"size_m": [18, 53, 12], "center_xy_m": [44, -9]}],
    "set3 85x79x14": [{"size_m": [85, 16, 14], "center_xy_m": [0, 31.5]},
                      {"size_m": [85, 16, 14], "center_xy_m": [0, -31.5]},
                      {"size_m": [16, 47, 14], "center_xy_m": [-34.5, 0]},
                      {"size_m": [16, 47, 10], "center_xy_m": [34.5, 0]}],
    "set4 85x100x180": TOWER,
}


# -- scenes and cameras -----------------------------------------------------------------------------

def stage(kind: str, name: str, options: dict):
    return testing.instantiate(PLUGINS.registries[kind].get(name), options)


def build(target: str, options: dict, patches: int):
    ctx = testing.context(0, mission_dir=ROOT / "missions")
    scene = stage("targets", target, options).build(ctx)
    pts = stage("patchers", "uniform", {"target_patches": patches}).patch(PatchProblem(scene=scene), ctx)
    return scene, pts


def camera_35mm(focal_mm, depth, incidence_deg, size=(3000, 2000)):
    return Camera.from_35mm(width_px=size[0], height_px=size[1], focal_35mm_mm=focal_mm,
                            depth_min_m=depth[0], depth_max_m=depth[1],
                            max_incidence_rad=math.radians(incidence_deg))


def camera_k(incidence_deg, depth):
    return Camera(width_px=4000, height_px=3000, fx_px=2337.76, fy_px=2346.33, cx_px=1991.83,
                  cy_px=1466.06, depth_min_m=depth[0], depth_max_m=depth[1],
                  max_incidence_rad=math.radians(incidence_deg))


# -- one run: sample (with rounds), visibility, every solver ------------------------------------------

def run_cell(scene, patches, camera, req, sampler, solver_specs, platform_opts, seed, cache=None):
    """One seed of one cell. ``sampler``: a sampler stage, or a (name, options) spec; an instance
    reused across seeds keeps its seed-independent voxel grids and medial object. ``cache``: an
    .npz path holding this run's candidates and visibility (written on the first run, read after,
    so that solvers can be re-run on the very same instances)."""
    if cache is not None and Path(cache).exists():
        cands, vis, t_sample, t_vis = load_instance(cache)
    else:
        cands, vis, t_sample, t_vis = sample_instance(scene, patches, camera, req, sampler, platform_opts, seed)
        if cache is not None:
            save_instance(cache, cands, vis, t_sample, t_vis)
    out = {"candidates": len(cands), "sampler_s": t_sample, "visibility_s": t_vis, "load_start": os.getloadavg()[0],
           "seeable": float(Coverage.of(vis, np.arange(len(cands)), req).covered_ratio), "solvers": {}}
    for label, (sname, sopts) in solver_specs.items():
        t, cpu = time.perf_counter(), time.process_time()
        sel = stage("solvers", sname, sopts).solve(
            CoverProblem(visibility=vis, requirement=req, candidates=cands), testing.context(seed))
        cov = Coverage.of(vis, sel.chosen, req)
        out["solvers"][label] = {
            "n": len(sel.chosen), "delta": cov.covered_ratio, "met": bool(cov.met),
            "status": sel.status, "lb": sel.lower_bound, "time_s": time.perf_counter() - t,
            "cpu_s": time.process_time() - cpu, "load_1min": os.getloadavg()[0],
            "components": sel.info.get("components"), "limit_s": sopts.get("time_limit_s"),
            **{k: sel.info[k] for k in INFO_KEYS if k in sel.info}}
    out["load_end"] = os.getloadavg()[0]
    return out


INFO_KEYS = ("lp_value", "heuristic_n", "reduced_to", "ended", "rounds")
"""Solver info fields kept in the records (the ILP's LP value, its heuristic's cover, ...)."""


def sample_instance(scene, patches, camera, req, sampler, platform_opts, seed):
    """(candidates, visibility, sampler s, visibility s): the sampler's refinement rounds, each
    solved by greedy as in the thesis."""
    platform = stage("platforms", "multirotor", platform_opts)
    problem = SamplingProblem(scene=scene, patches=patches, camera=camera, requirement=req,
                              admissible=lambda p: platform.admissible(scene, p))
    if isinstance(sampler, tuple):
        sampler = stage("samplers", *sampler)
    vism = stage("visibility_models", "pinhole", {})
    greedy = stage("solvers", "greedy", {})
    ctx = testing.context(seed)
    parts, rows, t_sample, t_vis = [], [], 0.0, 0.0
    for r in range(int(getattr(sampler.options, "rounds", 1))):
        t = time.perf_counter()
        new = sampler.sample(problem, ctx)
        t_sample += time.perf_counter() - t
        t = time.perf_counter()
        rows.append(visibility_matrix(vism, scene, patches, camera, new, ctx))
        t_vis += time.perf_counter() - t
        parts.append(new)
        cands, vis = Viewpoints.concat(parts), sp.vstack(rows, format="csr").astype(bool)
        sel = greedy.solve(CoverProblem(visibility=vis, requirement=req, candidates=cands), ctx)
        short = ~Coverage.of(vis, sel.chosen, req).covered
        if not short.any():
            break
        problem = dataclasses.replace(problem, focus=short.astype(float), round_index=r + 1)
    return cands, vis, t_sample, t_vis


def save_instance(path, cands, vis, t_sample, t_vis) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    vis = sp.csr_matrix(vis)
    tmp = path.with_name(f".{path.stem}.tmp.npz")
    np.savez_compressed(tmp, positions_m=cands.positions_m, rotations=cands.rotations, indptr=vis.indptr,
                        indices=vis.indices, shape=np.array(vis.shape), seconds=np.array([t_sample, t_vis]))
    tmp.replace(path)  # all or nothing


def load_instance(path):
    z = np.load(path)
    vis = sp.csr_matrix((np.ones(len(z["indices"]), bool), z["indices"], z["indptr"]), shape=tuple(z["shape"]))
    cands = Viewpoints(positions_m=z["positions_m"], rotations=z["rotations"])
    return cands, vis, float(z["seconds"][0]), float(z["seconds"][1])


# -- the four experiments ---------------------------------------------------------------------------

def cells(table: str, quick: bool):
    """(cell label, scene, patches, camera, requirement, samplers, solvers, platform options)."""
    n_cand = 1200 if quick else 2400
    # the thesis's 2,000 x 240 GA costs minutes per solve here (2 shared cores): smaller, with a stall stop
    rk = ("rkga", {"population": 200, "generations": 40, "stall_generations": 15})
    dil = {"count": n_cand, "refine_count": n_cand // 4, "rounds": 3}
    if table == "3.3":
        scene, pts = build("boxes", {"boxes": TOWER}, 1500 if quick else 3000)
        plat = {"clearance_m": 1.0, "min_altitude_m": 1.0, "max_altitude_m": 400.0}
        for depth, inc in [(50, 90), (50, 80), (100, 90), (100, 80)]:
            samplers = {"dilation": ("dilation", dil), "offset": ("offset", {}),
                        "sphere": ("sphere", {"count": n_cand})}
            yield (f"({depth}, {inc})", scene, pts, camera_35mm(20, (1.0, depth), inc),
                   Requirement(multiplicity=1, ratio=1.0), samplers, {"greedy": ("greedy", {}), "rkga": rk}, plat)
    elif table == "3.4":
        scale = [1.12 / 0.15565, 1.37 / 0.12039, 1.68 / 0.15328]  # bunny rotated upright -> thesis bbox
        scene, pts = build("mesh", {"file": str(BUNNY), "rotate_deg": [90.0, 0.0, 0.0], "scale": scale},
                           1500 if quick else 3000)
        plat = {"clearance_m": 0.3, "min_altitude_m": 0.2, "max_altitude_m": 20.0}
        for inc in (80, 70):
            samplers = {"dilation": ("dilation", dil), "offset": ("offset", {}),
                        "sphere": ("sphere", {"count": n_cand})}
            yield (f"(5, {inc})", scene, pts, camera_35mm(30, (0.5, 5.0), inc),
                   Requirement(multiplicity=2, ratio=1.0), samplers, {"greedy": ("greedy", {}), "rkga": rk}, plat)
    elif table == "4.9":
        plat = {"clearance_m": 1.0, "min_altitude_m": 1.0, "max_altitude_m": 400.0}
        # the thesis's x axis is the number of sampled candidates: a sweep at both depths
        grid = [(30, 600), (30, 1200)] if quick else [(d, n) for d in (30, 50) for n in FIG_4_9_COUNTS]
        scenes = {label: build("boxes", {"boxes": boxes}, 1200 if quick else 2500)
                  for label, boxes in BUILDING_SETS.items()}
        for depth, count in grid:  # every set early, so a cut-short run still covers all four
            for label, (scene, pts) in scenes.items():
                samplers = {"medial": ("medial", {"count": count}),
                            "dilation": ("dilation", {"count": count}),
                            "offset": ("offset", {"max_candidates": count})}
                yield (f"{label} fod {depth} n {count}", scene, pts, camera_35mm(20, (1.0, depth), 80),
                       Requirement(multiplicity=1, ratio=0.99), samplers,
                       {"greedy": ("greedy", {}), "rkga": rk}, plat)
    elif table == "5.2":
        plat = {"clearance_m": 1.0, "min_altitude_m": 10.0, "max_altitude_m": 120.0}
        conn = {"distance_m": 10.0, "min_shared": 5}
        for building in ("u-block", "l-block"):
            scene, pts = build("osm", {"file": str(FOOTPRINTS), "targets": [building], "obstacle_margin_m": 0.0},
                               700 if quick else 1200)
            for gamma in (2, 3, 4):
                # candidates within 20 m (camera depth 50 m): with D_th = 10 m a 50 m shell is too
                # sparse to stay connected at ~3,000 candidates
                samplers = {"dilation": ("dilation", {"count": 1500 if quick else 2900, "depth_max_m": 20.0})}
                yield (f"{building} gamma {gamma}", scene, pts, camera_k(75, (1.0, 50.0)),
                       Requirement(multiplicity=gamma, ratio=0.995), samplers,
                       {"connected-greedy": ("connected-greedy", conn),
                        "connected-ilp": ("connected-ilp", {**conn, "time_limit_s": 5.0 if quick else CONNECTED_ILP_S}),
                        "greedy": ("greedy", {})}, plat)
    else:
        raise SystemExit(f"unknown table {table!r} (3.3, 3.4, 4.9, 5.2)")


FIG_4_9_COUNTS = (500, 1000, 2000)
"""Candidate counts of the Fig. 4.9 sweep (at depth 30 and 50 m)."""

ILP_TIME_S = {"4.9": 5.0}
"""ILP time limit per table when --ilp-time is not given (others: 30 s, --quick 5 s): Fig. 4.9's
sweep has 24 cells x 3 samplers x 10 seeds."""


CONNECTED_ILP_S = 30.0
"""Time limit of `connected-ilp` in Table 5.2's cells (``--connected-ilp-time`` overrides)."""

LP_ROUND_S = 10.0
"""Time limit of the `lp-round` heuristic in every cell."""


FAST_CELLS_S = {("3.3", "(50, 90)", "dilation"): 10.0, ("3.3", "(50, 80)", "dilation"): 10.0,
                ("3.3", "(100, 80)", "dilation"): 10.0}
"""ILP time limit on the three cells where #15 asks for a near-optimal cover within 10 s."""

OFFLINE_S = 240.0
"""Time limit of the offline `ilp-offline` runs (``--offline``): a proof of the optimum (or a better
bound) for the runs the timed solvers left unproved; its cover is never counted as a vcpp cover."""

OFFLINE_HEURISTIC_SHARE = 0.15
"""Share of OFFLINE_S for the offline ILP's lp-round (the rest proves: on Table 3.3's (50, 90)
dilation instance the row-generation MIP needed 178 s)."""

OFFLINE = ("ilp-offline",)
"""Solver labels whose covers are bounds evidence only (longer than the per-instance budget)."""


def run_table(table, seeds, quick, ilp_time, log, done=frozenset(), instances_dir=None, solvers_only=None,
              offline=None, only_cells=None):
    """Seed-major: every cell and sampler gets seed 0 before any gets seed 1, so a run cut short
    still covers the whole design. Sampler instances persist across seeds (their voxel grids and
    medial object do not depend on the seed; results are the same as with fresh instances)."""
    results = []
    grid = list(cells(table, quick))
    instances = {}
    for seed in (range(seeds) if isinstance(seeds, int) else seeds):
        for label, scene, pts, cam, req, samplers, solvers, plat in grid:
            with_ilp = {**solvers, "lp-round": ("lp-round", {"time_limit_s": LP_ROUND_S}),
                        "ilp": ("ilp", {"time_limit_s": ilp_time}),
                        "ilp-offline": ("ilp", {"time_limit_s": OFFLINE_S, "heuristic_share": OFFLINE_HEURISTIC_SHARE})}
            for sname, (kind, opts) in samplers.items():
                if (table, label, sname, seed) in done:
                    continue
                if offline is not None and (table, label, sname, seed) not in offline:
                    continue
                if only_cells is not None and f"{table} {label} {sname}" not in only_cells:
                    continue
                limit = ilp_time if quick else min(ilp_time, FAST_CELLS_S.get((table, label, sname), ilp_time))
                with_ilp["ilp"] = ("ilp", {"time_limit_s": limit})
                if (label, sname) not in instances:
                    instances[label, sname] = stage("samplers", kind, opts)
                specs = with_ilp if solvers_only is None else {k: v for k, v in with_ilp.items() if k in solvers_only}
                cache = None if instances_dir is None else Path(instances_dir) / instance_name(table, label, sname, seed, quick)
                r = run_cell(scene, pts, cam, req, instances[label, sname], specs, plat, seed, cache)
                r.update(table=table, cell=label, sampler=sname, seed=seed, patches=len(pts), ilp_limit_s=limit)
                results.append(r)
                log.write(json.dumps(r) + "\n")
                log.flush()
                brief = " ".join(f"{k}={v['n']}{'' if v['met'] else '!'}" for k, v in r["solvers"].items())
                print(f"[{table}] {label} {sname} seed {seed}: {r['candidates']} cands, {brief}",
                      file=sys.stderr, flush=True)
    return results


def read_records(path: Path) -> list[dict]:
    return [json.loads(line) for line in Path(path).read_text().splitlines() if line.strip()]


def merge_records(files: list[list[dict]]) -> list[dict]:
    """One run per (table, cell, sampler, seed): the first file's fields (``ilp_limit_s`` from the
    file that ran ``ilp``), every file's solvers (a later file's solver of the same name replaces
    an earlier one); in the first file's order."""
    merged: dict = {}
    for records in files:
        for r in records:
            key = (r["table"], r["cell"], r["sampler"], r["seed"])
            if key in merged:
                merged[key]["solvers"].update(r["solvers"])
                if "ilp" in r["solvers"]:  # the ILP limit of the pass that ran the ILP
                    merged[key]["ilp_limit_s"] = r.get("ilp_limit_s")
                merged[key].setdefault("loads", []).append([r.get("load_start"), r.get("load_end")])
            else:
                merged[key] = {**r, "solvers": dict(r["solvers"])}
    return list(merged.values())


def unproved(records: list[dict]) -> set:
    """Keys of the runs whose best timed cover no timed solver proved optimal."""
    out = set()
    for r in records:
        solvers = [k for k in r["solvers"] if not k.startswith("connected") and k not in OFFLINE]
        if r["table"] != "4.9" and not _run_optimum(r, solvers)["proved"]:
            out.add((r["table"], r["cell"], r["sampler"], r["seed"]))
    return out


def instance_name(table, cell, sampler, seed, quick) -> str:
    slug = "".join(ch if ch.isalnum() else "_" for ch in cell)
    return f"{'quick_' if quick else ''}{table}_{slug}_{sampler}_{seed}.npz"


# -- summary ----------------------------------------------------------------------------------------

def ms(values):
    v = np.asarray([x for x in values if x is not None], float)
    if len(v) == 0:
        return "-"
    return f"{v.mean():.1f} ± {v.std():.1f}" if len(v) > 1 else f"{v.mean():.1f}"


def summarise(results) -> str:
    """Markdown: per cell and sampler, mean ± std over seeds of n_res, delta, time, and each
    solver's gap to the best bound any solver proved on the same candidates (the ILP's, its LP's)."""
    lines = []
    for table in sorted({r["table"] for r in results}):
        rows = [r for r in results if r["table"] == table]
        if table == "4.9":  # one sweep per ILP limit (older records ran at 30 s and carry no limit)
            for limit in sorted({r.get("ilp_limit_s", 30.0) for r in rows}):
                lines += sweep_tables([r for r in rows if r.get("ilp_limit_s", 30.0) == limit])
            continue
        solvers = list(dict.fromkeys(s for r in rows for s in r["solvers"]))
        lines.append(f"\n#### {table} (up to {len({r['seed'] for r in rows})} seeds per cell, runs in brackets; "
                     f"{rows[0]['patches']} patches)\n")
        head = ["cell", "sampler", "candidates", "sampler s", "visibility s", "best lower bound"]
        head += [f"{s}: n_res / delta % / gap % / s" for s in solvers]
        lines.append("| " + " | ".join(head) + " |")
        lines.append("|" + "---|" * len(head))
        for cell in dict.fromkeys(r["cell"] for r in rows):
            for sampler in dict.fromkeys(r["sampler"] for r in rows if r["cell"] == cell):
                group = [r for r in rows if r["cell"] == cell and r["sampler"] == sampler]
                lbs = [_best_lb(g) for g in group]
                opt = sum(_run_optimum(g, solvers)["proved"] for g in group)
                row = [cell, f"{sampler} ({len(group)})", ms([g["candidates"] for g in group]),
                       ms([g["sampler_s"] for g in group]),
                       ms([g["visibility_s"] for g in group]), f"{ms(lbs)} ({opt}/{len(group)} proved)"]
                for s in solvers:
                    pairs = [(g["solvers"][s], g) for g in group if s in g["solvers"]]
                    sel = [v for v, _ in pairs]
                    ok = [_covers(v, g) for v, g in pairs]
                    row.append(f"{ms([v['n'] for v in sel])} / {ms([100 * v['delta'] for v in sel])}"
                               f"{'' if all(ok) else f' ({sum(ok)}/{len(sel)} met)'} / "
                               f"{_gaps([_gap(v, _best_lb(g)) if k else None for (v, g), k in zip(pairs, ok)], ok)} / "
                               f"{ms([v['time_s'] for v in sel])}")
                lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


# -- Fig. 4.9: a compact sweep table and the thesis's percentages ----------------------------------

SWEEP_SOLVERS = ("greedy", "rkga", "ilp")


def _sweep_key(cell: str) -> tuple:
    """'set1 64x79x13 fod 30 n 1000' -> (30, 1000, 'set1 64x79x13')."""
    head, _, rest = cell.partition(" fod ")
    depth, _, count = rest.partition(" n ")
    return int(depth), int(count), head


def _sweep_groups(rows) -> dict:
    """{(depth, count, set): {sampler: [runs]}} in (depth, count, set) order."""
    groups: dict = {}
    for r in sorted(rows, key=lambda r: (_sweep_key(r["cell"]), r["seed"])):
        groups.setdefault(_sweep_key(r["cell"]), {}).setdefault(r["sampler"], []).append(r)
    return groups


def _n_cell(group, solver) -> str:
    runs = [g["solvers"][solver] for g in group]
    met = sum(_covers(v, g) for v, g in zip(runs, group))
    return ms([v["n"] for v in runs]) + ("" if met == len(runs) else f" ({met}/{len(runs)} met)")


def sweep_tables(rows) -> list[str]:
    """Per (depth, count, set, sampler): n_res of greedy / rkga / ilp (mean ± std over seeds), the
    ILP lower bound, delta and seconds; then medial's % fewer viewpoints as the thesis counts them."""
    groups = _sweep_groups(rows)
    limit = rows[0].get("ilp_limit_s", 30.0)
    lines = [f"\n#### 4.9 (up to {len({r['seed'] for r in rows})} seeds per cell, runs in brackets; "
             f"{len(groups)} cells; ILP limit {limit:g} s)\n",
             "| fod m | candidates | set | sampler (runs) | greedy n | rkga n | ilp n | ILP lower bound (proved) "
             "| rkga delta % | s: sampler / rkga / ilp |", "|" + "---|" * 10]
    for (depth, count, label), by_sampler in groups.items():
        for sampler, group in by_sampler.items():
            lbs = [g["solvers"]["ilp"]["lb"] for g in group]
            proved = sum(g["solvers"]["ilp"]["lb"] is not None and g["solvers"]["ilp"]["n"] <= g["solvers"]["ilp"]["lb"]
                         for g in group)  # also a capped requirement's cover of every coverable patch
            secs = " / ".join(f"{np.median(v):.1f}" for v in (
                [g["sampler_s"] for g in group], [g["solvers"]["rkga"]["time_s"] for g in group],
                [g["solvers"]["ilp"]["time_s"] for g in group]))
            lines.append(f"| {depth} | {count} | {label} | {sampler} ({len(group)}) | "
                         + " | ".join(_n_cell(group, s) for s in SWEEP_SOLVERS)
                         + f" | {ms(lbs)} ({proved}/{len(group)}) | "
                         f"{ms([100 * g['solvers']['rkga']['delta'] for g in group])} | {secs} |")
    return lines + ["", *percent_fewer(groups)]


def _fewer(groups, other: str, solver: str, keys, met_only: bool) -> float | None:
    """Mean over cells of 100 (n_other - n_medial) / n_other, n = mean over seeds (thesis 4.3.2)."""
    values = []
    for key in keys:
        pair = [groups[key].get(s) for s in ("medial", other)]
        if not all(pair):
            continue
        if met_only and not all(g["solvers"][solver]["met"] for group in pair for g in group):
            continue
        mo, ot = (np.mean([g["solvers"][solver]["n"] for g in group]) for group in pair)
        values.append(100.0 * (ot - mo) / ot)
    return float(np.mean(values)) if values else None


def percent_fewer(groups) -> list[str]:
    """Medial's % fewer viewpoints than dilation and than offset: per set (mean over the depth x
    count cells), overall (mean over sets), and per (depth, count) point."""
    sets = list(dict.fromkeys(k[2] for k in groups))
    points = sorted({k[:2] for k in groups})
    rows = [(label, [k for k in groups if k[2] == label], False) for label in sets]
    overall = lambda keys: float(np.mean([v for v in keys if v is not None])) if any(v is not None for v in keys) else None
    fmt = lambda v: "-" if v is None else f"{v:.1f}"
    head = [f"{o} {s}" for o in ("dilation", "offset") for s in SWEEP_SOLVERS]
    lines = ["Medial's **% fewer viewpoints** (positive: medial needs fewer), mean over the (fod, count) "
             "cells of 100 (n_other - n_medial) / n_other with n the mean over seeds; overall = mean over "
             "the four sets (thesis: 16.0 % vs dilation, 39.7 % vs offset).\n",
             "| set | " + " | ".join(f"vs {h}" for h in head) + " |", "|" + "---|" * (len(head) + 1)]
    for label, keys, met in rows:
        lines.append(f"| {label} | " + " | ".join(
            fmt(_fewer(groups, o, s, keys, met)) for o in ("dilation", "offset") for s in SWEEP_SOLVERS) + " |")
    for title, met in (("**overall**", False), ("overall, cells where every run met 99 %", True)):
        lines.append(f"| {title} | " + " | ".join(fmt(overall(
            [_fewer(groups, o, s, [k for k in groups if k[2] == label], met) for label in sets]))
            for o in ("dilation", "offset") for s in SWEEP_SOLVERS) + " |")
    for depth, count in points:
        lines.append(f"| all sets, fod {depth} m, {count} candidates | " + " | ".join(fmt(overall(
            [_fewer(groups, o, s, [k for k in groups if k == (depth, count, label)], False) for label in sets]))
            for o in ("dilation", "offset") for s in SWEEP_SOLVERS) + " |")
    return lines


def _best_other(g):
    met = [v for k, v in g["solvers"].items() if k != "ilp" and _covers(v, g)]
    return min(met, key=lambda v: v["n"]) if met else None


def _covers(sel, run) -> bool:
    """Met the requirement, or (when too few patches are coverable) covered all coverable ones."""
    return sel["met"] or (sel["status"] == "infeasible" and sel["delta"] >= run["seeable"] - 1e-9)


def _gap(sel, lb):
    """Gap of a selection that meets the requirement to the ILP bound on the same candidates,
    100 (n - lb) / lb; None without a positive bound."""
    if sel is None or lb is None or lb <= 0:
        return None
    return 100.0 * (sel["n"] - lb) / lb


def _gaps(values, ok) -> str:
    """Mean ± std of the gaps, naming the met runs that had no bound (they are not averaged)."""
    missing = sum(1 for v, k in zip(values, ok) if k and v is None)
    return ms(values) + (f" ({missing} without bound)" if missing else "")


def _proved(sel) -> bool:
    """The cover reaches its own proved bound (also a capped requirement's cover)."""
    return sel["lb"] is not None and sel["lb"] > 0 and sel["n"] <= sel["lb"]


# -- excess over the proven optimum (or the best bound) -------------------------------------------

def optimum_table(results) -> str:
    """Per cell and sampler: the best cover any vcpp solver returned on each run against the best
    proved bound any of them reported (the optimum where the best cover reaches it). Excess %
    = 100 (n - b) / b with b the optimum if proved, else the best bound; mean over the runs
    that have a bound, the runs without one counted. Columns per solver: mean n and mean excess
    of that solver's cover over the same b."""
    lines = []
    for table in sorted({r["table"] for r in results} - {"4.9"}):
        rows = [r for r in results if r["table"] == table]
        solvers = list(dict.fromkeys(s for r in rows for s in r["solvers"] if not s.startswith("connected")))
        head = ["cell", "sampler (runs)", "proved optimal / bound only / no bound", "b mean",
                "best vcpp n", "**best excess %**", *[f"{s}: n / excess % / s (median)" for s in solvers]]
        lines += [f"\n#### {table}: excess over the proven optimum or best bound "
                  f"({len({r['seed'] for r in rows})} seeds: {sorted({r['seed'] for r in rows})}; "
                  f"{' / '.join(str(p) for p in sorted({r['patches'] for r in rows}))} patches)\n",
                  "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for cell in dict.fromkeys(r["cell"] for r in rows):
            for sampler in dict.fromkeys(r["sampler"] for r in rows if r["cell"] == cell):
                group = [r for r in rows if r["cell"] == cell and r["sampler"] == sampler]
                stats = [_run_optimum(g, solvers) for g in group]
                proved = sum(st["proved"] for st in stats)
                bound_only = sum(st["b"] is not None and not st["proved"] for st in stats)
                offline = sum(st["offline"] for st in stats)
                row = [cell, f"{sampler} ({len(group)})", f"{proved} / {bound_only} / {len(group) - proved - bound_only}"
                       + (f" ({offline} offline)" if offline else ""),
                       ms([st["b"] for st in stats]), ms([st["best"] for st in stats]),
                       f"**{ms([_excess(st['best'], st['b']) for st in stats])}**"]
                for s in solvers:
                    sel = [g["solvers"].get(s) for g in group]
                    row.append(f"{ms([v['n'] if v and _covers(v, g) else None for v, g in zip(sel, group)])} / "
                               f"{ms([_excess(v['n'], st['b']) if v and _covers(v, g) else None for v, g, st in zip(sel, group, stats)])} / "
                               f"{_median([v['time_s'] for v in sel if v])}")
                lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines + optimum_footer(results)) + "\n"


def optimum_footer(results, target_pct: float = 3.0) -> list[str]:
    """Conditions of the runs (load, CPU share) and the cell x sampler rows above ``target_pct``."""
    rows = [r for r in results if r["table"] != "4.9"]
    sels = [v for r in rows for v in r["solvers"].values()]
    loads = [v["load_1min"] for v in sels if "load_1min" in v]
    out = [""]
    if loads:
        out.append(f"Load average (1 min) at the solves: {min(loads):.0f}-{max(loads):.0f}, median {np.median(loads):.0f}.")
    for s in ("lp-round", "ilp"):
        runs = [r["solvers"][s] for r in rows if s in r["solvers"] and "cpu_s" in r["solvers"][s]]
        if runs:
            out.append(f"`{s}`: median {np.median([v['time_s'] for v in runs]):.1f} s wall, "
                       f"{np.median([v['cpu_s'] for v in runs]):.1f} s CPU per run ({len(runs)} runs).")
    out += _ilp_against_heuristics(rows)
    ok, bad, none = 0, [], []
    for table in sorted({r["table"] for r in rows}):
        for cell in dict.fromkeys(r["cell"] for r in rows if r["table"] == table):
            for sampler in dict.fromkeys(r["sampler"] for r in rows if r["table"] == table and r["cell"] == cell):
                group = [r for r in rows if r["table"] == table and r["cell"] == cell and r["sampler"] == sampler]
                solvers = [k for k in group[0]["solvers"] if not k.startswith("connected")]
                ex = [_excess(st["best"], st["b"]) for st in (_run_optimum(g, solvers) for g in group) if st["b"] is not None]
                if not ex:
                    none.append(f"{table} {cell} {sampler}")
                elif np.mean(ex) <= target_pct:
                    ok += 1
                else:
                    bad.append(f"{table} {cell} {sampler} ({np.mean(ex):.1f} %)")
    out.append(f"Best cover's mean excess <= {target_pct:g} %: {ok} of {ok + len(bad) + len(none)} cell x sampler rows; "
               f"above: {'; '.join(bad) or 'none'}" + (f"; no bound in any run: {'; '.join(none)}" if none else "") + ".")
    return out


def _ilp_against_heuristics(rows) -> list[str]:
    """Per ILP time limit: in how many runs `ilp`'s cover was smaller / the same / larger than
    `lp-round`'s, and larger than greedy's."""
    out = []
    both = [r for r in rows if "ilp" in r["solvers"] and "lp-round" in r["solvers"]]
    limit_of = {id(r): r["solvers"]["ilp"].get("limit_s") or r.get("ilp_limit_s") for r in both}
    for limit in sorted(set(limit_of.values())):
        runs = [r for r in both if limit_of[id(r)] == limit]
        d = [r["solvers"]["ilp"]["n"] - r["solvers"]["lp-round"]["n"] for r in runs]
        above_greedy = sum(r["solvers"]["ilp"]["n"] > r["solvers"]["greedy"]["n"] for r in runs if "greedy" in r["solvers"])
        out.append(f"`ilp` at {limit:g} s against `lp-round` at {LP_ROUND_S:g} s ({len(d)} runs): smaller in "
                   f"{sum(x < 0 for x in d)}, the same in {sum(x == 0 for x in d)}, larger in {sum(x > 0 for x in d)}; "
                   f"larger than greedy's in {above_greedy}.")
    return out


OPTIMUM_BLOCK = "optimum-tables"
"""BENCHMARKS.md block that ``--summarise FILE --optimum --into BENCHMARKS.md`` rewrites."""


def write_block(path: Path, name: str, text: str) -> None:
    """Replace what stands between ``<!-- name:begin ... -->`` and ``<!-- name:end -->`` in
    ``path`` (both lines kept) with ``text``; refuses when the markers are missing."""
    from vcpp.atomic import atomic_open

    lines = path.read_text().splitlines(keepends=True)
    begin = [i for i, line in enumerate(lines) if line.startswith(f"<!-- {name}:begin")]
    end = [i for i, line in enumerate(lines) if line.startswith(f"<!-- {name}:end")]
    if len(begin) != 1 or len(end) != 1 or end[0] < begin[0]:
        raise SystemExit(f"{path}: needs one '<!-- {name}:begin' line and one '<!-- {name}:end -->' after it")
    with atomic_open(path) as fh:
        fh.write("".join(lines[:begin[0] + 1]) + text.strip("\n") + "\n" + "".join(lines[end[0]:]))


def _best_lb(run) -> float | None:
    """The largest positive bound any solver of the run proved (None without one)."""
    return max((v["lb"] for v in run["solvers"].values() if v.get("lb") is not None and v["lb"] > 0), default=None)


def _run_optimum(run, solvers) -> dict:
    """Best cover n over the timed ``solvers`` (those that met the requirement; OFFLINE ones
    excluded), best bound b over all of them, proved (the best timed cover reaches b), and
    offline (b came from an OFFLINE run only)."""
    sels = {s: run["solvers"][s] for s in solvers if s in run["solvers"]}
    best = min((v["n"] for s, v in sels.items() if s not in OFFLINE and _covers(v, run)), default=None)
    bounds = {s: v["lb"] for s, v in sels.items() if v.get("lb") is not None and v["lb"] > 0}
    b = max(bounds.values()) if bounds else None
    timed = max((v for s, v in bounds.items() if s not in OFFLINE), default=None)
    return {"best": best, "b": b, "proved": b is not None and best is not None and best <= b,
            "offline": b is not None and (timed is None or timed < b)}


def _median(values) -> str:
    return f"{np.median(values):.1f}" if values else "-"


def _excess(n, b):
    return None if n is None or b is None else 100.0 * (n - b) / b


def decoder_speed(generations: int = 6) -> str:
    """Wall time per RKGA generation at the thesis's population (2,000; 1,600 new chromosomes
    decoded per generation, Lamarckian polish of 32 included) on a 3,000 x 2,500 visibility-like
    instance (gamma 2, delta 0.99), from the engine's per-generation callback."""
    from vcpp_algorithms.rkga import minimise
    from vcpp_algorithms.multicover import CoverTarget, as_csr, greedy
    from vcpp_algorithms.rkga import keys_for_order
    import vcpp_viewplan.rkga_solver as R

    rng = np.random.default_rng(0)
    n, p = 3000, 2500
    start, width = rng.integers(0, p, n), rng.integers(40, 200, n)
    rows = np.repeat(np.arange(n), width)
    cols = np.concatenate([(s0 + np.arange(w)) % p for s0, w in zip(start, width)])
    vis = as_csr(sp.csr_matrix((np.ones(len(rows), bool), (rows, cols)), shape=(n, p)))
    target = CoverTarget.of(vis, Requirement(multiplicity=2, ratio=0.99))
    seed_cover = greedy(vis, target)
    opts = R.RkgaSolver.Options(population=2000, generations=generations, stall_generations=None)
    initial = R.near(keys_for_order(seed_cover, n, rng), len(seed_cover), opts, rng)
    fitness = R._Fitness(vis, target, len(seed_cover), opts.cap_slack, opts.polish)
    stamps = [time.perf_counter()]
    res = minimise(fitness, n, opts.config(), rng, initial=initial,
                   callback=lambda g, best: stamps.append(time.perf_counter()))
    per = np.diff(stamps)[1:]  # the first interval includes the initial population
    t0 = time.perf_counter()
    pop = np.random.default_rng(1).random((1600, n))
    R.prefix_lengths(pop, vis, target.gamma, target.needed, int(1.3 * len(seed_cover)) + 1)
    decode = time.perf_counter() - t0
    return (f"3,000 x 2,500 (nnz {vis.nnz}), population 2,000: median {np.median(per):.2f} s per "
            f"generation (min {per.min():.2f}); decoding 1,600 uniformly random chromosomes "
            f"(cap {int(1.3 * len(seed_cover)) + 1}) {decode:.2f} s; greedy {len(seed_cover)} -> best "
            f"{int(res.cost)} after {res.generations} generations")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tables", default="3.3,3.4,4.9,5.2")
    ap.add_argument("--seeds", type=int, default=None, help="seeds per cell (default 10)")
    ap.add_argument("--quick", action="store_true", help="smaller scenes and candidate sets, 2 seeds")
    ap.add_argument("--ilp-time", type=float, default=None, help="ILP time limit per solve (s)")
    ap.add_argument("--connected-ilp-time", type=float, default=None, help="connected-ilp time limit (s)")
    ap.add_argument("--json", type=Path, default=Path("/tmp/bench_viewplan.jsonl"))
    ap.add_argument("--markdown", type=Path, default=None)
    ap.add_argument("--resume", action="store_true", help="keep the runs already in --json, do the rest")
    ap.add_argument("--summarise", type=Path, nargs="*", default=None, help="only summarise JSONL files")
    ap.add_argument("--instances", type=Path, default=None,
                    help="directory caching each run's candidates and visibility (.npz)")
    ap.add_argument("--solvers", default=None, help="comma-separated solver labels to run (default: all)")
    ap.add_argument("--optimum", action="store_true",
                    help="summarise as excess over the proven optimum / best bound per cell")
    ap.add_argument("--into", type=Path, default=None,
                    help=f"with --optimum: write the tables into this file's {OPTIMUM_BLOCK} block (BENCHMARKS.md)")
    ap.add_argument("--merge", type=Path, nargs="+", default=None,
                    help="write to --json one line per run with the solvers of all these record files")
    ap.add_argument("--offline", type=Path, default=None,
                    help=f"run `ilp-offline` ({OFFLINE_S:g} s) on the runs of this record no timed solver proved")
    ap.add_argument("--seed-list", default=None, help="comma-separated seeds (instead of --seeds)")
    ap.add_argument("--only", default=None,
                    help="';'-separated 'TABLE CELL SAMPLER' runs to do, e.g. '3.3 (50, 90) dilation'")
    ap.add_argument("--interleave", action="store_true", help="every table's seed s before any seed s + 1")
    ap.add_argument("--decoder", action="store_true", help="only time RKGA generations (2,000 x 3,000 x 2,500)")
    args = ap.parse_args(argv)
    if args.connected_ilp_time is not None:
        global CONNECTED_ILP_S
        CONNECTED_ILP_S = args.connected_ilp_time
    if args.decoder:
        print(decoder_speed())
        return 0
    if args.merge:
        results = merge_records([read_records(f) for f in args.merge])
        from vcpp.atomic import atomic_open
        with atomic_open(args.json) as fh:
            fh.write("".join(json.dumps(r) + "\n" for r in results))
    elif args.summarise:
        results = [json.loads(line) for f in args.summarise for line in f.read_text().splitlines() if line.strip()]
    else:
        default_ilp = args.ilp_time or (5.0 if args.quick else 30.0)
        results = []
        if args.resume and args.json.exists():
            results = [json.loads(line) for line in args.json.read_text().splitlines() if line.strip()]
        done = frozenset((r["table"], r["cell"], r["sampler"], r["seed"]) for r in results)
        with args.json.open("a" if args.resume else "w") as log:
            seeds = min(args.seeds or 10, 2) if args.quick else (args.seeds or 10)
            if args.seed_list:
                seeds = [int(x) for x in args.seed_list.split(",")]
            offline = None if args.offline is None else unproved(read_records(args.offline))
            tables = [t.strip() for t in args.tables.split(",")]
            # --interleave: seed-major across tables too, so a run cut short covers every table
            seed_list = list(range(seeds)) if isinstance(seeds, int) else seeds
            plan = [(t, [s]) for s in seed_list for t in tables] if args.interleave else [(t, seeds) for t in tables]
            only = None if args.solvers is None else {x.strip() for x in args.solvers.split(",") if x.strip()}
            for table, which in plan:
                ilp_time = args.ilp_time or (default_ilp if args.quick else ILP_TIME_S.get(table, default_ilp))
                results += run_table(table, which, args.quick, ilp_time, log, done, args.instances, only, offline,
                                     None if args.only is None else {c.strip() for c in args.only.split(";")})
    text = optimum_table(results) if args.optimum else summarise(results)
    print(text)
    if args.markdown:
        args.markdown.write_text(text)
    if args.into:
        write_block(args.into, OPTIMUM_BLOCK, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
