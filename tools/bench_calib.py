"""Benchmark: thesis Table 6.1 on the simulated IRB 4400 (four calibration methods, two GP kernels).

For each seed: a perturbed 'true' arm; 300 training measurements with payloads drawn from
{1, 2.5, 3.5, 5, 7.5} kg; 10-fold cross-validation on them; then models fitted on all 300 and
tested on three fresh sets of 100. Prints mean position-error norms (mm) and the reductions of
POE+GP with payload against the other three methods (the thesis: 87.5 %, 71.3 %, 63.1 %).

With ``--held-out-payloads`` the three test sets also come at payloads never trained on (one set
per mass), and a "guarded" row gives what `vcpp calibrate` ships: POE + GP unless its
leave-one-payload-out error on the training data is worse than POE's, then POE.
``--compliance-scale`` / ``--balanced`` change the deflection model (the payload investigation).

    python tools/bench_calib.py [--seeds 1 2 3] [--json out.json]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import time

import numpy as np

from vcpp_calib.calibrate import cross_validate, fit, folds, payload_folds, position_errors_mm
from vcpp_calib.gp import fit_residual
from vcpp_calib.robots import ROBOTS, load_arm
from vcpp_calib.simulate import THESIS_PAYLOADS_KG, SimulationSettings, Simulator

ROWS = ("base-tool", "poe", "poe+gp-nopayload", "poe+gp")
THESIS = {"base-tool": (1.94, 1.93, 1.89), "poe": (0.90, 0.81, 0.81),
          "poe+gp-nopayload": (0.71, 0.63, 0.62), "poe+gp": (0.23, 0.24, 0.25)}


def models(nominal, train, rng, kernels, times):
    """{(kernel, method): model} for the four methods (base-tool and poe shared by kernels)."""
    out = {}
    for method in ("base-tool", "poe"):
        t = time.perf_counter()
        out[method] = fit(method, nominal, train, rng).model
        times.setdefault(method, []).append(time.perf_counter() - t)
    for kernel in kernels:
        for method, use_payload in (("poe+gp-nopayload", False), ("poe+gp", True)):
            t = time.perf_counter()
            gp = fit_residual(out["poe"], train, use_payload=use_payload, kernel=kernel, rng=rng)
            times.setdefault(f"{method} [{kernel}] (GP only)", []).append(time.perf_counter() - t)
            out[kernel, method] = out["poe"].with_residual(gp)
    return out


def pick(ms, kernel, method):
    return ms[method] if method in ("base-tool", "poe") else ms[kernel, method]


def run_seed(seed: int, kernels, n_folds: int, times, settings: SimulationSettings,
             held_out: tuple[float, ...] = ()) -> dict:
    model, nominal = load_arm(ROBOTS["irb4400"], "tool0")
    rng = np.random.default_rng(seed)
    sim = Simulator(model, nominal, rng, settings)
    train = sim.dataset(300, rng, THESIS_PAYLOADS_KG)
    tests = [sim.dataset(100, rng, THESIS_PAYLOADS_KG) for _ in range(3)]
    unseen = [sim.dataset(100, rng, (m,)) for m in held_out]
    cv = {(k, m): [] for k in kernels for m in ROWS}
    for test_idx in folds(len(train), n_folds, rng):
        train_idx = np.setdiff1d(np.arange(len(train)), test_idx)
        ms = models(nominal, train.subset(train_idx), rng, kernels, {})
        for k in kernels:
            for m in ROWS:
                cv[k, m].append(float(position_errors_mm(pick(ms, k, m), train.subset(test_idx)).mean()))
    ms = models(nominal, train, rng, kernels, times)
    result = {"seed": seed, "nominal": [float(position_errors_mm(nominal, t).mean()) for t in tests],
              "held_out_payloads_kg": list(held_out)}
    for k in kernels:
        result[k] = {m: {"cv_mm": float(np.mean(cv[k, m])),
                         "test_mm": [float(position_errors_mm(pick(ms, k, m), t).mean()) for t in tests],
                         "held_out_mm": [float(position_errors_mm(pick(ms, k, m), t).mean()) for t in unseen]}
                     for m in ROWS}
        if held_out:
            result[k]["guarded"] = guarded(nominal, train, rng, k, ms, unseen)
    return result


def guarded(nominal, train, rng, kernel, ms, unseen) -> dict:
    """What `vcpp calibrate` keeps: POE + GP, or POE when GP loses leave-one-payload-out."""
    from vcpp_calib.calibrate import FitSettings

    split = payload_folds(train)
    settings = FitSettings(kernel=kernel)
    gp_mm = float(cross_validate("poe+gp", nominal, train, len(split), rng, settings, split).mean())
    poe_mm = float(cross_validate("poe", nominal, train, len(split), rng, settings, split).mean())
    keep = "poe+gp" if gp_mm < poe_mm else "poe"
    return {"kept": keep, "lopo_gp_mm": gp_mm, "lopo_poe_mm": poe_mm,
            "held_out_mm": [float(position_errors_mm(pick(ms, kernel, keep), t).mean()) for t in unseen]}


def reductions(table: dict) -> dict:
    """Mean over the three test sets of 1 - e(poe+gp) / e(other), per other method (percent)."""
    best = np.array(table["poe+gp"])
    return {m: float(100 * np.mean(1 - best / np.array(table[m]))) for m in ROWS[:-1]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--kernels", nargs="+", default=["thesis", "ard"])
    ap.add_argument("--folds", type=int, default=10)
    ap.add_argument("--balanced", type=float, default=None,
                    help="balance this share of every joint's link-gravity torque (1: payload-only deflection)")
    ap.add_argument("--compliance-scale", type=float, default=1.0, help="multiply every joint's compliance")
    ap.add_argument("--held-out-payloads", type=float, nargs="*", default=(),
                    help="extra 100-pose test sets at these payloads (kg), never trained on")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    settings = SimulationSettings()
    if args.balanced is not None:
        settings = dataclasses.replace(settings, balanced_fraction=(args.balanced,))
    settings = dataclasses.replace(settings, compliance_rad_per_nm=tuple(
        c * args.compliance_scale for c in settings.compliance_rad_per_nm))
    print("simulation:", settings)
    times: dict[str, list[float]] = {}
    runs = []
    for seed in args.seeds:
        t = time.perf_counter()
        runs.append(run_seed(seed, args.kernels, args.folds, times, settings, tuple(args.held_out_payloads)))
        print(f"seed {seed}: {time.perf_counter() - t:.0f} s", flush=True)
    print("\nthesis Table 6.1 (mm):", {m: THESIS[m] for m in ROWS},
          "reductions", {m: round(v, 1) for m, v in reductions(THESIS).items()})
    for k in args.kernels:
        print(f"\nkernel '{k}': mean position error (mm); test sets 1-3 of the seed, then {args.folds}-fold CV")
        for run in runs:
            print(f"  seed {run['seed']} (nominal {', '.join(f'{e:.2f}' for e in run['nominal'])})")
            for m in ROWS:
                r = run[k][m]
                unseen = f" | held-out payloads {', '.join(f'{e:.3f}' for e in r['held_out_mm'])}" if r["held_out_mm"] else ""
                print(f"    {m:>17}: {', '.join(f'{e:.3f}' for e in r['test_mm'])} | CV {r['cv_mm']:.3f}{unseen}")
            if "guarded" in run[k]:
                g = run[k]["guarded"]
                print(f"    {'guarded':>17}: keeps {g['kept']} (leave-one-payload-out GP {g['lopo_gp_mm']:.3f} vs "
                      f"POE {g['lopo_poe_mm']:.3f}); held-out payloads {', '.join(f'{e:.3f}' for e in g['held_out_mm'])}")
            red = reductions({m: run[k][m]["test_mm"] for m in ROWS})
            print("    reduction by poe+gp vs " + ", ".join(f"{m} {v:.1f} %" for m, v in red.items()))
        mean_red = {m: statistics.mean(reductions({mm: r[k][mm]["test_mm"] for mm in ROWS})[m] for r in runs)
                    for m in ROWS[:-1]}
        print("  mean over seeds: " + ", ".join(f"{m} {v:.1f} %" for m, v in mean_red.items()))
    print("\nfit time on 300 measurements, median (s):",
          {name: round(statistics.median(v), 2) for name, v in times.items()})
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"settings": dataclasses.asdict(settings), "runs": runs, "fit_times_s": times}, fh, indent=1)


if __name__ == "__main__":
    main()
