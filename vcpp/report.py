"""Human-readable summaries printed by the CLI."""

from __future__ import annotations

from pathlib import Path

from vcpp.model.plan import Plan


def plan_summary(plan: Plan, out_dir: Path) -> str:
    cov, route, sel = plan.coverage, plan.route, plan.selection
    lines = []
    if plan.scene.origin is not None:
        o = plan.scene.origin
        lines.append(f"geodetic origin: lat {o.lat_deg:.7f} deg, lon {o.lon_deg:.7f} deg, "
                     f"alt {o.alt_m:.2f} m ({o.alt_ref})")
    lines.extend(plan.scene.summary.lines)
    info = plan.patches.info
    spread = f" (area cv {info['area_cv']:.2f})" if "area_cv" in info else ""
    if info.get("enclosed_dropped"):
        spread += f", {info['enclosed_dropped']:.4g} m2 left out against or inside other solids"
    fid = info.get("fidelity")
    if fid:
        spread += (f", samples within {fid['sample_distance_max_m']:.1e} m of the target, normals within "
                   f"{fid['normal_deviation_max_deg']:.0f} deg of the faces they cover")
    lines += [
        f"patches: {cov.n_patches}{spread}, {int((~cov.seeable).sum())} no candidate can cover",
        f"candidates: {len(plan.candidates)}",
        f"viewpoints chosen: {len(route.order)} ({plan.stages['solver']['name']}: {sel.status}"
        + (f", gap {sel.gap:.1%}" if sel.gap is not None else "") + ")",
        f"coverage at gamma={plan.requirement.multiplicity}: {cov.covered_ratio:.2%} "
        f"(required {plan.requirement.ratio:.2%})",
        f"path: {route.path_length_m:.1f} m, travel {route.travel_s:.1f} s + inspection "
        f"{route.inspection_s:.1f} s = {route.total_s:.1f} s",
        "time per stage: " + ", ".join(f"{k} {v:.2f} s" for k, v in plan.timings_s.items()),
        f"outputs: {out_dir}",
    ]
    return "\n".join(lines)

