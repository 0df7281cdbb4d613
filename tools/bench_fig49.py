"""Benchmark: thesis Fig. 4.9 and 4.10 like for like — real buildings, three viewing angles, ch. 3 sampler.

The thesis (sec. 4.3) compares its medial-object sampler ("mo") with the randomized sampling
method of chapter 3 ("sampling") and the optimal-scan-zone offset ("off") on four building sets,
fod 30 and 50 m, several candidate counts and maximum viewing angles, 10 runs each, all solved by
the same greedy-seeded RKGA (Fig. 4.9: viewpoints needed; Fig. 4.10: uncovered area ratio).
Here:
- sets 1-3 are real Helsinki blocks (OSM, isolated: no obstacles) whose bounding boxes are the
  nearest in the extract to the thesis's Fig. 4.8 sets; set 4 (85 x 100 x 180 m) has no building
  of that height in the extract, so it stays our podium-and-shaft stand-in of that bounding box;
- "sampling" is the chapter 3 sampler as the thesis defines it: dilation shell, the plain
  potential-field sum (``facing_only = false``) and 3 sample-and-solve rounds (sec. 3.2.4; "set to
  three", sec. 3.3.1);
- the thesis's text gives no list of the viewing angles its figures plot (only "beta is the
  maximum viewing angle"): we run 70, 80 and 90 degrees, the angles of its chapter 3 tables;
- its text gives no coverage ratio for chapter 4: delta = 99 %, as in bench_viewplan's sweep;
- RKGA 200 x 40 (stall 15) stands for the thesis's 2,000 x 240 (sec. 4.2.2; minutes per solve on
  two shared cores), and the 5 s ILP is vcpp's best method beside it.

    python tools/bench_fig49.py --json tools/results/viewplan/fig_4_9_surface.jsonl --seeds 2 --resume
    python tools/bench_fig49.py --summarise tools/results/viewplan/fig_4_9_surface.jsonl

(`fig_4_9_like.jsonl` holds the same grid on the patches before commit 309e06c, issue 13.)
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_viewplan as bv  # noqa: E402  (the scene, camera and run helpers of the thesis tables)
from vcpp.model.requirement import Requirement  # noqa: E402

HELSINKI = bv.DATA / "osm" / "helsinki" / "Helsinki.osm.pbf"
OSM_SETS = {  # thesis label: (OSM ids, default_height_m); extents as modelled in the comment
    # untagged: the thesis's height is our assumption -> 63.6 x 64.6 x 13 m
    "set1 64x79x13": (["way/17359600"], 13.0),
    # untagged -> 94.5 x 69.5 x 15 m
    "set2 106x71x15": (["way/17361587"], 15.0),
    # five touching buildings, levels-tagged -> 86.7 x 82.0 x 18 m
    "set3 85x79x14": (["way/396370568", "way/396370569", "way/396371418", "way/396371524",
                       "way/396371525"], 14.0),
}
DEPTHS_M = (30, 50)
ANGLES_DEG = (70, 80, 90)
COUNTS = (1000, 2000)
THESIS_FEWER = {  # sec. 4.3.2: medial's % fewer viewpoints per set, against offset and sampling
    "set1 64x79x13": (38.7, 19.9), "set2 106x71x15": (38.9, 14.4),
    "set3 85x79x14": (49.0, 17.6), "set4 85x100x180": (32.0, 12.1),
}
THESIS_OVERALL = (39.7, 16.0)
SOLVERS = ("greedy", "rkga", "ilp")


def scenes(patches: int) -> dict:
    """The four sets as (scene, patches)."""
    out = {label: bv.build("osm", {"file": str(HELSINKI), "targets": ids, "obstacle_margin_m": 0.0,
                                   "default_height_m": height}, patches)
           for label, (ids, height) in OSM_SETS.items()}
    out["set4 85x100x180"] = bv.build("boxes", {"boxes": bv.TOWER}, patches)
    return out


def samplers(count: int) -> dict:
    """The thesis's three candidate generators at one candidate count."""
    return {"medial": ("medial", {"count": count}),
            "sampling": ("dilation", {"count": count, "refine_count": count // 4, "rounds": 3,
                                      "facing_only": False}),
            "offset": ("offset", {"max_candidates": count})}


def grid(patches: int):
    """(cell label, scene, patches, camera, samplers) in a set-inner order."""
    built = scenes(patches)
    for depth in DEPTHS_M:
        for angle in ANGLES_DEG:
            for count in COUNTS:
                for label, (scene, pts) in built.items():
                    cam = bv.camera_35mm(20, (1.0, depth), angle)
                    yield f"{label}|{depth}|{angle}|{count}", scene, pts, cam, samplers(count)


RKGA_SIZE = (200, 40, 15)  # population, generations, stall (0: none); the thesis's: 2,000 x 240, no stall


def library_versions() -> dict:
    """Versions of the libraries the instances depend on: the venv recreated after a restart gave
    slightly different candidates at the same commit and seed (Fig. 4.9 record, 2026-12-23)."""
    from importlib.metadata import PackageNotFoundError, version

    out = {}
    for name in ("numpy", "scipy", "numba", "embreex", "trimesh", "shapely", "highspy"):
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = None
    return out


def size_label(size) -> str:
    """The solver label of an RKGA of another size run beside ``rkga`` (``--also-rkga``)."""
    pop, gens, stall = size
    return f"rkga {pop}x{gens}" + (f" stall {stall}" if stall else "")


def run(seeds: int, patches: int, ilp_s: float, log, done: frozenset, rkga_size=RKGA_SIZE,
        only=(), sampler_names=None, also_rkga=None) -> None:
    """Seed-major, so a run cut short still covers every cell. ``only``: run the cells whose label
    contains one of these; ``sampler_names``: these samplers only (the GA-size check runs a few cells);
    ``also_rkga``: (population, generations, stall) of a second RKGA solved on the same candidates and
    visibility in the same run, recorded as ``size_label(also_rkga)``."""
    plat = {"clearance_m": 1.0, "min_altitude_m": 1.0, "max_altitude_m": 400.0}
    req = Requirement(multiplicity=1, ratio=0.99)
    pop, gens, stall = rkga_size
    rk = ("rkga", {"population": pop, "generations": gens, "stall_generations": stall or None})
    cells, instances = [c for c in grid(patches) if not only or any(o in c[0] for o in only)], {}
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                            cwd=Path(__file__).resolve().parent).stdout.strip() or None
    env = library_versions()
    for seed in range(seeds):
        for cell, scene, pts, cam, specs in cells:
            for sname, spec in specs.items():
                if (cell, sname, seed) in done or (sampler_names and sname not in sampler_names):
                    continue
                key = (cell.split("|")[0], cell.split("|")[3], sname)
                instances.setdefault(key, bv.stage("samplers", *spec))
                solvers = {"greedy": ("greedy", {}), "rkga": rk, "ilp": ("ilp", {"time_limit_s": ilp_s})}
                if also_rkga:
                    solvers[size_label(also_rkga)] = ("rkga", {"population": also_rkga[0], "generations": also_rkga[1],
                                                               "stall_generations": also_rkga[2] or None})
                r = bv.run_cell(scene, pts, cam, req, instances[key], solvers, plat, seed)
                r.update(cell=cell, sampler=sname, seed=seed, patches=len(pts), ilp_limit_s=ilp_s, rkga_size=list(rkga_size),
                         also_rkga=list(also_rkga) if also_rkga else None,
                         patcher=pts.info.get("method"), patch_fidelity=pts.info.get("fidelity"), commit=commit,
                         libraries=env)
                log.write(json.dumps(r) + "\n")
                log.flush()
                print(f"{cell} {sname} seed {seed}: " + " ".join(
                    f"{k}={v['n']}" for k, v in r["solvers"].items()), file=sys.stderr, flush=True)


def _mean(values) -> float:
    return float(np.mean(values)) if len(values) else float("nan")


def _n(rows, cell_filter, sampler, solver) -> float:
    return _mean([r["solvers"][solver]["n"] for r in rows if cell_filter(r) and r["sampler"] == sampler])


def _fewer(rows, key_filter, other, solver) -> float:
    """Mean over (fod, angle, count) cells of 100 (n_other - n_medial) / n_other (n: seed means)."""
    keys = sorted({tuple(r["cell"].split("|")[1:]) for r in rows if key_filter(r)})
    vals = []
    for k in keys:
        f = (lambda r, k=k: key_filter(r) and tuple(r["cell"].split("|")[1:]) == k)
        n_med, n_other = _n(rows, f, "medial", solver), _n(rows, f, other, solver)
        if n_other == n_other and n_med == n_med:
            vals.append(100 * (n_other - n_med) / n_other)
    return _mean(vals)


def fig_4_9_table(rows) -> list[str]:
    """Per set: medial's % fewer viewpoints than offset and sampling, thesis's value beside."""
    head = ("| set | thesis: mo vs off % | vcpp mo vs off: rkga / ilp % | thesis: mo vs sampling % "
            "| vcpp mo vs sampling: rkga / ilp % | what differs |")
    lines = [head, "|---|---|---|---|---|---|"]
    sets = list(dict.fromkeys(r["cell"].split("|")[0] for r in rows))
    for label in sets + ["overall"]:
        f = (lambda r, s=label: r["cell"].split("|")[0] == s)
        if label == "overall":
            off = [_fewer(rows, lambda r, s=s: r["cell"].split("|")[0] == s, "offset", k)
                   for s in sets for k in ("rkga", "ilp")]
            smp = [_fewer(rows, lambda r, s=s: r["cell"].split("|")[0] == s, "sampling", k)
                   for s in sets for k in ("rkga", "ilp")]
            t_off, t_smp = THESIS_OVERALL
            lines.append(f"| **overall** (mean of sets) | {t_off} | {_mean(off[0::2]):.1f} / {_mean(off[1::2]):.1f} "
                         f"| {t_smp} | {_mean(smp[0::2]):.1f} / {_mean(smp[1::2]):.1f} | |")
            continue
        t_off, t_smp = THESIS_FEWER.get(label, (float("nan"),) * 2)
        differs = "our tower stand-in (no 180 m building in the extract)" if "set4" in label else \
            "a real Helsinki block of the nearest bounding box (" + ", ".join(OSM_SETS[label][0]) + ")"
        lines.append(f"| {label} | {t_off} | {_fewer(rows, f, 'offset', 'rkga'):.1f} / {_fewer(rows, f, 'offset', 'ilp'):.1f} "
                     f"| {t_smp} | {_fewer(rows, f, 'sampling', 'rkga'):.1f} / {_fewer(rows, f, 'sampling', 'ilp'):.1f} "
                     f"| {differs} |")
    return lines


def per_angle_table(rows) -> list[str]:
    """Fig. 4.9 per (fod, angle): mean n_res of each sampler (RKGA; ILP in brackets), all sets."""
    lines = ["| fod m | beta deg | mo: rkga (ilp) | sampling: rkga (ilp) | off: rkga (ilp) | runs |",
             "|---|---|---|---|---|---|"]
    for depth in DEPTHS_M:
        for angle in ANGLES_DEG:
            f = (lambda r, d=depth, a=angle: r["cell"].split("|")[1:3] == [str(d), str(a)])
            cells = [f"{_n(rows, f, s, 'rkga'):.1f} ({_n(rows, f, s, 'ilp'):.1f})" for s in ("medial", "sampling", "offset")]
            runs = sum(1 for r in rows if f(r))
            if runs:
                lines.append(f"| {depth} | {angle} | " + " | ".join(cells) + f" | {runs} |")
    return lines


def fig_4_10_table(rows) -> list[str]:
    """Fig. 4.10: uncovered share of the patches (near-equal area) per (fod, angle) and sampler:
    after the RKGA cover (the thesis's solver) and the ILP cover (vcpp's best; delta 99 % asked
    of both), and by every candidate together (not seeable at all)."""
    lines = ["| fod m | beta deg | mo: after rkga / ilp cover / unseeable % | sampling: after rkga / ilp / unseeable % "
             "| off: after rkga / ilp / unseeable % |", "|---|---|---|---|---|"]
    for depth in DEPTHS_M:
        for angle in ANGLES_DEG:
            f = (lambda r, d=depth, a=angle: r["cell"].split("|")[1:3] == [str(d), str(a)])
            cells = []
            for s in ("medial", "sampling", "offset"):
                g = [r for r in rows if f(r) and r["sampler"] == s]
                left = [100 * (1 - _mean([r["solvers"][k]["delta"] for r in g])) for k in ("rkga", "ilp")]
                cells.append(f"{left[0]:.2f} / {left[1]:.2f} / {100 * (1 - _mean([r['seeable'] for r in g])):.2f}")
            if any(f(r) for r in rows):
                lines.append(f"| {depth} | {angle} | " + " | ".join(cells) + " |")
    return lines


def summarise(rows) -> str:
    seeds = len({r["seed"] for r in rows})
    out = [f"Runs: {len(rows)} ({seeds} seeds), ILP limit {rows[0]['ilp_limit_s']:g} s, "
           f"{len({r['cell'] for r in rows})} cells.", "", "Fig. 4.9, medial's % fewer viewpoints "
           "(mean over the fod x angle x count cells of 100 (n_other - n_mo) / n_other, n = mean over seeds):", ""]
    out += fig_4_9_table(rows) + ["", "Fig. 4.9 per fod and viewing angle (mean n_res over sets, counts and seeds):", ""]
    out += per_angle_table(rows) + ["", "Fig. 4.10, uncovered patch share (%):", ""]
    out += fig_4_10_table(rows)
    return "\n".join(out) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=3, help="seeds per cell (default 3; the thesis: 10)")
    ap.add_argument("--patches", type=int, default=2500, help="target patches per set (default 2500)")
    ap.add_argument("--ilp-time", type=float, default=5.0, help="ILP limit per solve, s (default 5)")
    ap.add_argument("--json", type=Path, default=Path("/tmp/bench_fig49.jsonl"), help="raw records (JSON lines)")
    ap.add_argument("--resume", action="store_true", help="keep the runs already in --json, do the rest")
    ap.add_argument("--summarise", type=Path, nargs="*", default=None, help="only summarise these records")
    ap.add_argument("--rkga", type=int, nargs=3, default=list(RKGA_SIZE), metavar=("POP", "GENS", "STALL"),
                    help="RKGA population, generations and stall generations (0: no stall); default 200 40 15, "
                         "the thesis's 2000 240 0")
    ap.add_argument("--only", nargs="*", default=(), help="run only the cells whose label contains one of these, "
                                                         "e.g. 'set1 64x79x13|30|80|1000'")
    ap.add_argument("--samplers", nargs="*", default=None, help="run only these samplers (medial, sampling, offset)")
    ap.add_argument("--also-rkga", type=int, nargs=3, default=None, metavar=("POP", "GENS", "STALL"),
                    help="a second RKGA size solved in the same run on the same candidates (the GA-size check: "
                         "--rkga 2000 240 0 --also-rkga 200 40 15)")
    args = ap.parse_args(argv)
    if args.summarise is None:
        old = [json.loads(x) for x in args.json.read_text().splitlines() if x.strip()] \
            if args.resume and args.json.exists() else []
        done = frozenset((r["cell"], r["sampler"], r["seed"]) for r in old)
        with args.json.open("a" if args.resume else "w") as log:
            run(args.seeds, args.patches, args.ilp_time, log, done, tuple(args.rkga), args.only, args.samplers,
                tuple(args.also_rkga) if args.also_rkga else None)
        files = [args.json]
    else:
        files = args.summarise
    rows = [json.loads(x) for f in files for x in f.read_text().splitlines() if x.strip()]
    print(summarise(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
