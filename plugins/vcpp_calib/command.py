"""`vcpp calibrate`: identify an arm's kinematics from measurements, or simulate measurements."""

from __future__ import annotations

import argparse
import json
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from tqdm import tqdm

from vcpp.atomic import atomic_open
from vcpp.errors import InputFileError, MissionError
from vcpp.options import Annotated, Ge, Options, option_help
from vcpp.stages import CommandProblem, StageBase, StageContext

from vcpp_calib.calibrate import (METHODS, FitSettings, check_enough, cross_validate, fit, folds,
                                  payload_folds, position_errors_mm, recommended_measurements,
                                  rotation_errors_deg)
from vcpp_calib.measurements import Measurements, read_csv, write_csv
from vcpp_calib.robots import load_arm, robot_urdf
from vcpp_calib.simulate import THESIS_PAYLOADS_KG, SimulationSettings, Simulator


class CalibrateCommand(StageBase):
    """POE (+GP) calibration from a measurement CSV; ``--simulate N`` writes such a CSV instead."""

    name: ClassVar[str] = "calibrate"
    help: ClassVar[str] = "calibrate an arm (POE + GP residual) from measured poses, or simulate data"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        method: Literal["base-tool", "poe", "poe+gp-nopayload", "poe+gp"] = "poe+gp"
        """what is identified: base and tool only, all POE joint frames, or POE plus a GP residual on the joints (and payload)"""
        kernel: Literal["thesis", "ard"] = "thesis"
        """GP kernel: eq. 6.5 (one length scale) or one length scale per input"""
        per_output: bool = False
        """one set of GP hyperparameters per twist component (slower)"""
        folds: Annotated[int, Ge(2)] = 10
        """k of the k-fold cross-validation (the cross-validated error is always reported)"""
        damping: Annotated[float, Ge(0)] = 0.0
        """damped least-squares lambda of the POE identification (0: Gauss-Newton)"""
        max_iterations: Annotated[int, Ge(1)] = 50
        """most POE identification iterations"""
        gp_restarts: Annotated[int, Ge(0)] = 0
        """extra random starts of the GP hyperparameter fit"""
        compare: bool = False
        """also cross-validate the other three methods in the report"""
        keep_gp: bool = False
        """keep the GP residual even where it is worse than POE on held-out data"""

    def add_arguments(self, parser: argparse.ArgumentParser) -> None:
        d = self.Options()
        parser.add_argument("measurements", nargs="?", type=Path,
                            help="measurement CSV (joints q<i>_rad|_deg, payload_kg, pose)")
        parser.add_argument("-o", "--out", type=Path, required=True,
                            help="output folder (calibration.json, report.json, report.txt); "
                                 "with --simulate, the CSV file to write")
        parser.add_argument("--robot", default=None, help="shipped robot (irb4400, the default)")
        parser.add_argument("--urdf", type=Path, default=None, help="URDF of any serial arm instead")
        parser.add_argument("--tool", default="tool0", help="frame whose pose was measured (default tool0)")
        doc = lambda key: option_help(self.Options, key)  # meaning and allowed values, from Options
        parser.add_argument("--method", choices=METHODS, default=d.method, help=doc("method"))
        parser.add_argument("--kernel", choices=("thesis", "ard"), default=d.kernel, help=doc("kernel"))
        parser.add_argument("--per-output", action="store_true", help=doc("per_output"))
        parser.add_argument("--folds", type=int, default=d.folds, help=doc("folds"))
        parser.add_argument("--damping", type=float, default=d.damping, help=doc("damping"))
        parser.add_argument("--iterations", type=int, default=d.max_iterations, help=doc("max_iterations"))
        parser.add_argument("--gp-restarts", type=int, default=d.gp_restarts, help=doc("gp_restarts"))
        parser.add_argument("--compare", action="store_true", help=doc("compare"))
        parser.add_argument("--keep-gp", action="store_true", help=doc("keep_gp"))
        parser.add_argument("--seed", type=int, default=0, help="random seed (folds, simulation, GP restarts)")
        parser.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
        sim = parser.add_argument_group("simulation")
        sim.add_argument("--simulate", type=int, default=None, metavar="N",
                         help="write N simulated measurements to -o instead of calibrating")
        sim.add_argument("--payloads", default=",".join(str(p) for p in THESIS_PAYLOADS_KG),
                         help="payload masses (kg) drawn at random, comma separated")
        sim.add_argument("--noise-um", type=float, default=30.0, help="position noise (um, per axis)")
        sim.add_argument("--truth", type=Path, default=None,
                         help="also write the simulated true kinematics (no deflection) here")

    def run(self, problem: CommandProblem, ctx: StageContext) -> int:
        args = problem.args
        urdf = robot_urdf(args.robot if (args.robot or args.urdf) else "irb4400", args.urdf)
        model, nominal = load_arm(urdf, args.tool)
        rng = np.random.default_rng(args.seed)
        if args.simulate is not None:
            return self._simulate(args, model, nominal, rng)
        if args.measurements is None:
            raise InputFileError("calibrate: give a measurement CSV (or --simulate N)")
        try:
            options = self.Options(method=args.method, kernel=args.kernel, per_output=args.per_output,
                                   folds=args.folds, damping=args.damping,
                                   max_iterations=args.iterations, gp_restarts=args.gp_restarts,
                                   compare=args.compare, keep_gp=args.keep_gp)
        except ValueError as exc:
            raise MissionError("calibrate", str(exc)) from None
        meas = read_csv(args.measurements)
        check_enough(meas, nominal, options.method, str(args.measurements))
        report, calibrated = calibration_report(nominal, meas, options, rng, show_progress=_tty(args))
        report["inputs"] = {"measurements": str(args.measurements), "urdf": str(urdf), "tool": args.tool,
                            "seed": args.seed}
        args.out.mkdir(parents=True, exist_ok=True)
        _write_atomic(args.out / "report.json", json.dumps(report, indent=1))
        _write_atomic(args.out / "report.txt", report_text(report))
        calibrated.save(args.out / "calibration.json")
        print(report_text(report), end="")
        print(f"wrote {args.out / 'calibration.json'}")
        return 0

    def _simulate(self, args, model, nominal, rng) -> int:
        if args.simulate < 1:
            raise InputFileError("--simulate: N must be at least 1")
        try:
            payloads = tuple(float(p) for p in args.payloads.split(",") if p.strip())
        except ValueError:
            raise InputFileError(f"--payloads: not a comma-separated list of masses: {args.payloads!r}") from None
        if not payloads or min(payloads) < 0:
            raise InputFileError("--payloads: give at least one mass >= 0 kg")
        settings = SimulationSettings(position_noise_m=args.noise_um * 1e-6)
        sim = Simulator(model, nominal, rng, settings)
        meas = sim.dataset(args.simulate, rng, payloads)
        if args.truth:
            sim.truth.save(args.truth)
        write_csv(args.out, meas, comment=f"simulated {nominal.n_joints}-joint arm, seed {args.seed}")
        print(f"wrote {len(meas)} simulated measurements to {args.out}")
        return 0


def calibration_report(nominal, meas: Measurements, options, rng: np.random.Generator,
                       show_progress: bool = False) -> tuple[dict, object]:
    """(report dict, calibrated model): training errors, identification details, CV errors."""
    settings = FitSettings(damping=options.damping, max_iterations=options.max_iterations,
                           gp_restarts=options.gp_restarts, kernel=options.kernel,
                           shared=not options.per_output)
    fitted = fit(options.method, nominal, meas, rng, settings)
    ident = fitted.identification
    report = {
        "method": options.method, "options": options.to_dict(), "measurements": len(meas),
        "joints": list(nominal.joint_names), "tool_frame": nominal.tool_frame,
        "parameters": 6 * (nominal.n_joints + 1), "identifiable_rank": ident.rank,
        "iterations": ident.iterations, "converged": ident.converged,
        "expected_rank": expected_rank(nominal, options.method),
        "rms_twist_history": list(ident.rms_history),
        "training": {"nominal": _errors(nominal, meas), options.method: _errors(fitted.model, meas)},
    }
    if fitted.model.residual is not None:
        report["gp"] = {"theta": fitted.model.residual.theta.tolist(),
                        "relevance": fitted.model.residual.relevance.tolist()}
    n_folds = min(options.folds, len(meas))
    split = folds(len(meas), n_folds, rng)
    gp = options.method.startswith("poe+gp")
    methods = METHODS if options.compare else (("poe", options.method) if gp else (options.method,))
    by_payload = payload_folds(meas) if gp else None
    report["cross_validation"] = {"folds": n_folds}
    total = n_folds * len(methods) + (2 * len(by_payload) if by_payload else 0)
    with tqdm(total=total, desc="cross-validation", leave=False, disable=not show_progress,
              file=sys.stderr) as bar:
        for method in methods:
            per_fold = cross_validate(method, nominal, meas, n_folds, rng, settings, split, on_fold=bar.update)
            report["cross_validation"][method] = {"mean_position_mm": float(per_fold.mean()),
                                                  "per_fold_mm": per_fold.tolist()}
        if by_payload:
            held = {"payloads_kg": [float(meas.payload_kg[f[0]]) for f in by_payload]}
            for method in ("poe", options.method):
                per = cross_validate(method, nominal, meas, len(by_payload), rng, settings, by_payload,
                                     on_fold=bar.update)
                held[method] = {"mean_position_mm": float(per.mean()), "per_payload_mm": per.tolist()}
            report["held_out_payloads"] = held
    report["warnings"] = _warnings(report, nominal, options.method)
    model = fitted.model
    if gp:
        judge = report.get("held_out_payloads") or report["cross_validation"]
        gp_mm, poe_mm = judge[options.method]["mean_position_mm"], judge["poe"]["mean_position_mm"]
        where = "held-out payloads" if "held_out_payloads" in report else f"{n_folds}-fold CV"
        if gp_mm >= poe_mm:
            keep = "kept (--keep-gp)" if options.keep_gp else "calibration.json holds the POE model"
            report["warnings"].append(f"{options.method} is worse than poe on {where} "
                                      f"({gp_mm:.4f} vs {poe_mm:.4f} mm): {keep}")
            if not options.keep_gp:
                model = fit("poe", nominal, meas, rng, settings).model
                report["fallback"] = {"to": "poe", "judged_on": where, "gp_mm": gp_mm, "poe_mm": poe_mm}
    return report, model


def _warnings(report: dict, nominal, method: str) -> list[str]:
    """When the fit cannot be trusted: too few poses, or a training error far below the held-out one."""
    out = []
    need = recommended_measurements(method, nominal.n_joints)
    if report["measurements"] < need:
        out.append(f"{report['measurements']} poses are fewer than the {need} recommended for '{method}': "
                   "its held-out error is larger than the training error suggests")
    train = report["training"][method]["mean_position_mm"]
    cv = report["cross_validation"][method]["mean_position_mm"]
    if train < 0.5 * cv:
        out.append(f"training error {train:.4f} mm is under half the cross-validated {cv:.4f} mm: "
                   "trust the cross-validated error")
    return out


def expected_rank(nominal, method: str) -> int:
    """Identifiable parameters with well-spread poses: 12 for base-tool, 6 + 4 r + 2 p for POE."""
    if method == "base-tool":
        return 12
    revolute = int(sum(np.linalg.norm(s[3:]) > 0.5 for s in nominal.joint_twists))
    return 6 + 4 * revolute + 2 * (nominal.n_joints - revolute)


def report_text(report: dict) -> str:
    lines = [f"calibration '{report['method']}' from {report['measurements']} measurements of "
             f"{len(report['joints'])} joints (frame {report['tool_frame']})",
             f"  POE identification: {report['iterations']} iterations, "
             f"{'converged' if report['converged'] else 'NOT converged'}, "
             f"rank {report['identifiable_rank']} of {report['parameters']} parameters"]
    if report["identifiable_rank"] < report["expected_rank"]:
        lines.append(f"  WARNING: rank {report['identifiable_rank']} < {report['expected_rank']} identifiable: "
                     "the poses do not excite every parameter; spread the joints over their ranges")
    for name, e in report["training"].items():
        lines.append(f"  training {name:>17}: position mean {e['mean_position_mm']:.4f} mm, "
                     f"max {e['max_position_mm']:.4f} mm; rotation mean {e['mean_rotation_deg']:.5f} deg")
    cv = report["cross_validation"]
    for name, e in cv.items():
        if name != "folds":
            lines.append(f"  {cv['folds']}-fold CV {name:>16}: mean position error "
                         f"{e['mean_position_mm']:.4f} mm")
    held = report.get("held_out_payloads")
    if held:
        kg = ", ".join(f"{m:g}" for m in held["payloads_kg"])
        for name, e in held.items():
            if name != "payloads_kg":
                lines.append(f"  held-out payload ({kg} kg) {name:>7}: mean position error "
                             f"{e['mean_position_mm']:.4f} mm")
    lines += [f"  WARNING: {w}" for w in report.get("warnings", [])]
    return "\n".join(lines) + "\n"


def _tty(args) -> bool:
    """A progress bar on a terminal, none in CI or with --quiet (as vcpp's own stages do)."""
    return not getattr(args, "quiet", False) and sys.stderr.isatty() and not os.environ.get("CI")


def _errors(model, meas: Measurements) -> dict:
    pos, rot = position_errors_mm(model, meas), rotation_errors_deg(model, meas)
    return {"mean_position_mm": float(pos.mean()), "max_position_mm": float(pos.max()),
            "rms_position_mm": float(np.sqrt(np.mean(pos ** 2))), "mean_rotation_deg": float(rot.mean())}


def _write_atomic(path: Path, text: str) -> None:
    with atomic_open(path) as fh:
        fh.write(text)
