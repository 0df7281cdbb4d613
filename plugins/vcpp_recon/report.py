"""Turning an evaluation into the check's verdict, its printed lines and its files."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from vcpp.atomic import atomic_open


def verdict(metrics: dict[str, Any], *, min_registered_ratio: float, min_placed_ratio: float,
            min_recall: float) -> list[str]:
    """The reasons the reconstruction is not usable (empty: passed)."""
    reasons = []
    if metrics["models"] != 1:
        reasons.append(f"{metrics['models']} models (one is needed)")
    if metrics["registered_ratio"] < min_registered_ratio:
        reasons.append(f"registered {metrics['registered_ratio']:.0%} < {min_registered_ratio:.0%}")
    if metrics["placed_ratio"] < min_placed_ratio:
        reasons.append(f"placed {metrics['placed_ratio']:.0%} < {min_placed_ratio:.0%}")
    recall = metrics["surface"][-1]["recall"] if metrics["surface"] else 0.0
    if recall < min_recall:
        reasons.append(f"recall {recall:.2f} < {min_recall:.2f}")
    return reasons


def run_summary(metrics: dict[str, Any], seed: int, reasons: list[str]) -> dict[str, Any]:
    """One SfM run (seed) in a few numbers, for the spread over seeds."""
    pos = metrics["position_error_m"]
    return {"seed": seed, "passed": not reasons, "failures": reasons,
            "registered": metrics["registered"], "placed": metrics["placed"],
            "models": metrics["models"], "points": metrics["points"],
            "recall": metrics["surface"][-1]["recall"] if metrics["surface"] else 0.0,
            "median_position_error_m": pos["median"] if pos else None}


def spread_line(name: str, runs: list[dict[str, Any]]) -> str:
    """'registered 16-16, placed 13-16, ...' over the runs (min-max)."""
    def span(key: str, fmt: str) -> str:
        values = [r[key] for r in runs if r[key] is not None]
        return "-" if not values else f"{format(min(values), fmt)}-{format(max(values), fmt)}"

    seeds = [r["seed"] for r in runs]
    return (f"{name}: {len(runs)} SfM runs (seeds {seeds[0]}..{seeds[-1]}): registered "
            f"{span('registered', 'd')}, placed {span('placed', 'd')}, models {span('models', 'd')}, "
            f"recall {span('recall', '.2f')}, median camera error {span('median_position_error_m', '.3f')} m")


def summary_lines(name: str, metrics: dict[str, Any], reasons: list[str],
                  runs: list[dict[str, Any]] | None = None) -> list[str]:
    """The report in lines; with ``runs`` (several seeds) the spread and 'PASSED in k/n'."""
    m, tol = metrics, metrics["tolerances"]
    reproj = m["mean_reprojection_error_px"]
    track = m["mean_track_length"]
    lines = [
        f"{name}: {m['registered']}/{m['planned']} registered, {m['placed']} placed "
        f"(within {tol['position_m']:.2f} m and {tol['angle_deg']:g} deg), {m['models']} model(s), "
        f"{m['points']} points, reprojection {_num(reproj, '.2f')} px, track length {_num(track, '.1f')}",
    ]
    pos, rot = m["position_error_m"], m["rotation_error_deg"]
    if m["alignment"] is None and m["registered"]:
        lines.append(f"{name}: no similarity aligns the model to the plan (needs 3 or more "
                     f"registered cameras not in a line), so no image counts as placed")
    if pos:
        fit = m["alignment"]
        lines.append(f"{name}: camera error median {pos['median']:.3f} m / {rot['median']:.2f} deg, "
                     f"max {pos['max']:.3f} m / {rot['max']:.2f} deg; fit on {fit['inliers']} of "
                     f"{m['registered']} cameras (inlier radius {fit['inlier_threshold_m']:.3f} m, "
                     f"rms {fit['inlier_rms_m']:.3f} m)")
    for row in m["surface"]:
        # per-part groups ("part3/north") go to the JSON only: a city block has hundreds
        sides = ", ".join(f"{k} {v:.2f}" for k, v in row["recall_by_side"].items() if "/" not in k)
        lines.append(f"{name}: tau {row['tau_m']:.2f} m ({row['tau_ratio']:.0%}): precision "
                     f"{row['precision']:.2f} recall {row['recall']:.2f} F {row['f_score']:.2f}; {sides}")
    for key in ("missing", "misplaced", "unmatched_images"):
        if m[key]:
            shown = ", ".join(str(x) for x in m[key][:20]) + (" ..." if len(m[key]) > 20 else "")
            lines.append(f"{name}: {key.replace('_', ' ')} ({len(m[key])}): {shown}")
    if not runs:
        lines.append(f"{name}: " + ("PASSED" if not reasons else "FAILED: " + "; ".join(reasons)))
        return lines
    ok = sum(r["passed"] for r in runs)
    if len(runs) > 1:
        lines.append(spread_line(name, runs))
    by_reasons: dict[str, list[str]] = {}
    for r in runs:
        if not r["passed"]:
            by_reasons.setdefault("; ".join(r["failures"]), []).append(str(r["seed"]))
    failed = [f"seed{'s' if len(s) > 1 else ''} {', '.join(s)}: {why}" for why, s in by_reasons.items()]
    lines.append(f"{name}: " + (f"PASSED in {ok}/{len(runs)}" if ok == len(runs) else
                                f"FAILED (passed in {ok}/{len(runs)}): " + " | ".join(failed)))
    return lines


def write_json(path: Path, data: dict[str, Any]) -> Path:
    with atomic_open(path) as fh:
        fh.write(json.dumps(data, indent=1))
    return path


def _num(x: float | None, fmt: str) -> str:
    return "-" if x is None else format(x, fmt)
