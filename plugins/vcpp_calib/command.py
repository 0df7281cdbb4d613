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
from vcpp.options import Options
from vcpp.stages import StageBase

from vcpp_calib.calibrate import (METHODS, FitSettings, check_enough, cross_validate, fit, folds,
                                  position_errors_mm, rotation_errors_deg)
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
        kernel: Literal["thesis", "ard"] = "thesis"
        per_output: bool = False
        folds: int = 10
        damping: float = 0.0
        max_iterations: int = 50
        gp_restarts: int = 0
        compare: bool = False

        def __post_init__(self) -> None:
            if self.folds < 0 or self.folds == 1:
                raise ValueError("folds: use 0 (no cross-validation) or at least 2")
            if self.damping < 0:
                raise ValueError("damping: must be >= 0")
            if self.max_iterations < 1:
                raise ValueError("max_iterations: must be >= 1")
            if self.gp_restarts < 0:
                raise ValueError("gp_restarts: must be >= 0")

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
        parser.add_argument("--method", choices=METHODS, default=d.method,
                            help="what is identified: base and tool only, all POE joint frames, "
                                 "or POE plus a GP residual on the joints (and payload)")
        parser.add_argument("--kernel", choices=("thesis", "ard"), default=d.kernel,
                            help="GP kernel: eq. 6.5 (one length scale) or one length scale per input")
        parser.add_argument("--per-output", action="store_true",
                            help="one set of GP hyperparameters per twist component (slower)")
        parser.add_argument("--folds", type=int, default=d.folds, help="k-fold cross-validation (0: off)")
        parser.add_argument("--damping", type=float, default=d.damping,
                            help="damped least-squares lambda of the POE identification (0: Gauss-Newton)")
        parser.add_argument("--iterations", type=int, default=d.max_iterations,
                            help="most POE identification iterations")
        parser.add_argument("--gp-restarts", type=int, default=d.gp_restarts,
                            help="extra random starts of the GP hyperparameter fit")
        parser.add_argument("--compare", action="store_true",
                            help="also cross-validate the other three methods in the report")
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

    def run(self, args: argparse.Namespace) -> int:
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
                                   compare=args.compare)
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
    if options.folds:
        n_folds = min(options.folds, len(meas))
        split = folds(len(meas), n_folds, rng)
        methods = METHODS if options.compare else (options.method,)
        report["cross_validation"] = {"folds": n_folds}
        with tqdm(total=n_folds * len(methods), desc="cross-validation", leave=False,
                  disable=not show_progress, file=sys.stderr) as bar:
            for method in methods:
                per_fold = cross_validate(method, nominal, meas, n_folds, rng, settings, split,
                                          on_fold=bar.update)
                report["cross_validation"][method] = {"mean_position_mm": float(per_fold.mean()),
                                                      "per_fold_mm": per_fold.tolist()}
    return report, fitted.model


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
    cv = report.get("cross_validation")
    if cv:
        for name, e in cv.items():
            if name != "folds":
                lines.append(f"  {cv['folds']}-fold CV {name:>16}: mean position error "
                             f"{e['mean_position_mm']:.4f} mm")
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
