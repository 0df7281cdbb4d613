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
import statistics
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
from vcpp.stages import CoverProblem, SamplingProblem, StageContext, tour_time_s, visibility_matrix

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
# every case; where the candidate set cannot reach it, the largest ratio it reaches (recorded).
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
# the thesis's tables in order (7.2, 7.3, 8.2-8.5 HS), then the LS variants
ORDER = ["fixed-fandisk", "fixed-bunny"] + [f"turntable-{n[0]}-HS" for n in CH8_OBJECTS] + \
        [f"turntable-{n[0]}-LS" for n in CH8_OBJECTS]
FIXED_CLUSTER = 8       # full IK set on the fixed table: the 8 free joint vectors quickest from home
IK_PER_ANGLE = 2        # on the turntable: 5 table angles x 2 joint vectors (<= 4,000 nodes at 400)

CAMERA = Camera.from_fov(width_px=536, height_px=371, hfov_deg=30.0, vfov_deg=21.0, depth_min_m=0.4,
                         depth_max_m=1.0, max_incidence_rad=np.radians(75.0))          # thesis Table 7.1


def stage(plugins, kind, name, options):
    cls = plugins.registries[kind].get(name)
    return cls(parse_options(cls.Options, options, f"{kind}.{name}"))


def prepare(plugins, case: dict, sizes: list[int], patches_n: int, seed: int, pool_factor: float = 2.5) -> dict:
    """Scene, patches, candidate pool and the shared travel model of one case."""
    timings = {}
    ctx = StageContext(mission_dir=ROOT, rng=np.random.default_rng(seed))
    t0 = time.perf_counter()
    target = stage(plugins, "targets", "arm-cell", {
        "file": case["file"], "size_m": list(case["size"]), "rotate_deg": list(case["rot"]),
        "table_xy_m": [case["table"][0], 0.0], "table_radius_m": case["table"][1], "table_height_m": case["table"][2]})
    scene = target.build(ctx)
    patches = stage(plugins, "patchers", "uniform", {"target_patches": patches_n}).patch(scene, ctx)
    platform_opts = {"tool_rpy_deg": [0.0, -30.0, 0.0], "inspection_s": 1.0,
                     "cluster_size": FIXED_CLUSTER, "equal_clusters": False}
    if case["tt"]:
        platform_opts |= {"turntable": True, "turntable_speed_rad_s": case["tt"], "cluster_size": 5,
                          "equal_clusters": True, "ik_per_angle": IK_PER_ANGLE}
    platform = stage(plugins, "platforms", "arm", platform_opts)
    timings["scene_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    problem = SamplingProblem(scene=scene, patches=patches, camera=CAMERA, requirement=Requirement(multiplicity=1, ratio=case["ratio"]),
                              admissible=lambda p: platform.admissible(scene, p))
    pool = stage(plugins, "samplers", "dilation", {"count": int(pool_factor * max(sizes))}).sample(problem, ctx)
    timings["sample_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    realised = platform.realise(scene, pool, ctx)  # the valid views, rolled as the arm holds them
    timings["filter_s"] = time.perf_counter() - t0
    order = ctx.rng.permutation(len(realised))
    return dict(ctx=ctx, scene=scene, patches=patches, platform=platform, pool=realised, valid=order,
                timings=timings, sampled=len(pool))


def one_ik_travel(platform, scene, cands, ctx):
    """The travel model of the thesis's clusters, drawn from the full IK set: on the fixed table the
    joint vector quickest from home, on the turntable the quickest at each table angle."""
    from vcpp_arm.travel import ArmTravel

    setup = platform._setup
    keep = []
    for c in platform.clusters(scene, cands, ctx):
        if setup.arm.turntable is None:
            keep.append(c[:1])
        else:  # rows of one angle are consecutive, quickest from home first
            first = np.r_[True, np.abs(np.diff(c[:, -1])) > 0]
            keep.append(c[first])
    owner = np.concatenate([np.full(len(c), i) for i, c in enumerate(keep)])
    return ArmTravel(np.vstack(keep), owner, setup.home, setup.limits, setup.planner,
                     inspection_s=platform.options.inspection_s, cache=setup.motion_cache)


def reachable_ratio(vis, wanted: float) -> float:
    """``wanted``, or the largest ratio (in 0.1 % steps) that all candidates together reach."""
    union = Coverage.of(vis, np.arange(vis.shape[0]), Requirement(multiplicity=1, ratio=1.0)).covered_ratio
    return wanted if union >= wanted else float(np.floor(union * 1000.0) / 1000.0)


def run_size(plugins, prep: dict, size: int, solvers: list[str], trials: int, ga: dict, seed: int,
             requirement: Requirement, full_ik: list[str] = FULL_IK) -> dict:
    """Every solver on the thesis's clusters (one IK solution per viewpoint / per table angle),
    then the cluster-choosing solvers on the full IK set, all on the same candidates."""
    scene, platform, ctx = prep["scene"], prep["platform"], prep["ctx"]
    if len(prep["valid"]) < size:
        raise SystemExit(f"only {len(prep['valid'])} valid candidates, {size} asked")
    cands = prep["pool"].subset(np.sort(prep["valid"][:size]))
    t0 = time.perf_counter()
    vis = visibility_matrix(stage(plugins, "visibility_models", "pinhole", {}), scene, prep["patches"], CAMERA, cands, ctx)
    vis_s = time.perf_counter() - t0
    requirement = Requirement(multiplicity=1, ratio=reachable_ratio(vis, requirement.ratio))
    t0 = time.perf_counter()
    full = platform.travel_model(scene, cands, ctx)
    one = one_ik_travel(platform, scene, cands, ctx)
    travel_s = time.perf_counter() - t0
    out = {"candidates": size, "nodes": int(len(one.node_candidate)), "nodes_full_ik": int(len(full.node_candidate)),
           "visibility_s": vis_s, "travel_model_s": travel_s, "ratio": requirement.ratio, "trials": trials,
           "ga": dict(ga), "solvers": {}, "solvers_full_ik": {}}
    for key, travel, names in (("solvers", one, solvers), ("solvers_full_ik", full, full_ik)):
        problem = CoverProblem(visibility=vis, requirement=requirement, candidates=cands, travel=travel)
        for name in names:
            out[key][name] = run_solver(plugins, name, problem, travel, trials, ga, seed)
            r = out[key][name]
            tag = "full IK " if key == "solvers_full_ik" else ""
            if "T_avg" in r:
                print(f"    {tag}{name:20s} T={r['T_avg']:.2f}+-{r['T_std']:.2f} s N={r['N_avg']:.1f} "
                      f"({r['solve_s']:.1f} s/trial)", flush=True)
            else:
                print(f"    {tag}{name:20s} failed: {r.get('error')}", flush=True)
    out["planned_pairs"] = int(one.planned_pairs + full.planned_pairs)
    out["motions"] = dict(platform._setup.planner.stats)
    return out


def run_solver(plugins, name: str, problem: CoverProblem, travel, trials: int, ga: dict, seed: int) -> dict:
    if name not in plugins.solvers:
        return {"missing": True}
    fields = {f.name for f in dataclasses.fields(plugins.solvers.get(name).Options)}
    opts = {k: v for k, v in ga.items() if k in fields}  # GA settings for every solver that has them
    cycles, counts, walls = [], [], []
    for trial in range(trials):
        solver = stage(plugins, "solvers", name, opts)
        tctx = StageContext(mission_dir=ROOT, rng=np.random.default_rng(seed * 1000 + trial),
                            stages=resolve_uses({name: solver}, plugins.registries))
        t0 = time.perf_counter()
        try:
            sel = solver.solve(problem, tctx)
        except StageError as exc:  # e.g. too few candidates for the coverage ratio
            return {"missing": True, "error": str(exc)}
        walls.append(time.perf_counter() - t0)
        cycles.append(verify(problem, travel, sel))
        counts.append(len(sel.chosen))
    return summary(cycles, counts, walls)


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
                r = s["solvers"][name]
                cells += ["n/a"] * 3 if r.get("missing") else [f"{r['T_avg']:.2f}", f"{r['T_std']:.2f}", f"{r['N_avg']:.1f}"]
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
            mine = f"; cover-lkh-ls vs {thesis}: {100 * (t - ours['T_avg']) / t:+.1f}%" if ours else ""
            lines.append(f"- {case} {s['candidates']}: {thesis} shorter than {base}{mine}")
    return "\n".join(lines)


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
            lines.append(f"| {case} | {s['candidates']} | {100 * s['ratio']:.1f} % | {s['nodes']} / {s.get('nodes_full_ik', 'n/a')} "
                         f"| {thesis} {cell(a)} | {cell(b)} | {change(a, b)} | {cell(c)} | {cell(d)} | {change(c, d)} |")
    return "\n".join(lines)


def interpolation(out: Path | None) -> str:
    """The demo cycle re-interpolated at 1 kHz as joint_trajectory_controller does (cubic from
    positions + velocities, quintic with accelerations): worst ratio to the limits for points on a
    plain time grid and for the exporter's points (grid + every jerk switch)."""
    from vcpp_arm.demo import demo_route
    from vcpp_arm.interpolation import worst_ratios

    platform, _, _, route = demo_route()
    cycle, arm = route.joint_cycle.trajectory, platform._setup.arm
    rows, lines = [], ["| points | count | cubic: velocity / acceleration | quintic: velocity / acceleration |",
                       "|---|---|---|---|"]
    for rate in (20.0, 100.0, 1000.0):
        for knots in (False, True):
            t, q, v, a = cycle.sample(rate, knots=knots)
            w = worst_ratios(t, q, v, a, arm.lower_rad, arm.upper_rad, cycle.limits)
            rows.append({"rate_hz": rate, "knots": knots, "points": len(t), "worst": w})
            lines.append(f"| {rate:g} Hz{' + jerk switches' if knots else ''} | {len(t)} | "
                         f"{w['cubic']['velocity']:.9f} / {w['cubic']['acceleration']:.9f} | "
                         f"{w['quintic']['velocity']:.9f} / {w['quintic']['acceleration']:.9f} |")
    if out:
        out.write_text(json.dumps({"cycle_s": cycle.duration_s, "rows": rows}, indent=1))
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


def run_case(plugins, name: str, args, ga: dict, results: dict) -> None:
    """Every size of one case, the results file rewritten after each size (``--resume`` skips
    the sizes it already holds with at least as many trials)."""
    case = CASES[name]
    done = {s["candidates"]: s for s in results.get(name, []) if s.get("trials", 0) >= args.trials}
    todo = [s for s in args.sizes if s not in done]
    if not todo:
        return
    solvers = args.solvers or (TURNING if case["tt"] else FIXED)
    requirement = Requirement(multiplicity=1, ratio=args.ratio or case["ratio"])
    t0 = time.perf_counter()
    prep = prepare(plugins, case, args.sizes, args.patches, args.seed, args.pool_factor)
    print(f"{name}: {prep['sampled']} sampled, {len(prep['valid'])} IK-valid "
          f"(filter {prep['timings']['filter_s']:.1f} s)", flush=True)
    for size in todo:
        print(f"  {size} candidates", flush=True)
        r = run_size(plugins, prep, size, solvers, args.trials, ga, args.seed, requirement, args.full_ik)
        r["timings"] = prep["timings"]
        r["case_wall_s"] = time.perf_counter() - t0
        done[size] = r
        results[name] = [done[s] for s in sorted(done)]
        if args.out:
            args.out.write_text(json.dumps(results, indent=1, default=float))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", nargs="*", default=ORDER, choices=ORDER)
    ap.add_argument("--sizes", nargs="*", type=int, default=[200, 300, 400])
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--patches", type=int, default=600)
    ap.add_argument("--population", type=int, default=2000)
    ap.add_argument("--generations", type=int, default=240)
    ap.add_argument("--solvers", nargs="*", default=None)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--full-ik", nargs="*", default=FULL_IK, help="solvers run again on the full IK set")
    ap.add_argument("--exact-rounds", type=int, default=None, help="solvers' exact re-searches (default: theirs)")
    ap.add_argument("--pool-factor", type=float, default=2.5, help="sampled / wanted candidates")
    ap.add_argument("--ratio", type=float, default=None, help="coverage ratio (default: per case, see CASES)")
    ap.add_argument("--resume", action="store_true", help="keep the sizes --out already holds")
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--format", type=Path, default=None, help="only print the tables of a results file")
    ap.add_argument("--micro", action="store_true", help="only time IK, collision, ruckig, bounds, motions")
    ap.add_argument("--interpolation", action="store_true",
                    help="only re-interpolate the demo cycle at 1 kHz (cubic, quintic) against its limits")
    args = ap.parse_args(argv)
    if args.interpolation:
        print(interpolation(args.out))
        return 0
    if args.micro:
        print(micro())
        return 0
    if args.format:
        results = json.loads(args.format.read_text())
        print(markdown(results) + "\n\n" + gains(results))
        if any("solvers_full_ik" in s for sizes in results.values() for s in sizes):
            print("\n" + full_ik_table(results))
        return 0
    plugins = load_plugins()
    ga = {"population": args.population, "generations": args.generations}
    if args.exact_rounds is not None:
        ga["exact_rounds"] = args.exact_rounds
    results = json.loads(args.out.read_text()) if args.resume and args.out and args.out.exists() else {}
    for name in sorted(args.cases, key=ORDER.index):
        run_case(plugins, name, args, ga, results)
    print(markdown(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
