"""Arm inspection benchmark: thesis Tables 7.2-7.3 (fixed table) and 8.2-8.5 (turntable, HS/LS).

For each case (part, cell) and candidate count (200/300/400 IK-valid viewpoints, the same set for
every solver) it runs every solver `--trials` times with different seeds and reports the mean/std
of the cycle time (omega_0 * n + exact travel, home -> ... -> home) and of the viewpoint count,
plus the wall time of the planning stages. Every answer is checked: coverage met, one
configuration per chosen cluster, exact cycle recomputed from the travel model.

    python tools/bench_arm.py --out bench_arm.json             # everything (long)
    python tools/bench_arm.py --cases fixed-fandisk --sizes 200 --trials 3
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import pickle
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from vcpp.errors import StageError
from vcpp.model.camera import Camera
from vcpp.model.plan import Coverage
from vcpp.model.requirement import Requirement
from vcpp.options import parse_options
from vcpp.plugins import load_plugins
from vcpp.pipeline import resolve_uses
from vcpp.stages import CoverProblem, PatchProblem, SamplingProblem, StageContext, tour_time_s, visibility_matrix

ROOT = Path(__file__).resolve().parents[1]
MESHES = ROOT.parent / "shared" / "data" / "meshes"
FANDISK, BUNNY = str(MESHES / "fandisk.obj"), str(MESHES / "bunny_3k_derived.ply")
FEATURE = str(MESHES / "featuretype.STL")
UPRIGHT_BUNNY = (90.0, 0.0, 0.0)
FIXED = ["ga-scp+ga-tsp", "greedy-scp+ga-tsp", "rkga-sctsp", "cover-lkh-ls"]
TURNING = ["tsp", "greedy-scp+gtsp", "rkga-scgtsp", "cover-lkh-ls"]
# solvers that choose among a cluster's configurations, run again on the full IK set
FULL_IK = ["rkga-scgtsp", "cover-lkh-ls"]
# thesis ch. 7 (Fig. 7.3): object 1 0.24 x 0.47 x 0.30 m on a 0.7 m table, object 2 0.20 x 0.30 x
# 0.30 m on a 0.5 m table, 0.9 m from the robot; ch. 8 (Fig. 8.3): objects 1-4 0.69 x 0.41 x 0.36,
# 0.67 x 0.45 x 0.45, 0.47 x 0.69 x 0.36 and 0.22 x 0.30 x 0.30 m on a 0.5 m turntable 1.6 m in
# front (sec. 8.4.1), HS/LS. The thesis's objects are not published: stand-ins of those bounding
# boxes are the fandisk (ch. 7 object 1, ch. 8 object 1), the bunny (ch. 7 object 2, ch. 8 objects
# 2 and 4) and the featuretype part (ch. 8 object 3). delta = 99.5 % (Tables 7.1 and 8.1) for
# every case, of the coverable surface (the patches the case's candidates together see; both
# recorded, see ``reachable_ratio``).
CASES = {
    "fixed-fandisk": dict(file=FANDISK, size=(0.24, 0.47, 0.30), rot=(0, 0, 90), table=(0.9, 0.3, 0.7), tt=None,
                          ratio=0.995),
    "fixed-bunny": dict(file=BUNNY, size=(0.20, 0.30, 0.30), rot=UPRIGHT_BUNNY, table=(0.9, 0.3, 0.5), tt=None,
                        ratio=0.995),
}
CH8_OBJECTS = (("obj1-fandisk", FANDISK, (0.69, 0.41, 0.36), (0, 0, 0)),
               ("obj2-bunny", BUNNY, (0.67, 0.45, 0.45), UPRIGHT_BUNNY),
               ("obj3-featuretype", FEATURE, (0.47, 0.69, 0.36), (0, 0, 0)),
               ("obj4-bunny", BUNNY, (0.22, 0.30, 0.30), UPRIGHT_BUNNY))
for speed, label in ((6.98, "HS"), (2.88, "LS")):
    for name, file, size, rot in CH8_OBJECTS:
        CASES[f"turntable-{name}-{label}"] = dict(file=file, size=size, rot=rot, table=(1.6, 0.35, 0.5), tt=speed,
                                                  ratio=0.995)
for name, case in CASES.items():
    case["object"] = name.rsplit("-", 1)[0] if case["tt"] else name
# the thesis's tables in order (7.2, 7.3, 8.2-8.5), HS beside LS (they share one prepared object)
ORDER = ["fixed-fandisk", "fixed-bunny"] + [f"turntable-{n[0]}-{sp}" for n in CH8_OBJECTS for sp in ("HS", "LS")]
FIXED_CLUSTER = 8       # full IK set on the fixed table: joint vectors kept per viewpoint (quickest from home)
IK_PER_ANGLE = 2        # on the turntable: joint vectors kept per table angle (5 angles per cluster)
# caps measured by --cap-sweep (prepare() realises at the largest, so every cap is a prefix)
SWEEP_FIXED = (1, 2, 4, 8, 16, 32)
SWEEP_ANGLE = (1, 2, 4)
CAP_RULE = ("the smallest cap at which the better solver's mean cycle time (rkga-scgtsp or cover-lkh-ls, "
            "over the trials) is within 1 % of the least over all caps")

COMMIT = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                        text=True).stdout.strip()
CAMERA = Camera.from_fov(width_px=536, height_px=371, hfov_deg=30.0, vfov_deg=21.0, depth_min_m=0.4,
                         depth_max_m=1.0, max_incidence_rad=np.radians(75.0))          # thesis Table 7.1


def stage(plugins, kind, name, options):
    cls = plugins.registries[kind].get(name)
    return cls(parse_options(cls.Options, options, f"{kind}.{name}"))


def prepare(plugins, case: dict, sampled: int, patches_n: int, seed: int, cache: Path | None = None) -> dict:
    """Scene, patches, the candidate pool realised by the arm (at the largest swept cap) of one
    object; the speeds of a turntable object share it (see ``speed_platform``). ``cache``: a
    pickle of an earlier run's realised pool and clusters (same arguments), written if missing;
    everything else is recomputed and the candidate order is checked against it."""
    timings = {}
    ctx = StageContext(mission_dir=ROOT, rng=np.random.default_rng(seed))
    t0 = time.perf_counter()
    target = stage(plugins, "targets", "arm-cell", {
        "file": case["file"], "size_m": list(case["size"]), "rotate_deg": list(case["rot"]),
        "table_xy_m": [case["table"][0], 0.0], "table_radius_m": case["table"][1], "table_height_m": case["table"][2]})
    scene = target.build(ctx)
    patches = stage(plugins, "patchers", "uniform", {"target_patches": patches_n}).patch(PatchProblem(scene=scene), ctx)
    platform_opts = {"tool_rpy_deg": [0.0, -30.0, 0.0], "inspection_s": 1.0,
                     "cluster_size": max(SWEEP_FIXED), "equal_clusters": False}
    if case["tt"]:
        platform_opts |= {"turntable": True, "turntable_speed_rad_s": case["tt"], "cluster_size": 5,
                          "equal_clusters": True, "ik_per_angle": max(SWEEP_ANGLE)}
    platform = stage(plugins, "platforms", "arm", platform_opts)
    timings["scene_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    problem = SamplingProblem(scene=scene, patches=patches, camera=CAMERA, requirement=Requirement(multiplicity=1, ratio=case["ratio"]),
                              admissible=lambda p: platform.admissible(scene, p))
    pool = stage(plugins, "samplers", "dilation", {"count": sampled}).sample(problem, ctx)
    timings["sample_s"] = time.perf_counter() - t0
    key = {"sampled": sampled, "patches": patches_n, "seed": seed, "opts": platform_opts}
    held = pickle.loads(cache.read_bytes()) if cache and cache.exists() else None
    if held and held["key"] == key:
        platform.setup(scene, ctx)
        platform._clusters, platform._applied = held["clusters"], held["applied"]
        realised, timings["filter_s"], timings["filter_cached"] = held["pool"], held["filter_s"], True
    else:
        t0 = time.perf_counter()
        realised = platform.realise(scene, pool, ctx)  # the valid views, rolled as the arm holds them
        timings["filter_s"] = time.perf_counter() - t0
    order = ctx.rng.permutation(len(realised))
    if held and held["key"] == key and not np.array_equal(order, held["order"]):
        raise SystemExit(f"{cache}: the candidate order differs from the cached run")
    if cache and not (held and held["key"] == key):
        cache.write_bytes(pickle.dumps({"key": key, "clusters": platform._clusters, "applied": platform._applied,
                                        "pool": realised, "filter_s": timings["filter_s"], "order": order}))
    return dict(ctx=ctx, scene=scene, patches=patches, platform=platform, pool=realised, valid=order,
                timings=timings, sampled=len(pool), platform_opts=platform_opts,
                platforms={case["tt"]: platform}, cells={}, travel={})


def speed_platform(plugins, prep: dict, speed: float | None):
    """The object's platform at turntable ``speed``, holding the same configurations and
    collision-free motions as the one that realised the pool: HS and LS differ only in the
    turntable's limits (their clusters were chosen quickest-from-home at the first speed)."""
    if speed in prep["platforms"]:
        return prep["platforms"][speed]
    base = next(iter(prep["platforms"].values()))
    other = stage(plugins, "platforms", "arm", dict(prep["platform_opts"], turntable_speed_rad_s=speed))
    setup = other.setup(prep["scene"], prep["ctx"])
    other._clusters, other._applied = base._clusters, base._applied
    setup.motion_cache = base._setup.motion_cache
    prep["platforms"][speed] = other
    return other


def capped_travel(platform, scene, cands, ctx, cap: int, cache: dict | None = None):
    """The travel model of the realised clusters cut to ``cap`` joint vectors per viewpoint (fixed
    table; the quickest from home) or per table angle (turntable; rows of one angle are
    consecutive, quickest from home first). ``cap`` 1 is the thesis's clusters: on the fixed table
    one joint vector per viewpoint (sec. 7.4.1 handles no IK redundancy), on the turntable the
    quickest at each of the 5 table angles. ``cache``: motions to reuse (default the platform's)."""
    from vcpp_arm.travel import ArmTravel

    setup = platform._setup
    keep = []
    for c in platform.clusters(scene, cands, ctx):
        if setup.arm.turntable is None:
            keep.append(c[:cap])
        else:
            start = np.r_[True, np.abs(np.diff(c[:, -1])) > 0]
            rank = np.arange(len(c)) - np.flatnonzero(start)[np.cumsum(start) - 1]
            keep.append(c[rank < cap])
    owner = np.concatenate([np.full(len(c), i) for i, c in enumerate(keep)])
    return ArmTravel(np.vstack(keep), owner, setup.home, setup.limits, setup.planner,
                     inspection_s=platform.options.inspection_s,
                     cache=setup.motion_cache if cache is None else cache)


def reachable_ratio(vis, wanted: float) -> tuple[float, float]:
    """(ratio of all patches to cover, coverable ratio): delta = ``wanted`` of the coverable
    surface, the patches that the candidates together see (a stand-in part's underside at the
    table top, e.g. the bunny's, is seen by no admissible pose; the thesis counts no such patches)."""
    union = Coverage.of(vis, np.arange(vis.shape[0]), Requirement(multiplicity=1, ratio=1.0)).covered_ratio
    return round(wanted * union, 4), float(union)


def cell_inputs(plugins, prep: dict, size: int, wanted: float) -> dict:
    """The ``size`` candidates, their visibility and requirement (shared by both speeds)."""
    if size not in prep["cells"]:
        if len(prep["valid"]) < size:
            raise SystemExit(f"only {len(prep['valid'])} valid candidates, {size} asked")
        cands = prep["pool"].subset(np.sort(prep["valid"][:size]))
        t0 = time.perf_counter()
        vis = visibility_matrix(stage(plugins, "visibility_models", "pinhole", {}), prep["scene"], prep["patches"],
                                CAMERA, cands, prep["ctx"])
        ratio, coverable = reachable_ratio(vis, wanted)
        prep["cells"][size] = dict(cands=cands, vis=vis, visibility_s=time.perf_counter() - t0, coverable=coverable,
                                   delta=wanted, requirement=Requirement(multiplicity=1, ratio=ratio))
    return prep["cells"][size]


def cell_travel(plugins, prep: dict, case: dict, size: int, cap: int):
    """(platform, one-IK travel, full-IK travel at ``cap``, seconds) of one case and size."""
    key = (case["tt"], size)
    if key not in prep["travel"]:
        platform = speed_platform(plugins, prep, case["tt"])
        cands = prep["cells"][size]["cands"]
        t0 = time.perf_counter()
        one = capped_travel(platform, prep["scene"], cands, prep["ctx"], 1)
        full = capped_travel(platform, prep["scene"], cands, prep["ctx"], cap)
        prep["travel"][key] = (platform, one, full, time.perf_counter() - t0)
    return prep["travel"][key]


def run_cell_trial(plugins, prep: dict, name: str, size: int, trial: int, args, ga: dict, caps: dict,
                   entry: dict, save) -> None:
    """Trial ``trial`` of every solver on one case and size (on the thesis's clusters, then the
    cluster-choosing solvers on the full IK set), appended to ``entry``; ``save`` after each."""
    case = CASES[name]
    cap = caps["angle"] if case["tt"] else caps["fixed"]
    cell = cell_inputs(plugins, prep, size, args.ratio or case["ratio"])
    platform, one, full, travel_s = cell_travel(plugins, prep, case, size, cap)
    solvers = args.solvers or (TURNING if case["tt"] else FIXED)
    load0 = os.getloadavg()[0]
    entry.update({"candidates": size, "nodes": int(len(one.node_candidate)),
                  "nodes_full_ik": int(len(full.node_candidate)), "full_ik_cap": cap,
                  "full_ik_cap_per": "table angle" if case["tt"] else "viewpoint",
                  "visibility_s": cell["visibility_s"], "travel_model_s": travel_s,
                  "ratio": cell["requirement"].ratio, "delta_of_coverable": cell["delta"],
                  "coverable": cell["coverable"], "ga": dict(ga), "sampled": prep["sampled"],
                  "valid": int(len(prep["valid"])), "timings": prep["timings"], "commit": COMMIT,
                  "shared_with_other_speed": bool(case["tt"]) and "clusters, visibility and motions"})
    entry.setdefault("solvers", {}), entry.setdefault("solvers_full_ik", {})
    for key, travel, names in (("solvers", one, solvers), ("solvers_full_ik", full, args.full_ik)):
        problem = CoverProblem(visibility=cell["vis"], requirement=cell["requirement"], candidates=cell["cands"],
                               travel=travel)
        for solver in names:
            r = entry[key].setdefault(solver, {"T_all": [], "N_all": [], "solve_all": [], "seeds": []})
            if r.get("missing") or len(r["T_all"]) > trial:
                continue
            if DEADLINE[0] and time.time() > DEADLINE[0]:
                raise Deadline(f"--stop-at reached before {name} {size} {key} {solver} trial {trial}")
            save(running=[name, size, key, solver, trial])
            r.update(one_trial(plugins, solver, problem, travel, trial, ga, args.seed, r))
            tag = "full IK " if key == "solvers_full_ik" else ""
            if "T_avg" in r and not r.get("missing"):
                print(f"    {tag}{solver:20s} T={r['T_all'][-1]:.2f} s N={r['N_all'][-1]} "
                      f"({r['solve_all'][-1]:.1f} s)", flush=True)
            else:
                print(f"    {tag}{solver:20s} failed: {r.get('error')}", flush=True)
            save(running=None)
    done = [len(r["T_all"]) for k in ("solvers", "solvers_full_ik") for r in entry[k].values() if not r.get("missing")]
    entry["trials"] = min(done) if done else 0
    entry["planned_pairs"] = int(one.planned_pairs + full.planned_pairs)
    entry["motions"] = dict(platform._setup.planner.stats)
    entry.setdefault("load_all", []).append([load0, os.getloadavg()[0]])
    save(running=None)


def one_trial(plugins, name: str, problem: CoverProblem, travel, trial: int, ga: dict, seed: int, r: dict) -> dict:
    """One more trial (seed ``seed * 1000 + trial``) of a solver, with the summary of all so far."""
    if name not in plugins.solvers:
        return {"missing": True, "error": "not installed"}
    fields = {f.name for f in dataclasses.fields(plugins.solvers.get(name).Options)}
    opts = {k: v for k, v in ga.items() if k in fields}  # GA settings for every solver that has them
    solver = stage(plugins, "solvers", name, opts)
    tctx = StageContext(mission_dir=ROOT, rng=np.random.default_rng(seed * 1000 + trial),
                        stages=resolve_uses({name: solver}, plugins.registries))
    t0 = time.perf_counter()
    try:
        sel = solver.solve(problem, tctx)
    except StageError as exc:  # e.g. too few candidates for the coverage ratio
        return {"missing": True, "error": str(exc)}
    wall = time.perf_counter() - t0
    cycles, counts, walls = r["T_all"] + [verify(problem, travel, sel)], r["N_all"] + [len(sel.chosen)], r["solve_all"] + [wall]
    return summary(cycles, counts, walls) | {"solve_all": walls, "seeds": r["seeds"] + [seed * 1000 + trial]}


def run_solver(plugins, name: str, problem: CoverProblem, travel, trials: int, ga: dict, seed: int) -> dict:
    r = {"T_all": [], "N_all": [], "solve_all": [], "seeds": []}
    for trial in range(trials):
        r.update(one_trial(plugins, name, problem, travel, trial, ga, seed, r))
        if r.get("missing"):
            break
    return r


def verify(problem: CoverProblem, travel, sel) -> float:
    """The exact cycle time of a selection, after checking it is feasible."""
    chosen, nodes = np.asarray(sel.chosen, int), np.asarray(sel.nodes, int)
    if not Coverage.of(problem.visibility, chosen, problem.requirement).met:
        raise AssertionError("coverage requirement missed")
    if len(set(chosen.tolist())) != len(chosen) or not np.array_equal(travel.node_candidate[nodes], chosen):
        raise AssertionError("not exactly one configuration per chosen cluster")
    return tour_time_s(travel, nodes, exact=True)


def summary(cycles, counts, walls) -> dict:
    std = statistics.pstdev if len(cycles) > 1 else (lambda _: 0.0)
    return {"T_avg": statistics.mean(cycles), "T_std": std(cycles), "N_avg": statistics.mean(counts),
            "N_std": std(counts), "solve_s": statistics.mean(walls), "T_all": cycles, "N_all": counts}


def markdown(results: dict) -> str:
    lines = []
    for case, sizes in results.items():
        lines.append(f"\n**{case}**\n")
        head = "| solver | " + " | ".join(f"{s['candidates']}: T_avg | T_std | N_vp" for s in sizes) + " |"
        lines += [head, "|" + "---|" * (1 + 3 * len(sizes))]
        for name in sizes[0]["solvers"]:
            cells = []
            for s in sizes:
                r = s.get("solvers", {}).get(name, {})
                cells += ["n/a"] * 3 if r.get("missing") or "T_avg" not in r else [f"{r['T_avg']:.2f}", f"{r['T_std']:.2f}", f"{r['N_avg']:.1f}"]
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def gains(results: dict) -> str:
    """Per case and size: the thesis method vs the baselines, and ours vs the thesis method (%)."""
    lines = []
    for case, sizes in results.items():
        thesis = "rkga-scgtsp" if case.startswith("turntable") else "rkga-sctsp"
        for s in sizes:
            r = {k: v for k, v in s["solvers"].items() if "T_avg" in v}
            if thesis not in r:
                continue
            t = r[thesis]["T_avg"]
            base = ", ".join(f"{k} {100 * (v['T_avg'] - t) / v['T_avg']:+.1f}%" for k, v in r.items()
                             if k not in (thesis, "cover-lkh-ls"))
            ours = r.get("cover-lkh-ls")
            mine = f"cover-lkh-ls shorter than {thesis} by {100 * (t - ours['T_avg']) / t:+.1f}%" if ours else ""
            lines.append(f"- {case} {s['candidates']}: " + "; ".join(
                ([f"{thesis} shorter than {base}"] if base else []) + ([mine] if mine else [])))
    return "\n".join(lines)


def delta_text(rec: dict) -> str:
    """The covered share asked: of the coverable surface (and that of all patches), or of all patches
    in records from before ``delta_of_coverable``."""
    if "coverable" not in rec:
        return f"{100 * rec['ratio']:.1f} % of all patches"
    return f"{100 * rec['delta_of_coverable']:.1f} % of {100 * rec['coverable']:.1f} % coverable"


def full_ik_table(results: dict) -> str:
    """Per case and size: cycle time on the thesis's clusters vs on the full IK set (%)."""
    lines = ["| case | candidates | delta | nodes (one IK / full IK) | GA-SCTSP / SC-GTSP, one IK | rkga-scgtsp, full IK | change "
             "| cover-lkh-ls, one IK | full IK | change |", "|" + "---|" * 10]
    for case, sizes in results.items():
        thesis = "rkga-scgtsp" if case.startswith("turntable") else "rkga-sctsp"
        for s in sizes:
            one, full = s["solvers"], s.get("solvers_full_ik", {})

            def cell(r):
                return f"{r['T_avg']:.2f} ± {r['T_std']:.2f} ({r['N_avg']:.1f})" if "T_avg" in r else "n/a"

            def change(a, b):
                return f"{100 * (b['T_avg'] - a['T_avg']) / a['T_avg']:+.1f} %" if "T_avg" in a and "T_avg" in b else "n/a"

            if thesis not in one:
                thesis = "rkga-scgtsp"
            a, b = one.get(thesis, {}), full.get("rkga-scgtsp", {})
            c, d = one.get("cover-lkh-ls", {}), full.get("cover-lkh-ls", {})
            lines.append(f"| {case} | {s['candidates']} | {delta_text(s)} | {s['nodes']} / {s.get('nodes_full_ik', 'n/a')} "
                         f"| {thesis} {cell(a)} | {cell(b)} | {change(a, b)} | {cell(c)} | {cell(d)} | {change(c, d)} |")
    return "\n".join(lines)


def cap_table(sweep: dict) -> str:
    """Per swept case and cap: nodes, bound table, cycle time and planning time per solver."""
    lines = []
    for name, rec in sweep.items():
        lines += [f"\n**{name}**, {rec['candidates']} candidates, delta {delta_text(rec)}, cap per "
                  f"{rec['cap_per']}, {rec['trials']} trial(s), GA {rec['ga']['population']} x "
                  f"{rec['ga']['generations']}; chosen: **{rec.get('chosen', 'n/a')}** (load {rec['load_start']:.1f}"
                  f"-{rec.get('load_end', float('nan')):.1f}){' — cut: ' + rec['cut'] if rec.get('cut') else ''}\n",
                  "| cap | nodes | bound table | rkga-scgtsp T (N) | planning s | cover-lkh-ls T (N) | planning s |",
                  "|---|---|---|---|---|---|---|"]
        for row in rec["rows"]:
            cells = []
            for solver in FULL_IK:
                r = row["solvers"].get(solver, {})
                cells += ([f"{statistics.mean(r['T_all']):.2f} ({statistics.mean(r['N_all']):.1f})",
                           f"{statistics.mean(r['solve_all']):.1f}"] if r.get("T_all") else ["n/a", "n/a"])
            table = f"{'yes' if row['bound_table'] else 'no'} ({row['bound_table_mb']:.0f} MB)" if row["bound_table"] \
                else "no"
            forced = "" if row["table"] == "auto" else f" (forced {row['table']})"
            lines.append(f"| {row['cap']} | {row['nodes']} | {table}{forced} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


ARM_BLOCK = "bench-arm"
"""BENCHMARKS.md block that ``--format RECORDS... --into BENCHMARKS.md`` rewrites."""


def load_records(paths: list[Path]) -> tuple[dict, dict, dict, dict]:
    """(cases, cap sweeps, interpolation cycles, coverable counts) united over result files (later files win)."""
    data, sweep, cycles, cover = {}, {}, {}, {}
    for path in paths:
        d = json.loads(path.read_text())
        if "objects" in d:
            cover |= {"commit": d["commit"], "objects": cover.get("objects", {}) | d["objects"]}
            continue
        if "cycles" in d:
            cycles |= {k: v | {"record": str(path), "commit": d.get("commit")} for k, v in d["cycles"].items()}
            continue
        sweep |= {k: v | {"record": str(path)} for k, v in d.get("_cap_sweep", {}).items()}
        data |= {k: [e | {"record": str(path), "caps": d.get("_caps")} for e in v] for k, v in d.items()
                 if not k.startswith("_")}
    return data, sweep, cycles, cover


def _span(values, fmt: str = "{:.1f}") -> str:
    values = sorted(values)
    return "n/a" if not values else fmt.format(values[0]) if values[0] == values[-1] else \
        f"{fmt.format(values[0])}-{fmt.format(values[-1])}"


def _default_exact_rounds(entries: list[dict]) -> str:
    """Where the records' GA settings leave exact_rounds out: the solvers' default it ran with."""
    if any("exact_rounds" in e["ga"] for e in entries):
        return ""
    from vcpp_sequencing.settings import CostOptions

    return f" and their default exact_rounds ({CostOptions().exact_rounds})"


def provenance(data: dict) -> str:
    """What the case records say about how they ran: files, commits, GA, trials, load, caps."""
    entries = [e for sizes in data.values() for e in sizes]
    gas = sorted({json.dumps(e["ga"], sort_keys=True) for e in entries})
    loads = [x for e in entries for pair in e.get("load_all", []) for x in pair]
    caps = sorted({json.dumps({k: v for k, v in (e.get("caps") or {}).items() if k != "from"}, sort_keys=True)
                   for e in entries})
    return (f"Records: {', '.join(sorted({'`' + e['record'] + '`' for e in entries}))} (commits "
            f"{', '.join(sorted({e.get('commit', 'not recorded') for e in entries}))}); GA {'; '.join(gas)} (ours: chapters 7-8 give "
            f"no GA size, sec. 7.4.4 only that its RKGA converges before 100 generations) with the solvers' stall "
            f"stop{_default_exact_rounds(entries)}; trials per cell {_span([e.get('trials', 0) for e in entries], '{:d}')} (seeds 1000 + trial); "
            f"full-IK caps {'; '.join(caps)}; load average at the trials {_span(loads)} on 2 cores.")


def full_ik_summary(data: dict) -> str:
    """Range and median of the full-IK cycle time change per cluster-choosing solver."""
    parts = []
    for solver, one_key in (("rkga-scgtsp", None), ("cover-lkh-ls", "cover-lkh-ls")):
        changes = []
        for case, sizes in data.items():
            for s in sizes:
                one = s["solvers"].get(one_key or ("rkga-scgtsp" if case.startswith("turntable") else "rkga-sctsp"), {})
                full = s.get("solvers_full_ik", {}).get(solver, {})
                if "T_avg" in one and "T_avg" in full and not one.get("missing") and not full.get("missing"):
                    changes.append(100 * (full["T_avg"] - one["T_avg"]) / one["T_avg"])
        if changes:
            parts.append(f"{solver} (against {'GA-SCTSP / SC-GTSP' if one_key is None else 'itself'} on one IK): "
                         f"{len(changes)} cells, change {min(changes):+.1f} to {max(changes):+.1f} %, median "
                         f"{statistics.median(changes):+.1f} %, longer in {sum(c > 0 for c in changes)}")
    return "Full IK set against the thesis's clusters, same candidates and seeds: " + "; ".join(parts) + "."


def interpolation_report(cycles: dict) -> str:
    """Per re-interpolated cycle: what it is, its rows, and how exactly its jerk could be checked."""
    lines = []
    for label, rec in cycles.items():
        exported = [r for r in rec["rows"] if r["knots"]]
        allowance = max(r["worst"]["quintic"]["jerk_allowance"] for r in exported)
        held = all(r["worst"][k]["held"] for r in exported for k in ("cubic", "quintic"))
        lines += [f"**{label}** (`{rec['record']}`, commit {rec['commit']}): cycle {rec['cycle_s']:.3f} s, "
                  f"{rec['switches']} jerk switches, shortest ruckig phase {1e6 * rec['shortest_phase_s']:.1f} us "
                  f"({rec['phases_below_100us']} under 100 us); the exporter's points (with every jerk switch) "
                  f"{'hold' if held else 'do NOT hold'} every limit in both splines up to float64's allowance, "
                  f"whose largest share of a jerk limit is {allowance:.2e}"
                  f"{' (above 1: that span cannot show its jerk limit held)' if allowance > 1 else ''}.", "",
                  interpolation_table(rec["rows"]), ""]
        plain = [r for r in rec["rows"] if not r["knots"]]
        if plain:
            over = ", ".join(f"{r['rate_hz']:g} Hz {100 * (r['worst']['cubic']['acceleration'] - 1):+.2f} % / "
                             f"{100 * (r['worst']['quintic']['acceleration'] - 1):+.2f} %" for r in plain)
            worst = max(r["worst"][k]["acceleration"] for r in exported for k in ("cubic", "quintic"))
            lines += [f"On a plain time grid (no point at the jerk switches) the splines' acceleration against its "
                      f"limit, cubic / quintic: {over}; with the exporter's points the worst is "
                      f"{worst - 1:+.1e} of the limit.", ""]
    return "\n".join(lines)


def report(paths: list[Path]) -> str:
    """BENCHMARKS.md's generated arm block: every figure from the records it names."""
    data, sweep, cycles, cover = load_records(paths)
    out = [unseen_table(cover), ""] if cover else []
    if data:
        out += [provenance(data), "", full_ik_summary(data), "",
                "Cycle time with the full IK set (T in s, mean ± std over the trials, N in brackets; change = "
                "(full IK - one IK) / one IK):", "", full_ik_table(data), "",
                "Every solver on the thesis's clusters (one IK), per case (T_avg, T_std in s; N_vp):",
                markdown(data), "", "Reductions per case and size, X shorter than Y by (T_Y - T_X) / T_Y (one IK):",
                gains(data), ""]
    if sweep:
        out += [f"Full-IK cap sweeps ({', '.join(sorted({'`' + r['record'] + '`' for r in sweep.values()}))}; "
                f"planning s = travel model + bound table + solve on a fresh model, motions planned from scratch; "
                f"rule: {CAP_RULE}; several swept cases of a kind take the largest of their caps):",
                cap_table(sweep), ""]
    if cycles:
        out += ["Exported trajectories re-interpolated at 1 kHz as joint_trajectory_controller does (cubic from "
                "positions + velocities, quintic with accelerations); worst ratio to each limit:", "",
                interpolation_report(cycles)]
    return "\n".join(out).strip("\n") + "\n"


def interpolation(out: Path | None, missions: list[str]) -> str:
    """The demo cycle (and each of ``missions``' planned cycles) re-interpolated at 1 kHz as
    joint_trajectory_controller does (cubic from positions + velocities, quintic with
    accelerations): worst ratio to the limits for points on a plain time grid and for the
    exporter's points (grid + every jerk switch, grid times within 1 ms of a switch left out; the
    ROS YAML's with whole-nanosecond stamps), whether every limit holds up to ``float_allowance``,
    and how large that allowance is for jerk (it grows as 1 / span^3 on the shortest spans)."""
    from vcpp_arm.demo import demo_route

    platform, _, _, route = demo_route()
    arm = platform._setup.arm
    cycles = [("demo", route.joint_cycle.trajectory, arm.lower_rad, arm.upper_rad)]
    if missions:
        from vcpp.model.mission import load_mission
        from vcpp.pipeline import run

        plugins = load_plugins()
        for path in missions:
            jc = run(load_mission(Path(path)), plugins).route.joint_cycle
            cycles.append((Path(path).stem, jc.trajectory, np.array(jc.cell_json["lower_rad"]),
                           np.array(jc.cell_json["upper_rad"])))
    lines, record = [], {"commit": COMMIT, "load_start": os.getloadavg()[0], "cycles": {}}
    for label, cycle, lower, upper in cycles:
        rows, meta, table = interpolation_rows(cycle, lower, upper, demo=label == "demo")
        record["cycles"][label] = meta | {"rows": rows}
        lines += [f"**{label}**: cycle {meta['cycle_s']:.3f} s, {meta['switches']} jerk switches, shortest ruckig "
                  f"phase {1e6 * meta['shortest_phase_s']:.1f} us ({meta['phases_below_100us']} phases under 100 us)",
                  "", table, ""]
    record["load_end"] = os.getloadavg()[0]
    if out:
        out.write_text(json.dumps(record, indent=1))
    return "\n".join(lines)


def interpolation_rows(cycle, lower, upper, demo: bool) -> tuple[list, dict, str]:
    """Rows (plain grids only for the demo; the exporter's points for every cycle), summary, table."""
    from vcpp_arm.export import ROS_STAMP_S
    from vcpp_arm.interpolation import CONTROLLER_RATE_HZ, worst_ratios

    switches = np.unique(cycle.knots_s())
    phase = np.diff(switches)
    rows = []
    variants = [(rate, knots, False) for rate in (20.0, 100.0, 1000.0) for knots in ((False, True) if demo else (True,))]
    variants += [(20.0, True, True), (100.0, True, True)]
    for rate, knots, ns in variants:
        t, q, v, a = cycle.sample(rate, knots=knots, stamp_ns=ns)
        stamp = ROS_STAMP_S if ns else 0.0
        w = worst_ratios(t, q, v, a, lower, upper, cycle.limits, stamp_s=stamp)
        rows.append({"rate_hz": rate, "knots": knots, "stamp_ns": ns, "points": len(t), "worst": w,
                     "min_span_s": float(np.diff(t).min())})
    meta = {"cycle_s": cycle.duration_s, "controller_rate_hz": CONTROLLER_RATE_HZ, "switches": int(len(switches)),
            "shortest_phase_s": float(phase[phase > 1e-7].min()),
            "phases_below_100us": int(np.sum((phase > 1e-7) & (phase < 1e-4)))}
    return rows, meta, interpolation_table(rows)


def interpolation_table(rows: list[dict]) -> str:
    """The re-interpolation rows of one cycle (``interpolation_rows``, or a record's) as a table."""
    lines = ["| points | count | shortest span | cubic: velocity / acceleration / jerk | quintic: velocity / "
             "acceleration / jerk | held (both) | largest jerk allowance / limit (quintic) |",
             "|---|---|---|---|---|---|---|"]
    for row in rows:
        label = (f"{row['rate_hz']:g} Hz{' + jerk switches' if row['knots'] else ''}"
                 f"{', ns stamps (ROS YAML)' if row['stamp_ns'] else ''}")
        c, qn = row["worst"]["cubic"], row["worst"]["quintic"]
        lines.append(f"| {label} | {row['points']} | {1e6 * row['min_span_s']:.1f} us | "
                     f"{c['velocity']:.9f} / {c['acceleration']:.9f} / {c['jerk']:.6f} | "
                     f"{qn['velocity']:.9f} / {qn['acceleration']:.9f} / {qn['jerk']:.6f} | "
                     f"{'yes' if c['held'] and qn['held'] else 'no'} | {qn['jerk_allowance']:.2e} |")
    return "\n".join(lines)


def unseen_patches(plugins, args) -> dict:
    """Per object: how many patches none of its valid candidates sees, and where they are (facing
    down within 10 mm of the table top, vertical walls, other): what delta's coverable surface leaves out."""
    out, preps = {"commit": COMMIT, "objects": {}}, {}
    for name in sorted(args.cases, key=ORDER.index):
        obj = CASES[name]["object"]
        if obj in out["objects"]:
            continue
        prep = get_prep(plugins, preps, name, args)
        vis = visibility_matrix(stage(plugins, "visibility_models", "pinhole", {}), prep["scene"], prep["patches"],
                                CAMERA, prep["pool"], prep["ctx"])
        unseen = np.asarray(vis.sum(axis=0)).ravel() == 0
        centres, normals = prep["patches"].centers_m, prep["patches"].normals
        down = (centres[:, 2] - CASES[name]["table"][2] < 0.01) & (normals[:, 2] < -0.5)
        wall = np.abs(normals[:, 2]) < 0.1
        out["objects"][obj] = {"candidates": int(len(prep["pool"])), "patches": int(len(unseen)),
                               "unseen": int(unseen.sum()), "down_at_table": int(down.sum()),
                               "unseen_down_at_table": int((unseen & down).sum()),
                               "unseen_vertical": int((unseen & wall & ~down).sum()),
                               "unseen_other": int((unseen & ~wall & ~down).sum())}
        print(obj, out["objects"][obj], flush=True)
    return out


def unseen_table(record: dict) -> str:
    lines = [f"Patches no valid candidate sees (`--coverable`, commit {record['commit']}): delta's coverable surface "
             "leaves these out.", "", "| object | valid candidates | patches | seen by none | of these: facing down "
             "within 10 mm of the table (of all such) | vertical | other |", "|---|---|---|---|---|---|---|"]
    for obj, r in record["objects"].items():
        lines.append(f"| {obj} | {r['candidates']} | {r['patches']} | {r['unseen']} ({100 * r['unseen'] / r['patches']:.1f} %) "
                     f"| {r['unseen_down_at_table']} ({r['down_at_table']}) | {r['unseen_vertical']} | {r['unseen_other']} |")
    return "\n".join(lines)


def micro(repeats: int = 5) -> str:
    """Medians (over ``repeats`` batches) of the building blocks' costs, on the fixed fandisk cell."""
    import trimesh

    from vcpp_arm.collision import Cell, CollisionChecker
    from vcpp_arm.ik import ArmIK
    from vcpp_arm.motion import MotionPlanner
    from vcpp_arm.robot import homogeneous, load_arm, rpy_matrix
    from vcpp_arm.timing import Limits, plan_segment, segment_lower_bound_s

    arm = load_arm(tool=homogeneous(rpy_matrix(np.deg2rad([0.0, -30.0, 0.0])), [0.0, 0.0, 0.26]))
    part = trimesh.creation.box(extents=(0.24, 0.47, 0.30))
    part.apply_translation([0.9, 0.0, 0.85])
    checker = CollisionChecker(arm, Cell(part=part, table_center_xy_m=(0.9, 0.0), table_radius_m=0.3, table_height_m=0.7))
    lim = Limits(velocity=arm.velocity_rad_s, acceleration=arm.acceleration_rad_s2, jerk=arm.jerk_rad_s3)
    rng = np.random.default_rng(0)
    qs = rng.uniform(arm.lower_rad, arm.upper_rad, (200, 6))
    poses = [arm.flange_pose(q) for q in qs]
    analytic, numeric = ArmIK(arm), ArmIK(arm, force_numeric=True)
    free = [q for q in qs if checker.free(q)]
    planner = MotionPlanner(checker, lim, rng)
    big = rng.uniform(-3, 3, (1000, 6))

    def per_call(fn, items):
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            for x in items:
                fn(x)
            times.append((time.perf_counter() - t0) / len(items))
        return statistics.median(times)

    def lb_pairs(_):
        segment_lower_bound_s(big[:, None], big[None, :], lim)

    rows = [
        ("analytic IK, all branches (per pose)", per_call(lambda T: analytic.solve_flange(T, rng), poses), "ms"),
        ("numeric IK, 16 restarts (per pose)", per_call(lambda T: numeric.solve_flange(T, rng), poses[:10]), "ms"),
        ("collision check (per configuration)", per_call(checker.free, qs), "us"),
        ("ruckig 6-DOF rest-to-rest segment", per_call(lambda i: plan_segment(qs[i], qs[i + 1], lim), range(199)), "us"),
        ("closed-form lower bound (per pair, 1e6 pairs)", per_call(lb_pairs, [0]) / 1e6, "us"),
        ("connect (straight or RRT-connect) between free configurations",
         per_call(lambda i: planner.connect(free[i], free[i + 1]), range(min(30, len(free) - 1))), "ms"),
    ]
    scale = {"ms": 1e3, "us": 1e6}
    lines = ["| operation | median |", "|---|---|"]
    lines += [f"| {name} | {value * scale[unit]:.3g} {unit} |" for name, value, unit in rows]
    lines.append(f"\nconnect: {planner.stats}")
    return "\n".join(lines)


def sweep_run(plugins, prep: dict, case: dict, cell: dict, cap: int, table: str, trials: int, ga: dict,
              seed: int) -> dict:
    """Every FULL_IK solver at one cap, each trial on a fresh travel model with no motions planned
    yet, so its planning time is what a user's first plan costs (model + bound table + solve).
    ``table``: "auto" (the travel model's own rule), "on" / "off" (all-pairs bound table forced)."""
    import vcpp_arm.travel as arm_travel

    platform = speed_platform(plugins, prep, case["tt"])
    saved = arm_travel.FULL_BOUNDS_MAX_NODES
    arm_travel.FULL_BOUNDS_MAX_NODES = {"auto": saved, "on": 10**9, "off": 0}[table]
    row = {"cap": cap, "table": table, "solvers": {}}
    try:
        for name in FULL_IK:
            r = {"T_all": [], "N_all": [], "solve_all": [], "seeds": [], "model_s": []}
            for trial in range(trials):
                t0 = time.perf_counter()
                travel = capped_travel(platform, prep["scene"], cell["cands"], prep["ctx"], cap, cache={})
                r["model_s"].append(time.perf_counter() - t0)
                problem = CoverProblem(visibility=cell["vis"], requirement=cell["requirement"],
                                       candidates=cell["cands"], travel=travel)
                r.update(one_trial(plugins, name, problem, travel, trial, ga, seed, r))
                if r.get("missing"):
                    break
                r["solve_all"][-1] += r["model_s"][-1]  # planning time = model + solve
                r["solve_s"] = statistics.mean(r["solve_all"])
                r.setdefault("planned_pairs", []).append(int(travel.planned_pairs))
                print(f"    cap {cap:2d} table {table:4s} {name:14s} T={r['T_all'][-1]:.2f} s N={r['N_all'][-1]} "
                      f"planning {r['solve_all'][-1]:.1f} s", flush=True)
            row["solvers"][name] = r
        row["nodes"] = int(len(travel.node_candidate))
        row["bound_table"] = travel._bounds is not None
        row["bound_table_mb"] = (row["nodes"] + 1) ** 2 * 8 / 1e6
    finally:
        arm_travel.FULL_BOUNDS_MAX_NODES = saved
    return row


def choose_cap(rows: list[dict]) -> int:
    """CAP_RULE on the "auto" rows."""
    best_t = {r["cap"]: min(statistics.mean(s["T_all"]) for s in r["solvers"].values() if s.get("T_all"))
              for r in rows if r["table"] == "auto"}
    least = min(best_t.values())
    return min(c for c, t in best_t.items() if t <= 1.01 * least)


def cap_sweep(plugins, args, ga: dict, preps: dict, save, out: dict) -> dict:
    """Cycle time and planning time against the full-IK cap on ``--sweep-cases`` (per viewpoint on
    a fixed table, per table angle on the turntable); the all-pairs bound table forced the other
    way at the largest cap."""
    for name in args.sweep_cases:
        case = CASES[name]
        caps, default = (SWEEP_ANGLE, IK_PER_ANGLE) if case["tt"] else (SWEEP_FIXED, FIXED_CLUSTER)
        if "chosen" in out.get(name, {}):
            continue
        prep = get_prep(plugins, preps, name, args)
        cell = cell_inputs(plugins, prep, args.sweep_size, args.ratio or case["ratio"])
        clusters = capped_travel(speed_platform(plugins, prep, case["tt"]), prep["scene"], cell["cands"],
                                 prep["ctx"], max(caps))
        sizes = np.bincount(clusters.node_candidate)
        print(f"{name}: cap sweep at {args.sweep_size} candidates (cluster sizes at cap {max(caps)}: "
              f"mean {sizes.mean():.1f}, max {sizes.max()})", flush=True)
        rec = {"candidates": args.sweep_size, "sampled": prep["sampled"], "ratio": cell["requirement"].ratio,
               "delta_of_coverable": cell["delta"], "coverable": cell["coverable"],
               "trials": args.sweep_trials, "ga": dict(ga), "cap_per": "table angle" if case["tt"] else "viewpoint",
               "cluster_sizes_at_largest_cap": {"mean": float(sizes.mean()), "max": int(sizes.max()),
                                                "at_cap": int(np.sum(sizes >= max(caps) * (5 if case["tt"] else 1)))},
               "load_start": os.getloadavg()[0], "commit": COMMIT, "previous_default": default, "rows": []}
        out[name] = rec
        for cap in caps:
            if DEADLINE[0] and time.time() > DEADLINE[0]:
                rec["cut"] = f"--stop-at reached before cap {cap}"
                break
            rec["rows"].append(sweep_run(plugins, prep, case, cell, cap, "auto", args.sweep_trials, ga, args.seed))
            save(caps=out)
        last = rec["rows"][-1]  # the bound table forced the other way at the largest cap that ran
        if not (DEADLINE[0] and time.time() > DEADLINE[0]):
            rec["rows"].append(sweep_run(plugins, prep, case, cell, last["cap"], "off" if last["bound_table"] else "on",
                                         args.sweep_trials, ga, args.seed))
        rec["chosen"], rec["rule"] = choose_cap(rec["rows"]), CAP_RULE
        rec["load_end"] = os.getloadavg()[0]
        print(f"  chosen cap: {rec['chosen']} ({CAP_RULE})", flush=True)
        save(caps=out)
    return out


def chosen_caps(sweep: dict) -> dict:
    """{"fixed": cap, "angle": cap} from sweep records (the defaults where a kind was not swept);
    where several cases of a kind were swept, the largest of their chosen caps (no swept case
    gets fewer joint vectors than its own sweep chose)."""
    chosen = {}
    for name, rec in sweep.items():
        if "chosen" in rec:
            chosen.setdefault("angle" if CASES[name]["tt"] else "fixed", []).append(rec["chosen"])
    return {"fixed": FIXED_CLUSTER, "angle": IK_PER_ANGLE} | {kind: max(caps) for kind, caps in chosen.items()}


def get_prep(plugins, preps: dict, name: str, args) -> dict:
    """The object's prepared pool (one per object: a turntable object's HS and LS share it)."""
    case = CASES[name]
    if case["object"] not in preps:
        sampled = int(args.pool_factor * max(args.sizes))
        cache = args.prep_cache / f"{case['object']}.pkl" if args.prep_cache else None
        prep = prepare(plugins, case, sampled, args.patches, args.seed, cache)
        print(f"{case['object']}: {prep['sampled']} sampled, {len(prep['valid'])} IK-valid "
              f"(filter {prep['timings']['filter_s']:.1f} s)", flush=True)
        preps[case["object"]] = prep
    return preps[case["object"]]


DEADLINE = [0.0]  # epoch seconds after which no new solver trial starts (--stop-at)


class Deadline(Exception):
    pass


class Record:
    """The results file, rewritten after every solver trial; ``running`` marks the trial in progress
    so that a resumed run records a trial that killed the process (e.g. a C assert) as failed."""

    def __init__(self, path: Path | None, resume: bool):
        self.path = path
        self.data = json.loads(path.read_text()) if resume and path and path.exists() else {}
        stuck = self.data.pop("_running", None)
        if stuck:
            name, size, key, solver, trial = stuck
            entry = next(e for e in self.data[name] if e["candidates"] == size)
            entry[key][solver].update(missing=True, error=f"the process died in trial {trial} (see the log)")
            print(f"resume: {name} {size} {key} {solver} trial {trial} died, recorded as failed", flush=True)

    def entry(self, name: str, size: int) -> dict:
        sizes = self.data.setdefault(name, [])
        found = next((e for e in sizes if e["candidates"] == size), None)
        if found is None:
            found = {"candidates": size}
            sizes.append(found)
            sizes.sort(key=lambda e: e["candidates"])
        return found

    def save(self, running=None, caps=None) -> None:
        if caps is not None:
            self.data["_cap_sweep"] = caps
        if running is not None:
            self.data["_running"] = running
        else:
            self.data.pop("_running", None)
        if self.path:
            tmp = self.path.with_suffix(".tmp")
            tmp.write_text(json.dumps(self.data, indent=1, default=float))
            tmp.replace(self.path)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", nargs="*", default=ORDER, choices=ORDER)
    ap.add_argument("--sizes", nargs="*", type=int, default=[200, 300, 400])
    ap.add_argument("--trials", type=int, default=10, help="trial passes over every case and size (trial-major)")
    ap.add_argument("--patches", type=int, default=600)
    ap.add_argument("--population", type=int, default=300,
                    help="GA population (ours: chapters 7-8 give no GA size; chapter 4's is 2,000)")
    ap.add_argument("--generations", type=int, default=100,
                    help="GA generations (sec. 7.4.4: the RKGA converges before 100; chapter 4's is 240)")
    ap.add_argument("--solvers", nargs="*", default=None)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--full-ik", nargs="*", default=FULL_IK, help="solvers run again on the full IK set")
    ap.add_argument("--exact-rounds", type=int, default=None, help="solvers' exact re-searches (default: theirs)")
    ap.add_argument("--pool-factor", type=float, default=2.5, help="sampled / wanted candidates")
    ap.add_argument("--ratio", type=float, default=None, help="coverage ratio (default: per case, see CASES)")
    ap.add_argument("--resume", action="store_true", help="keep the trials --out already holds")
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--cap-sweep", action="store_true",
                    help="first measure cycle and planning time against the full-IK cap (--sweep-cases), "
                         "then run the cases with the caps it chooses")
    ap.add_argument("--sweep-cases", nargs="+", default=["fixed-fandisk", "turntable-obj4-bunny-HS"])
    ap.add_argument("--sweep-only", action="store_true", help="stop after the cap sweep")
    ap.add_argument("--prep-cache", type=Path, default=None,
                    help="folder of realised pools (pickles) to reuse or write, one per object")
    ap.add_argument("--prep-only", action="store_true", help="only prepare the cases' objects (fills --prep-cache)")
    ap.add_argument("--caps-from", nargs="*", type=Path, default=None,
                    help="records of earlier cap sweeps whose chosen caps the cases use")
    ap.add_argument("--cap", nargs=2, action="append", default=[], metavar=("KIND", "CAP"),
                    help="override a swept cap: fixed|angle N (recorded beside the sweep's choice)")
    ap.add_argument("--sweep-size", type=int, default=200)
    ap.add_argument("--sweep-trials", type=int, default=2)
    ap.add_argument("--stop-at", default=None, help="HH:MM (local time): start no solver trial after it")
    ap.add_argument("--format", type=Path, nargs="+", default=None,
                    help="only print the tables of results files (case, cap sweep and --interpolation records)")
    ap.add_argument("--into", type=Path, default=None,
                    help=f"with --format: write them into this file's {ARM_BLOCK} block (BENCHMARKS.md)")
    ap.add_argument("--missions", nargs="*", default=[], help="--interpolation: also these missions' cycles")
    ap.add_argument("--micro", action="store_true", help="only time IK, collision, ruckig, bounds, motions")
    ap.add_argument("--coverable", action="store_true",
                    help="only count, per object, the patches no valid candidate sees (writes --out)")
    ap.add_argument("--interpolation", action="store_true",
                    help="only re-interpolate the demo cycle at 1 kHz (cubic, quintic) against its limits")
    args = ap.parse_args(argv)
    if args.interpolation:
        print(interpolation(args.out, args.missions))
        return 0
    if args.micro:
        print(micro())
        return 0
    if args.format:
        text = report(args.format)
        if args.into:
            from bench_viewplan import write_block

            write_block(args.into, ARM_BLOCK, text)
        else:
            print(text)
        return 0
    if args.coverable:
        record = unseen_patches(load_plugins(), args)
        if args.out:
            args.out.write_text(json.dumps(record, indent=1))
        print(unseen_table(record))
        return 0
    if args.stop_at:
        hh, mm = map(int, args.stop_at.split(":"))
        now = time.localtime()
        DEADLINE[0] = time.mktime(now[:3] + (hh, mm, 0) + now[6:])
    plugins = load_plugins()
    ga = {"population": args.population, "generations": args.generations}
    if args.exact_rounds is not None:
        ga["exact_rounds"] = args.exact_rounds
    record, preps = Record(args.out, args.resume), {}
    if args.prep_only:
        for name in sorted(args.cases, key=ORDER.index):
            get_prep(plugins, preps, name, args)
        return 0
    sweep = dict(record.data.get("_cap_sweep", {}))
    for path in args.caps_from or []:
        sweep |= json.loads(path.read_text()).get("_cap_sweep", {})
    if args.cap_sweep:
        sweep = cap_sweep(plugins, args, ga, preps, record.save, sweep)
        if args.sweep_only:
            return 0
    caps = chosen_caps(sweep)
    record.data["_caps"] = caps | {"from": [str(p) for p in args.caps_from or []] or "this record"}
    for kind, cap in args.cap:
        if kind not in caps:
            raise SystemExit(f"--cap: kind must be fixed or angle, got {kind}")
        record.data["_caps"].setdefault("overridden", {})[kind] = {"swept": caps[kind], "used": int(cap)}
        caps[kind] = int(cap)
    record.data["_caps"] |= {k: caps[k] for k in ("fixed", "angle")}
    print(f"full-IK caps: {caps['fixed']} per viewpoint (fixed table), {caps['angle']} per table angle", flush=True)
    cases = sorted(args.cases, key=ORDER.index)
    try:
        for trial in range(args.trials):
            for name in cases:
                prep = get_prep(plugins, preps, name, args)
                for size in args.sizes:
                    print(f"trial {trial}: {name} {size} candidates ({time.strftime('%H:%M:%S')}, "
                          f"load {os.getloadavg()[0]:.1f})", flush=True)
                    run_cell_trial(plugins, prep, name, size, trial, args, ga, caps, record.entry(name, size),
                                   record.save)
    except Deadline as stop:
        print(f"stopped: {stop}", flush=True)
        for name in cases:  # a cell cut inside its trial: the trials every solver finished
            for entry in record.data.get(name, []):
                done = [len(r["T_all"]) for k in ("solvers", "solvers_full_ik") for r in entry.get(k, {}).values()
                        if not r.get("missing")]
                entry["trials"] = min(done) if done else 0
        record.save(running=None)
    print(markdown({k: v for k, v in record.data.items() if not k.startswith("_")}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
