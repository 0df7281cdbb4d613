"""Benchmark the sequencing solvers on UAV missions: total mission time, viewpoints, planning time.

Each seed re-samples the mission's candidates (the mission seed is replaced); every solver then
gets the same CoverProblem with a fresh multirotor travel model (so no solver profits from legs
another one planned), and its ordered selection is flown through ``platform.route``: the
reported mission time is the route's (exact legs, hover time included).

    python tools/bench_sequencing.py                       # 10 seeds, both missions, all solvers
    python tools/bench_sequencing.py --seeds 3 --solvers lkh cover-lkh-ls --population 300
    python tools/bench_sequencing.py --solvers rkga-sctsp:seed_cover=greedy   # options per solver
    python tools/bench_sequencing.py --tour-1000           # only the 1,000-viewpoint LKH tour
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
MISSIONS = [ROOT / "missions/01_box_inspection.toml", ROOT / "missions/20_helsinki_building.toml"]
SOLVERS = ["greedy", "lkh", "cover-lkh-ls", "rkga-sctsp", "rkga-scgtsp", "rkga-tsp",
           "ga-scp+ga-tsp", "greedy-scp+gtsp"]


def uav_problem(path: Path, seed: int, plugins, overrides: dict | None = None, requirement=None):
    """(mission, stages, scene, candidates, visibility, ctx) for the mission with ``seed``
    (``requirement``: a vcpp Requirement replacing the mission's)."""
    from vcpp import pipeline
    from vcpp.model.mission import load_mission
    from vcpp.stages import PatchProblem, SamplingProblem, visibility_matrix

    mission = dataclasses.replace(load_mission(path), seed=seed)
    if requirement is not None:
        mission = dataclasses.replace(mission, requirement=requirement)
    stages = pipeline.build_stages(mission, plugins)
    for kind, options in (overrides or {}).items():
        stages[kind] = type(stages[kind])(dataclasses.replace(stages[kind].options, **options))
    ctx = pipeline.context(mission)
    scene = pipeline.build_scene(mission, stages, ctx)
    patches = stages["patches"].patch(PatchProblem(scene=scene), ctx)
    platform = stages["platform"]
    sampling = SamplingProblem(scene=scene, patches=patches, camera=mission.camera,
                               requirement=mission.requirement,
                               admissible=lambda p: platform.admissible(scene, p))
    cands = stages["sampler"].sample(sampling, ctx)
    cands = cands.subset(np.flatnonzero(platform.filter(scene, cands, ctx)))
    vis = visibility_matrix(stages["visibility"], scene, patches, mission.camera, cands, ctx)
    return mission, stages, scene, cands, vis, ctx


def run_solver(name: str, options: dict, mission, stages, scene, cands, vis, seed: int, plugins) -> dict:
    from vcpp.options import parse_options
    from vcpp.pipeline import resolve_uses
    from vcpp.stages import CoverProblem, StageContext

    name, _, extra = name.partition(":")  # "rkga-sctsp:seed_cover=greedy,population=300"
    cls = plugins.solvers.get(name)
    table = {k: v for k, v in options.items() if k in cls.Options.__dataclass_fields__}
    for item in filter(None, extra.split(",")):
        key, _, value = item.partition("=")
        table[key] = int(value) if value.isdigit() else value
    solver = cls(parse_options(cls.Options, table, name))
    platform = stages["platform"]
    ctx = StageContext(mission_dir=mission.directory, rng=np.random.default_rng(seed),
                       stages=resolve_uses({name: solver}, plugins.registries))
    travel = platform.travel_model(scene, cands, ctx)
    problem = CoverProblem(visibility=vis, requirement=mission.requirement, candidates=cands,
                           travel=travel if cls.sequencing else None)
    start, cpu = time.perf_counter(), time.process_time()
    sel = solver.solve(problem, ctx)
    solve_s, solve_cpu_s = time.perf_counter() - start, time.process_time() - cpu
    start = time.perf_counter()
    route = platform.route(scene, cands, sel, travel, ctx)
    route_s = time.perf_counter() - start
    return {"solver": name + (f":{extra}" if extra else ""), "seed": seed, "mission_s": route.total_s, "viewpoints": len(route.order),
            "objective_s": sel.objective if cls.sequencing else None, "solve_s": solve_s,
            "solve_cpu_s": solve_cpu_s,
            "route_s": route_s, "planning_s": solve_s + route_s,
            "exact_legs": int(getattr(travel, "exact_calls", 0))}


def summarise(rows: list[dict]) -> str:
    by: dict[tuple[str, str], list[dict]] = {}
    for r in rows:
        by.setdefault((r["mission"], r["solver"]), []).append(r)
    lines = ["| mission | solver | mission time s (mean ± std) | viewpoints | planning s (median) | solver CPU s (median) | exact legs |",
             "|---|---|---|---|---|---|---|"]
    for (mission, solver), rs in by.items():
        t = [r["mission_s"] for r in rs]
        sd = statistics.stdev(t) if len(t) > 1 else 0.0
        lines.append(f"| {mission} | {solver} | {statistics.mean(t):.1f} ± {sd:.1f} | "
                     f"{statistics.mean(r['viewpoints'] for r in rs):.1f} | "
                     f"{statistics.median(r['planning_s'] for r in rs):.2f} | "
                     f"{statistics.median(r.get('solve_cpu_s', float('nan')) for r in rs):.2f} | "
                     f"{statistics.median(r['exact_legs'] for r in rs):.0f} |")
    return "\n".join(lines)


VS_LKH_MISSIONS = ["30_helsinki_building_uav_missions.toml", "31_village_sorties_geofence.toml",
                   "32_street_detours_rkga_sctsp.toml"]
SEQUENCING = ["lkh", "cover-lkh-ls", "rkga-sctsp", "rkga-scgtsp", "rkga-tsp", "greedy-scp+ga-tsp",
              "ga-scp+ga-tsp", "greedy-scp+gtsp", "tsp"]
VS_LKH_GA = {"population": 100, "generations": 80, "stall_generations": 20}
"""GA settings for the --vs-lkh runs (a mission's own [solver] table is used for its own solver)."""


def lkh_reference_s(travel, nodes) -> float:
    """Exact travel of LKH-3's tour (elkai's public API, 10 runs, exact legs between every pair
    of these nodes and home): an independent tour of the same viewpoints."""
    import elkai
    from vcpp.stages import HOME

    ids = np.r_[np.asarray(nodes, int), HOME]
    a, b = np.meshgrid(ids, ids, indexing="ij")
    exact = np.asarray(travel.travel_s(a.ravel(), b.ravel()), float).reshape(a.shape)
    np.fill_diagonal(exact, 0.0)
    if len(nodes) < 3:
        return float(exact[-1, :-1].sum() + exact[:-1, -1].sum())
    cycle = elkai.DistanceMatrix(np.rint(exact * 1000).astype(int).tolist()).solve_tsp(runs=10)
    return float(exact[cycle[:-1], cycle[1:]].sum())


def vs_lkh(plugins, solvers, log, missions=VS_LKH_MISSIONS) -> list[dict]:
    """Every sequencing solver on missions 30-32 (their own seeds and candidates): its final tour's
    exact travel against LKH-3's on the same nodes and exact legs; and the routed mission."""
    import tomllib

    rows = []
    for name in missions:
        path = ROOT / "missions" / name
        table = tomllib.loads(path.read_text())
        mission, stages, scene, cands, vis, _ = uav_problem(path, table.get("seed", 0), plugins)
        rows += vs_lkh_case(plugins, solvers, log, path.stem, mission, stages, scene, cands, vis, dict(table["solver"]))
    return rows


def vs_lkh_case(plugins, solvers, log, label, mission, stages, scene, cands, vis, own: dict,
                extra: dict | None = None) -> list[dict]:
    """Every solver of ``solvers`` on one instance (``own``: the mission's [solver] table, used
    for that solver; the others get VS_LKH_GA where they take it, plus ``extra``)."""
    from vcpp.options import parse_options
    from vcpp.pipeline import resolve_uses
    from vcpp.stages import CoverProblem, StageContext

    rows = []
    own = dict(own)
    own_name = own.pop("name", None)
    for solver in solvers:
        solver, _, given = solver.partition(":")  # "cover-lkh-ls:time_limit_s=1e9"
        cls = plugins.solvers.get(solver)
        fields = cls.Options.__dataclass_fields__
        opts = own if solver == own_name else {k: v for k, v in {**VS_LKH_GA, **(extra or {})}.items() if k in fields}
        opts = {**opts, **{k: float(v) for k, _, v in (i.partition("=") for i in filter(None, given.split(",")))}}
        solver_stage = cls(parse_options(cls.Options, opts, solver))
        ctx = StageContext(mission_dir=mission.directory, rng=np.random.default_rng(mission.seed),
                           stages=resolve_uses({solver: solver_stage}, plugins.registries))
        travel = stages["platform"].travel_model(scene, cands, ctx)
        problem = CoverProblem(visibility=vis, requirement=mission.requirement, candidates=cands, travel=travel)
        start, cpu = time.perf_counter(), time.process_time()
        sel = solver_stage.solve(problem, ctx)
        solve_s, cpu_s = time.perf_counter() - start, time.process_time() - cpu
        ref = lkh_reference_s(travel, sel.nodes)
        route = stages["platform"].route(scene, cands, sel, travel, ctx)
        row = {"mission": label, "solver": solver + (f":{given}" if given else ""), "candidates": len(cands), "patches": vis.shape[1],
               "options": opts, "viewpoints": len(sel.chosen), "stopped_on_time": sel.info.get("stopped_on_time"),
               "travel_s": sel.info["travel_s"], "lkh_reference_travel_s": ref,
               "excess_over_lkh_pct": 100.0 * (sel.info["travel_s"] - ref) / ref if ref > 0 else 0.0,
               "own_tour_travel_s": sel.info.get("own_tour_travel_s"), "final_tour": sel.info.get("final_tour"),
               "mission_s": route.total_s, "sorties": len(route.flight.sorties) if route.flight else 1,
               "solve_s": solve_s, "solve_cpu_s": cpu_s, "load_1min": __import__("os").getloadavg()[0]}
        rows.append(row)
        log.write(json.dumps(row) + "\n")
        log.flush()
        print(json.dumps(row), file=sys.stderr, flush=True)
    return rows


def vs_lkh_table(rows) -> str:
    lines = ["| mission | solver | viewpoints | solver's own tour s | final tour s | LKH-3 on the same viewpoints s | "
             "final over LKH % | mission s (route) | solve s / CPU s |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        own = r["own_tour_travel_s"]
        lines.append(f"| {r['mission']} | {r['solver']} | {r['viewpoints']} | {own:.1f} | {r['travel_s']:.1f} | "
                     f"{r['lkh_reference_travel_s']:.1f} | {r['excess_over_lkh_pct']:+.2f} | {r['mission_s']:.1f} | "
                     f"{r['solve_s']:.1f} / {r['solve_cpu_s']:.1f} |")
    return "\n".join(lines)


def scene_1000(plugins, multiplicity: int = 1):
    """The 1,000-viewpoint scene of ``tour_1000``: mission 01's box, 1,800 patches, seed 1, its
    first 1,000 candidates; ``multiplicity`` > 1 asks every patch to be seen that often on
    SCENE_1000_RATIO of the surface (covers of tens of viewpoints instead of 8-9)."""
    from vcpp.model.requirement import Requirement

    req = None if multiplicity == 1 else Requirement(multiplicity=multiplicity, ratio=SCENE_1000_RATIO)
    mission, stages, scene, cands, vis, _ = uav_problem(MISSIONS[0], 1, plugins, {"patches": {"target_patches": 1800}},
                                                        requirement=req)
    keep = np.arange(min(1000, len(cands)))
    return mission, stages, scene, cands.subset(keep), vis[keep]


SCENE_1000_RATIO = 0.95
"""Share of the box seen ``--multiplicity`` times in the 1,000-candidate scene (its base and
grazing patches are seen by few candidates)."""


LARGE = {"mission": "30_helsinki_building_uav_missions.toml", "multiplicity": 3, "ratio": 0.95}
"""A ~150-viewpoint set on a real OSM building (issue 15: three campus buildings, 159 viewpoints,
180 s in cover-lkh-ls): mission 30's Helsinki building seen 3 times on 95 % of its surface."""


def tour_1000(plugins) -> dict:
    """Time to plan a 1,000-viewpoint tour with LKH-3 on the multirotor's travel model."""
    from vcpp.stages import StageContext
    from vcpp_sequencing.costs import LazyCosts
    from vcpp_algorithms.lkh import tsp_order

    mission, stages, scene, cands, vis = scene_1000(plugins)
    travel = stages["platform"].travel_model(scene, cands, StageContext(mission_dir=ROOT, rng=np.random.default_rng(0)))
    out = {"viewpoints": len(cands)}
    start = time.perf_counter()
    costs = LazyCosts(travel)
    out["lower_bound_matrix_s"] = time.perf_counter() - start
    for trials in (100, None):
        start, cpu = time.perf_counter(), time.process_time()
        order = tsp_order(costs.matrix, max_trials=trials)
        out[f"lkh_s_max_trials_{trials}"] = time.perf_counter() - start
        out[f"lkh_cpu_s_max_trials_{trials}"] = time.process_time() - cpu
        out[f"tour_lower_bound_s_max_trials_{trials}"] = costs.tour_s(order)
    # the same LKH call on 1,000 uniform random points, to compare with the figures
    rng = np.random.default_rng(0)
    pts = rng.random((1001, 2)) * 1000.0
    start, cpu = time.perf_counter(), time.process_time()
    tsp_order(np.linalg.norm(pts[:, None] - pts[None], axis=2), max_trials=100)
    out["reference_random_1000_lkh_s"] = time.perf_counter() - start
    out["reference_random_1000_lkh_cpu_s"] = time.process_time() - cpu
    out["load_average_1min"] = __import__("os").getloadavg()[0]
    start = time.perf_counter()
    out["tour_exact_s"] = costs.tour_exact_s(order)
    out["exact_legs_s"] = time.perf_counter() - start
    return out


def main(argv: list[str] | None = None) -> int:
    from vcpp.plugins import load_plugins

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--missions", nargs="*", type=Path, default=MISSIONS)
    ap.add_argument("--solvers", nargs="*", default=SOLVERS)
    ap.add_argument("--population", type=int, default=None, help="GA population (default: thesis 2000)")
    ap.add_argument("--generations", type=int, default=None)
    ap.add_argument("--json", type=Path, default=None, help="write every run here")
    ap.add_argument("--tour-1000", action="store_true", help="only time the 1,000-viewpoint tour")
    ap.add_argument("--vs-lkh", type=Path, default=None, metavar="JSONL",
                    help="missions 30-32: every sequencing solver's final tour vs LKH-3 on its viewpoints (runs to JSONL)")
    ap.add_argument("--vs-lkh-missions", nargs="*", default=VS_LKH_MISSIONS, help="mission files for --vs-lkh")
    ap.add_argument("--vs-lkh-1000", type=Path, default=None, metavar="JSONL",
                    help="as --vs-lkh on the 1,000-viewpoint scene of --tour-1000 (appends)")
    ap.add_argument("--multiplicity", type=int, default=1,
                    help="with --vs-lkh-1000: every patch seen this often (on SCENE_1000_RATIO of the box)")
    ap.add_argument("--large", type=Path, default=None, metavar="JSONL",
                    help="cover-lkh-ls (and --solvers) on LARGE, ~150 viewpoints, vs LKH-3 (appends)")
    ap.add_argument("--table", type=Path, default=None, metavar="JSONL", help="only print the --vs-lkh table of a JSONL")
    args = ap.parse_args(argv)
    if args.table:
        print(vs_lkh_table([json.loads(x) for x in args.table.read_text().splitlines() if x.strip()]))
        return 0
    plugins = load_plugins()
    if args.vs_lkh:
        solvers = args.solvers if args.solvers != SOLVERS else SEQUENCING
        with args.vs_lkh.open("a") as log:  # appends: one file may collect several missions' runs
            print(vs_lkh_table(vs_lkh(plugins, solvers, log, args.vs_lkh_missions)))
        return 0
    if args.vs_lkh_1000 or args.large:
        from vcpp.model.requirement import Requirement

        if args.large:
            path = ROOT / "missions" / LARGE["mission"]
            req = Requirement(multiplicity=LARGE["multiplicity"], ratio=LARGE["ratio"])
            mission, stages, scene, cands, vis, _ = uav_problem(path, 30, plugins, requirement=req)
            label, solvers, out = f"{path.stem} gamma {req.multiplicity}", args.solvers if args.solvers != SOLVERS else ["cover-lkh-ls"], args.large
        else:
            mission, stages, scene, cands, vis = scene_1000(plugins, args.multiplicity)
            label = "scene_1000" + (f" gamma {args.multiplicity}" if args.multiplicity > 1 else "")
            solvers, out = args.solvers if args.solvers != SOLVERS else SEQUENCING, args.vs_lkh_1000
        with out.open("a") as log:
            print(vs_lkh_table(vs_lkh_case(plugins, solvers, log, label, mission, stages, scene, cands, vis, {})))
        return 0
    if args.tour_1000:
        print(json.dumps(tour_1000(plugins), indent=1))
        return 0
    options = {k: v for k, v in (("population", args.population), ("generations", args.generations)) if v}
    rows = []
    for path in args.missions:
        for seed in range(1, args.seeds + 1):
            mission, stages, scene, cands, vis, _ = uav_problem(path, seed, plugins)
            for name in args.solvers:
                row = run_solver(name, options, mission, stages, scene, cands, vis, seed, plugins)
                row.update(mission=path.stem, candidates=len(cands), patches=vis.shape[1])
                rows.append(row)
                print(json.dumps(row), file=sys.stderr, flush=True)
    if args.json:
        args.json.write_text(json.dumps({"options": options, "runs": rows}, indent=1))
    print(summarise(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
