"""Plans before and after issue 13's real-surface patches, every shipped mission side by side.

Usage (the old code in a throw-away worktree and venv):
    git worktree add /tmp/before_13 d04303a   # the commit before 309e06c (patches on the real surface)
    python -m venv --system-site-packages /tmp/venv_before13
    /tmp/venv_before13/bin/pip install --no-deps -e /tmp/before_13
    python tools/compare_plans_13.py --before-root /tmp/before_13 \
        --before-vcpp /tmp/venv_before13/bin/vcpp --json tools/results/compare_plans_13.json
    python tools/compare_plans_13.py --format tools/results/compare_plans_13.json

Each mission both versions ship is planned by each version (its checks left out, relative
file paths made absolute); then `vcpp check coverage` (this version's independent re-count)
runs on the new plan folder and on the old plan's viewpoints placed in the new plan's scene:
the real target, obstacles, ground and real-surface patches. The old plan's claimed coverage
was computed on its remeshed patches; the re-count says what it covers of the real surface."""

from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FILE_KEY = re.compile(r'^(\s*\w+\s*=\s*")([^"]+)(")', re.M)


def stripped_mission(mission: Path, out: Path) -> Path:
    """The mission without its [[checks]] tables (no SfM, no calibration), every string value
    that names an existing file relative to its folder (else this checkout's missions/) made
    absolute."""
    text, kept, skipping = mission.read_text(), [], False
    for line in text.splitlines():
        if line.startswith("["):
            skipping = line.strip().startswith("[[checks]]")
        if not skipping:
            kept.append(line)

    def absolute(m: re.Match) -> str:
        path = Path(m.group(2))
        for base in (mission.parent, ROOT / "missions"):
            if not path.is_absolute() and (base / path).exists():
                return m.group(1) + str((base / path).resolve()) + m.group(3)
        return m.group(0)

    out.write_text(FILE_KEY.sub(absolute, "\n".join(kept) + "\n"))
    return out


def plan(vcpp: str, mission: Path, out_dir: Path, cwd: Path) -> dict | None:
    done = subprocess.run([vcpp, "plan", str(mission), "-o", str(out_dir), "-q"], cwd=cwd,
                          capture_output=True, text=True)
    if not (out_dir / "plan.json").is_file():
        print(f"  {mission.name}: no plan (exit {done.returncode}): "
              f"{(done.stderr.strip().splitlines() or ['?'])[-1]}", file=sys.stderr)
        return None
    return json.loads((out_dir / "plan.json").read_text())


def recount(folder: Path) -> dict:
    """This version's `vcpp check coverage` on a plan folder: its metrics."""
    out = folder / "checks" / "coverage"
    subprocess.run([str(Path(sys.executable).with_name("vcpp")), "check", "coverage", str(folder),
                    "-o", str(out), "-q"], capture_output=True, text=True)
    report = json.loads((out / "report.json").read_text())
    return report["metrics"]


def old_in_new_scene(old: dict, new_dir: Path, folder: Path) -> Path:
    """The old plan's camera, requirement, visibility test and viewpoints in the new plan's
    folder (scene files and real-surface patches). The old per-patch counts belong to other
    patches: zeros stand in (the re-count's ratio is what is read, not its per-patch diff)."""
    shutil.copytree(new_dir / "scene", folder / "scene")
    new = json.loads((new_dir / "plan.json").read_text())
    doc = {**old, "scene": new["scene"], "stages": {**new.get("stages", {}), "visibility": old.get(
        "stages", {}).get("visibility", {})}}
    doc["coverage"] = {**old["coverage"], "per_patch_count": [0] * len(new["coverage"]["per_patch_count"])}
    (folder / "plan.json").write_text(json.dumps(doc))
    return folder


def row(name: str, old: dict | None, new: dict | None, old_real: dict | None, new_real: dict | None) -> dict:
    side = lambda p, r: None if p is None else {
        "viewpoints": len(p["viewpoints"]), "patches": p["coverage"]["patches"],
        "claimed_ratio": p["coverage"]["covered_ratio"], "required_ratio": p["requirement"]["ratio"],
        "multiplicity": p["requirement"]["multiplicity"],
        "recomputed_ratio": None if r is None else r["recomputed_ratio"]}
    return {"mission": name, "before": side(old, old_real), "after": side(new, new_real)}


def compare(args) -> list[dict]:
    before_missions = Path(args.before_root) / "missions"
    names = sorted(p.name for p in before_missions.glob("*.toml") if (ROOT / "missions" / p.name).is_file()
                   and (not args.only or any(p.name.startswith(o) for o in args.only)))
    rows = []
    with tempfile.TemporaryDirectory(prefix="compare13_") as tmp:
        for name in names:
            work = Path(tmp) / name.removesuffix(".toml")
            work.mkdir()
            print(f"{name} ...", file=sys.stderr, flush=True)
            old = plan(args.before_vcpp, stripped_mission(before_missions / name, work / "before.toml"),
                       work / "before", Path(args.before_root))
            new = plan(str(Path(sys.executable).with_name("vcpp")),
                       stripped_mission(ROOT / "missions" / name, work / "after.toml"), work / "after", ROOT)
            new_real = recount(work / "after") if new else None
            old_real = recount(old_in_new_scene(old, work / "after", work / "old_on_real")) if old and new else None
            rows.append(row(name, old, new, old_real, new_real))
    return rows


def table(rows: list[dict]) -> str:
    out = ["| mission | viewpoints before -> after | claimed before | before, re-counted on the real surface | "
           "claimed after | after, re-counted | required |", "|---|---|---|---|---|---|---|"]
    pct = lambda v: "-" if v is None else f"{100 * v:.1f} %"
    for r in rows:
        b, a = r["before"] or {}, r["after"] or {}
        out.append(f"| {r['mission'].removesuffix('.toml')} | {b.get('viewpoints', '-')} -> {a.get('viewpoints', '-')} | "
                   f"{pct(b.get('claimed_ratio'))} | {pct(b.get('recomputed_ratio'))} | {pct(a.get('claimed_ratio'))} | "
                   f"{pct(a.get('recomputed_ratio'))} | {pct(a.get('required_ratio') or b.get('required_ratio'))} |")
    return "\n".join(out)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--before-root", help="checkout of the code before issue 13")
    ap.add_argument("--before-vcpp", help="its vcpp command (a venv with that checkout installed)")
    ap.add_argument("--only", nargs="*", help="missions whose file names start so (default: all)")
    ap.add_argument("--json", help="write the rows here")
    ap.add_argument("--format", help="print the table of a JSON record and stop")
    args = ap.parse_args()
    if args.format:
        print(table(json.loads(Path(args.format).read_text())["rows"]))
        return 0
    if not (args.before_root and args.before_vcpp):
        ap.error("--before-root and --before-vcpp are needed (or --format FILE)")
    rows = compare(args)
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True)
        before = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=args.before_root,
                                capture_output=True, text=True)
        Path(args.json).write_text(json.dumps({"before_commit": before.stdout.strip(),
                                               "after_commit": head.stdout.strip(), "rows": rows}, indent=1))
    print(table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
