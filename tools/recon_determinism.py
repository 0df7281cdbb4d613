"""Is the `recon` check's SfM deterministic for a fixed seed, and is its verdict the truth?

Usage: python tools/recon_determinism.py MISSION --threads T --run K [--seeds 5] [--set KEY=VALUE ...]
           --cache DIR --jsonl FILE
       python tools/recon_determinism.py MISSION --cache DIR --remap DATABASE --remap-seed S
           [--remap-threads 1 2] [--runs 3] [--mapper KEY=VALUE ...] --jsonl FILE
       python tools/recon_determinism.py --format FILE

The mission is planned and its first `recon` check's images rendered exactly as `vcpp plan`
renders them (same generator, same first seed; kept in --cache). A batch runs pycolmap on those
images with seeds seed .. seed + seeds - 1 as the check does with `rematch = true` (SIFT once,
then per seed matching with its geometric verification and the mapper), extraction, matching and
mapper on T threads; K labels a repetition, so two batches with the same T are two runs of the
same seeds. Per seed the record keeps the verified inliers of every pair, the registered images,
the camera centres, the check's score (placed, recall, misplaced views, per-view errors after its
alignment) and, needing no alignment, each view's median relative-rotation error against the
plan (truth). Two runs of a seed are "identical" when pairs, registered images and point counts
agree and no camera centre moved by more than 1e-9 (model units).
--remap runs only the mapper, --runs times per thread count, on copies of one matched database
(a batch's work folder keeps them): the mapper's threads with the matching held fixed.
Records are JSON lines, appended; a batch already recorded is skipped (resumable)."""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import os
import shutil
import sys
import tempfile
import time
import tomllib
from pathlib import Path

import numpy as np
import pycolmap

from vcpp.model.mission import load_mission
from vcpp.outputs import write_outputs
from vcpp.pipeline import context, make_stage, run
from vcpp.plugins import load_plugins
from vcpp_recon import sfm
from vcpp_recon.align import rotation_errors_deg
from vcpp_recon.evaluate import evaluate
from vcpp_recon.names import ViewpointNames
from vcpp_recon.plan_input import load_plan
from vcpp_recon.predict import render_images, scaled_camera, subsample
from vcpp_recon.report import verdict


def pair_inliers(database: Path) -> dict[str, int]:
    """'a|b' -> verified inlier matches, for every pair COLMAP verified."""
    with pycolmap.Database.open(database) as db:
        names = {im.image_id: im.name for im in db.read_all_images()}
        pair_ids, geometries = db.read_two_view_geometries()
    out = {}
    for pair_id, g in zip(pair_ids, geometries):
        a, b = sorted(names[i] for i in pycolmap.pair_id_to_image_pair(pair_id))
        out[f"{a}|{b}"] = len(g.inlier_matches)
    return dict(sorted(out.items()))


def relative_rotation_errors_deg(plan, model) -> dict[str, float]:
    """Per registered view: the median, over the other registered views, of the angle between
    the model's and the plan's relative rotation (R_i^T R_j). Needs no alignment: the truth
    check of a misplaced view that no similarity fit can bias."""
    ids = ViewpointNames(plan.ids)
    views = [(k, ids.match(n)) for k, n in enumerate(model.names)]
    views = [(k, v) for k, v in views if v is not None]
    if len(views) < 2:
        return {}
    mk, pv = (np.array(x, int) for x in zip(*views))
    rm, rp = model.rotations[mk], plan.viewpoints.rotations[pv]
    out = {}
    for a in range(len(mk)):
        rel_m = np.einsum("ji,njk->nik", rm[a], rm)
        rel_p = np.einsum("ji,njk->nik", rp[a], rp)
        err = np.delete(rotation_errors_deg(rel_m, rel_p), a)
        out[plan.ids[pv[a]]] = float(np.median(err))
    return out


def one_run(plan, images: Path, names, camera, settings, seeds, work: Path, options) -> list[dict]:
    start = time.perf_counter()
    cpu0 = os.times()
    results = sfm.run_sfm(images, names, camera, plan.viewpoints.positions_m, work, settings, seeds)
    cpu1 = os.times()
    wall = time.perf_counter() - start
    limits = dict(min_registered_ratio=options.min_registered_ratio,
                  min_placed_ratio=options.min_placed_ratio, min_recall=options.min_recall)
    rows = []
    for r in results:
        m = evaluate(plan, r.models, options.score_settings()).metrics
        main = r.models[0] if r.models else None
        pairs = pair_inliers(work / f"database_{r.seed}.db")
        rows.append({
            "seed": r.seed, "failures": verdict(m, **limits), "registered": m["registered"],
            "placed": m["placed"], "models": m["models"], "points": m["points"],
            "recall": m["surface"][-1]["recall"], "misplaced": m["misplaced"], "missing": m["missing"],
            "recall_by_side": m["surface"][-1]["recall_by_side"],
            "views": [{k: v[k] for k in ("id", "status", "position_error_m", "rotation_error_deg",
                                         "fit_inlier")} for v in m["viewpoints"]],
            "alignment": None if m["alignment"] is None else {
                k: m["alignment"][k] for k in ("inlier_threshold_m", "inlier_sigma_m", "inliers",
                                               "outliers", "inlier_rms_m", "scale")},
            "relative_rotation_error_deg": {} if main is None else relative_rotation_errors_deg(plan, main),
            "registered_names": [] if main is None else list(main.names),
            "centres_model": [] if main is None else main.centres_m.tolist(),
            "pairs_sha1": hashlib.sha1(json.dumps(pairs).encode()).hexdigest(), "pair_inliers": pairs,
            "batch_wall_s": wall, "batch_cpu_s": (cpu1.user - cpu0.user) + (cpu1.system - cpu0.system)})
    return rows


def remap(args, plan, images: Path, options) -> list[dict]:
    """The mapper alone, ``--runs`` times per thread count, on copies of one matched database
    (--remap): what the mapper's threads do to one seed's model, with matching held fixed."""
    rows = []
    base = replace_mapper(options.sfm_settings(args.side), args.set_mapper)
    names = sorted(p.name for p in images.glob("vp*.png"))
    for threads in args.remap_threads:
        for k in range(args.runs):
            work = args.cache / f"remap_{args.remap.stem}_{args.remap_label}_t{threads}_r{k}"
            shutil.rmtree(work, ignore_errors=True)
            work.mkdir(parents=True)
            db = work / "database.db"
            shutil.copyfile(args.remap, db)
            settings = dataclasses.replace(base, map_threads=threads, seed=args.remap_seed)
            cpu0 = os.times()
            with sfm.quiet_colmap():
                found = sfm._map(db, images, work / "sparse", names, settings)
            cpu1 = os.times()
            models = [sfm.SparseModel.of(r) for r in found]
            m = evaluate(plan, models, options.score_settings()).metrics
            main = models[0] if models else None
            rows.append({"threads": threads, "run": k, "seed": args.remap_seed,
                         "label": args.remap_label, "mapper": dataclasses.asdict(settings.mapper),
                         "registered": m["registered"], "placed": m["placed"], "models": m["models"],
                         "points": m["points"], "recall": m["surface"][-1]["recall"],
                         "misplaced": m["misplaced"], "missing": m["missing"],
                         "relative_rotation_error_deg": {} if main is None else relative_rotation_errors_deg(plan, main),
                         "registered_names": [] if main is None else list(main.names),
                         "centres_model": [] if main is None else main.centres_m.tolist(),
                         "cpu_s": (cpu1.user - cpu0.user) + (cpu1.system - cpu0.system)})
            print(remap_line(rows[-1]), flush=True)
    return rows


def replace_mapper(settings, changes: dict):
    return dataclasses.replace(settings, mapper=dataclasses.replace(settings.mapper, **changes))


def remap_line(r: dict) -> str:
    bad = {k: round(v, 1) for k, v in r["relative_rotation_error_deg"].items() if v > 3}
    return (f"{r['label']} threads {r['threads']} run {r['run']}: reg {r['registered']} placed {r['placed']} "
            f"models {r['models']} points {r['points']} recall {r['recall']:.3f}"
            + (f" misplaced {r['misplaced']}" if r["misplaced"] else "")
            + (f" missing {r['missing']}" if r["missing"] else "")
            + (f" relative rotation error > 3 deg: {bad}" if bad else ""))


def bottleneck(pair_inliers: dict[str, int], views: int) -> tuple[int, list[str]]:
    """The largest k for which the pairs with >= k verified inliers still join all the images
    (the weakest link of the maximum spanning tree), and the smaller side that link holds on."""
    edges = sorted(((v, *k.split("|")) for k, v in pair_inliers.items()), reverse=True)
    parent: dict[str, str] = {}

    def root(x: str) -> str:
        while parent.setdefault(x, x) != x:
            x = parent[x]
        return x
    groups = views
    for v, a, b in edges:
        ra, rb = root(a), root(b)
        if ra != rb:
            members = [n for n in list(parent) if root(n) in (ra, rb)]
            sides = ([n for n in members if root(n) == ra], [n for n in members if root(n) == rb])
            parent[ra] = rb
            groups -= 1
            if groups == 1:
                return v, sorted(min(sides, key=len))
    return 0, []


def camera_errors(row: dict) -> str:
    errors = [v["position_error_m"] for v in row.get("views", ()) if v["position_error_m"] is not None]
    if not errors:
        return ""
    return f" camera error median {np.median(errors):.3f} m, largest {max(errors):.3f} m"


def same(a: dict, b: dict) -> dict:
    """How two runs of one seed differ."""
    moved = None
    if a["registered_names"] == b["registered_names"] and a["centres_model"]:
        moved = float(np.max(np.abs(np.array(a["centres_model"]) - np.array(b["centres_model"]))))
    diff_pairs = sum(a["pair_inliers"].get(k) != b["pair_inliers"].get(k)
                     for k in set(a["pair_inliers"]) | set(b["pair_inliers"]))
    identical = (diff_pairs == 0 and a["registered_names"] == b["registered_names"]
                 and a["points"] == b["points"] and moved is not None and moved <= 1e-9)
    return {"identical": identical, "pairs_differing": diff_pairs,
            "same_registered": a["registered_names"] == b["registered_names"],
            "points": [a["points"], b["points"]], "max_centre_change": moved,
            "verdicts": [not a["failures"], not b["failures"]]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mission", type=Path, nargs="?")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--threads", type=int, default=1, help="threads of extraction, matching and mapper")
    ap.add_argument("--run", type=int, default=0, help="label of this repetition of the batch")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="change a recon check option (TOML value)")
    ap.add_argument("--cache", type=Path, required=False,
                    help="keep the plan, renders and every batch's COLMAP work folder here")
    ap.add_argument("--jsonl", type=Path, help="append the batch here; a batch already there is skipped")
    ap.add_argument("--format", type=Path, help="print the summary of a --jsonl record")
    ap.add_argument("--remap", type=Path, metavar="DATABASE",
                    help="run only the mapper on copies of this matched database (needs --cache)")
    ap.add_argument("--remap-seed", type=int, default=0)
    ap.add_argument("--remap-label", default="remap")
    ap.add_argument("--remap-threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--runs", type=int, default=3, help="--remap: mapper runs per thread count")
    ap.add_argument("--mapper", action="append", default=[], metavar="KEY=VALUE",
                    help="--remap: change a sfm.MapperSettings field")
    args = ap.parse_args()
    if args.format:
        records = [json.loads(l) for l in args.format.read_text().splitlines() if l.strip()]
        batches = [r for r in records if "rows" in r]
        print(summary(batches) if batches else "")
        for r in records:
            for row in r.get("remap", []):
                print(remap_line(row))
        return 0
    overrides = {k: tomllib.loads(f"v = {v}")["v"] for k, _, v in (o.partition("=") for o in args.set)}
    key = {"mission": args.mission.name, "overrides": overrides, "threads": args.threads, "run": args.run}
    done = [json.loads(l) for l in args.jsonl.read_text().splitlines() if l.strip()] \
        if args.jsonl and args.jsonl.exists() else []
    if not args.remap and any({k: b[k] for k in key} == key and len(b.get("rows", ())) == args.seeds
                              for b in done):
        print(f"already recorded: {key}")
        return 0
    plugins = load_plugins()
    mission = load_mission(args.mission)
    spec = next(c for c in mission.checks if c.name == "recon")
    spec = dataclasses.replace(spec, options={**spec.options, **overrides})
    options = make_stage(plugins.checkers, spec).options
    load0 = os.getloadavg()[0]
    if args.remap:
        plan = subsample(load_plan(args.cache / "plan"), options.max_images)
        camera = scaled_camera(plan.camera, options.render_settings())
        args.side = max(camera.width_px, camera.height_px)
        args.set_mapper = {k: tomllib.loads(f"v = {v}")["v"] for k, _, v in (o.partition("=") for o in args.mapper)}
        rows = remap(args, plan, args.cache / f"images_{args.side}", options)
        with args.jsonl.open("a") as f:
            f.write(json.dumps({**key, "database": str(args.remap), "load_average": [load0, os.getloadavg()[0]],
                                "pycolmap": pycolmap.__version__, "remap": rows}) + "\n")
        return 0
    with tempfile.TemporaryDirectory(prefix="recon_det_") as tmp:
        cache = args.cache or Path(tmp)
        if not (cache / "plan" / "plan.json").exists():
            planned = run(dataclasses.replace(mission, checks=()), plugins)
            write_outputs(planned, cache / "plan", plugins)
        ctx = context(mission)  # the check's own generator: same first seed, same texture
        first = int(ctx.rng.integers(0, 2**31 - options.repeats))
        plan = subsample(load_plan(cache / "plan"), options.max_images)
        camera = scaled_camera(plan.camera, options.render_settings())
        side = max(camera.width_px, camera.height_px)
        images = cache / f"images_{side}"
        if images.exists():
            names = sorted(p.name for p in images.glob("vp*.png"))
        else:
            names = render_images(plan, camera, images, options.render_settings(), ctx.child_rng())
        seeds = tuple(first + k for k in range(args.seeds))
        settings = dataclasses.replace(options, threads=args.threads, map_threads=args.threads,
                                       rematch=True).sfm_settings(side)
        work = cache / f"work_{side}_{'_'.join(f'{k}{v}' for k, v in overrides.items())}_t{args.threads}_r{args.run}"
        shutil.rmtree(work, ignore_errors=True)  # a batch cut short leaves its folder behind
        rows = one_run(plan, images, names, camera, settings, seeds, work, options)
    batch = {**key, "seeds": list(seeds), "views": len(names), "side_px": side,
             "mapper": dataclasses.asdict(settings.mapper),
             "load_average": [load0, os.getloadavg()[0]], "pycolmap": pycolmap.__version__, "rows": rows}
    if args.jsonl:
        args.jsonl.parent.mkdir(parents=True, exist_ok=True)
        with args.jsonl.open("a") as f:
            f.write(json.dumps(batch) + "\n")
    print(summary([batch]))
    return 0


def summary(batches: list[dict]) -> str:
    """Per mission and options: each batch's verdicts, then per seed every run side by side and
    whether the runs of one thread count gave the identical model."""
    out = []
    groups: dict[str, list[dict]] = {}
    for b in batches:
        groups.setdefault(f"{b['mission']} {b['overrides'] or ''}", []).append(b)
    for name, group in groups.items():
        b0 = group[0]
        out.append(f"{name}: {b0['views']} views at {b0['side_px']} px, seeds {b0['seeds'][0]}.."
                   f"{b0['seeds'][-1]}, pycolmap {b0['pycolmap']}")
        for threads in sorted({b["threads"] for b in group}):
            runs = sorted((b for b in group if b["threads"] == threads), key=lambda b: b["run"])
            passed = [sum(not r["failures"] for r in b["rows"]) for b in runs]
            k, side = bottleneck(runs[0]["rows"][0]["pair_inliers"], b0["views"])
            out.append(f" weakest link (seed {runs[0]['rows'][0]['seed']}): the pairs with >= {k} verified "
                       f"inliers join all views; {', '.join(n.split('.')[0] for n in side)} hang on that link")
            out.append(f" threads {threads}: passed {passed} of {len(runs[0]['rows'])} seeds in runs "
                       f"{[b['run'] for b in runs]}; CPU per run {[round(b['rows'][0]['batch_cpu_s']) for b in runs]} s, "
                       f"load {[round(b['load_average'][0], 1) for b in runs]}")
            for rows in zip(*(b["rows"] for b in runs)):
                cells = "; ".join(f"reg {r['registered']} placed {r['placed']} models {r['models']} "
                                  f"recall {r['recall']:.3f}" + camera_errors(r)
                                  + (f" misplaced {r['misplaced']}" if r['misplaced'] else "")
                                  + (f" missing {r['missing']}" if r['missing'] else "") for r in rows)
                diffs = [same(rows[0], r) for r in rows[1:]]
                tag = ", ".join("identical" if d["identical"] else
                                f"DIFFERENT (pairs {d['pairs_differing']}, same images {d['same_registered']}, "
                                f"points {d['points']}, centres moved {d['max_centre_change']})" for d in diffs)
                out.append(f"  seed {rows[0]['seed']}: {cells}" + (f"  [{tag}]" if tag else ""))
    return "\n".join(out)


if __name__ == "__main__":
    sys.exit(main())
