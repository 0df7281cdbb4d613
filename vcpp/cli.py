"""The `vcpp` command line: plan, scene, check, plugins, stages, and the commands plugins add.

Only the light core is imported up front; a stage's (or a plugin command's) module is imported
when it is used, so ``vcpp --help``, ``--version`` and ``vcpp plugins`` answer at once."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from vcpp import __version__
from vcpp.errors import VcppError
from vcpp.plugins import load_plugins
from vcpp.progress import Progress


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Every option's help ends with its default (argparse's '(default: X)'), except flags."""

    def _get_help_string(self, action: argparse.Action) -> str:
        if isinstance(action, (argparse._StoreTrueAction, argparse._StoreFalseAction)) or action.default is None:
            return action.help or ""
        return super()._get_help_string(action)


def main(argv: list[str] | None = None) -> int:
    """Entry point; user errors print one line and return 2, never a traceback."""
    argv = sys.argv[1:] if argv is None else argv
    if argv == ["--version"]:
        print(f"vcpp {__version__}")
        return 0
    try:
        plugins = load_plugins()
        parser = build_parser(plugins, _chosen_command(argv))
        args = parser.parse_args(argv)
        if not getattr(args, "handler", None):
            parser.print_help()
            return 2
        return int(args.handler(args, plugins) or 0)
    except VcppError as exc:
        print(f"vcpp: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except OSError as exc:  # a file we were asked to read or write could not be
        print(f"vcpp: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("vcpp: interrupted", file=sys.stderr)
        return 130


def _chosen_command(argv: list[str]) -> str | None:
    """The sub-command named on the command line (the first word that is not an option)."""
    return next((a for a in argv if not a.startswith("-")), None)


def _sub(sub, name: str, help: str) -> argparse.ArgumentParser:
    return sub.add_parser(name, help=help, description=help[:1].upper() + help[1:] + ".",
                          formatter_class=HelpFormatter)


def build_parser(plugins, chosen: str | None = None) -> argparse.ArgumentParser:
    """The whole parser; a plugin command's arguments are added (its module imported) only for
    the ``chosen`` command, or for every command when ``chosen`` is '*'."""
    parser = argparse.ArgumentParser(prog="vcpp", description="Visual coverage planning for robotic vision.",
                                     formatter_class=HelpFormatter)
    parser.add_argument("--version", action="version", version=f"vcpp {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    p = _sub(sub, "plan", "plan a mission and write its outputs")
    p.add_argument("mission", type=Path, help="mission file (.toml), e.g. missions/01_box_inspection.toml")
    p.add_argument("-o", "--out", type=Path, required=True, help="output folder (created; files in it replaced)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bars or notes")
    p.set_defaults(handler=cmd_plan)
    s = _sub(sub, "scene", "build a mission's scene and write it for inspection")
    s.add_argument("mission", type=Path, help="mission file (.toml)")
    s.add_argument("-o", "--out", type=Path, required=True, help="folder for the scene's mesh files")
    s.add_argument("-q", "--quiet", action="store_true", help="no progress bars or notes")
    s.set_defaults(handler=cmd_scene)
    c = _sub(sub, "check", "run a checker on a plan folder (or e.g. a COLMAP model)")
    c.add_argument("checker", help=f"one of: {', '.join(plugins.checkers.names()) or 'none installed'}")
    c.add_argument("subject", type=Path, help="what is checked: a plan folder, a model folder or file")
    c.add_argument("--plan", type=Path, default=None, help="plan folder the subject is judged against")
    c.add_argument("-o", "--out", type=Path, default=None,
                   help="report folder (default PLAN/checks/NAME with --plan, else SUBJECT/checks/NAME, "
                        "or beside SUBJECT when it is a file)")
    c.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="checker option (TOML value), repeatable; `vcpp stages checkers NAME` lists them")
    c.add_argument("--seed", type=int, default=0, help="random seed of the checker's context")
    c.add_argument("-q", "--quiet", action="store_true", help="no progress bars or notes")
    c.set_defaults(handler=cmd_check)
    g = _sub(sub, "plugins", "list installed plugins and their stages")
    g.add_argument("--json", action="store_true", help="one JSON list of plugins instead of text")
    g.add_argument("--check", action="store_true",
                   help="also import every stage and report those that fail (slow: loads every library)")
    g.set_defaults(handler=cmd_plugins)
    t = _sub(sub, "stages", "list stages, or one stage's options with type, unit, default and meaning")
    t.add_argument("kind", nargs="?", default=None,
                   help="stage kind (targets, samplers, solvers, ...; singular accepted); all when omitted")
    t.add_argument("name", nargs="?", default=None, help="stage name; every stage of KIND when omitted")
    t.set_defaults(handler=cmd_stages)
    from vcpp.view import command as view

    v = _sub(sub, "view", "draw a plan folder: plan.html (opens offline), plan.glb, optionally plan.png")
    view.add_arguments(v)
    v.set_defaults(handler=lambda args, _plugins: view.run(args))
    for entry in plugins.commands:
        cp = _sub(sub, entry.name, entry.help or entry.cls.help)
        if chosen in (entry.name, "*"):
            command = entry.cls()
            command.add_arguments(cp)
            cp.set_defaults(handler=lambda args, _plugins, _c=command: run_command(_c, args, _plugins))
    return parser


def run_command(command, args, plugins) -> int:
    """A plugin command's run on its parsed arguments and the plugins loaded here; its context's
    relative paths start at the working folder."""
    import numpy as np

    from vcpp.stages import CommandProblem, StageContext

    ctx = StageContext(mission_dir=Path.cwd(), rng=np.random.default_rng(0))
    return command.run(CommandProblem(args=args, plugins=plugins), ctx)


def cmd_plan(args, plugins) -> int:
    """`vcpp plan`: plan the mission, write its outputs, run its checks."""
    from vcpp.model.mission import load_mission
    from vcpp.outputs import run_checks, write_outputs
    from vcpp.pipeline import context, run
    from vcpp.report import plan_summary

    mission = load_mission(args.mission)
    progress = Progress.auto(args.quiet)
    with progress.activate():
        plan = run(mission, plugins, progress)
        write_outputs(plan, args.out, plugins, context(mission, progress))
        print(plan_summary(plan, args.out))
        reports = run_checks(plan, args.out, plugins, context(mission, progress))
    for report in reports:
        print(f"check {report.checker}: {'passed' if report.passed else 'FAILED'}")
        for line in report.lines:
            print(f"  {line}")
    if not plan.coverage.met:
        need = plan.requirement.patches_needed(plan.coverage.n_patches)
        have = int(plan.coverage.covered.sum())
        print(f"vcpp: requirement not met: {have} of {plan.coverage.n_patches} patches seen "
              f">= {plan.requirement.multiplicity} times, {need} needed "
              f"({(~plan.coverage.seeable).sum()} patches no candidate can cover)", file=sys.stderr)
        return 1
    return 0 if all(r.passed for r in reports) else 1


def cmd_scene(args, plugins) -> int:
    """`vcpp scene`: build and describe the mission's scene only."""
    from vcpp.model.mission import load_mission
    from vcpp.pipeline import build_scene, build_stages, context
    from vcpp.scenefiles import write_scene_dir

    mission = load_mission(args.mission)
    stages = build_stages(mission, plugins)
    progress = Progress.auto(args.quiet)
    with progress.activate():
        scene = build_scene(mission, stages, context(mission, progress))
    for path in write_scene_dir(scene, args.out):
        print(f"wrote {path}")
    for line in scene.summary.lines:
        print(line)
    return 0


def cmd_check(args, plugins) -> int:
    """`vcpp check`: run one checker on a plan folder or a file made from it."""
    import tomllib

    import numpy as np

    from vcpp.model.mission import StageSpec
    from vcpp.outputs import write_report
    from vcpp.pipeline import make_stage
    from vcpp.stages import StageContext, run_check

    options = {}
    for item in args.set:
        key, sep, value = item.partition("=")
        if not sep:
            raise VcppError(f"--set expects KEY=VALUE, got {item!r}")
        try:
            options[key.strip()] = tomllib.loads(f"v = {value}")["v"]
        except tomllib.TOMLDecodeError:
            options[key.strip()] = value
    checker = make_stage(plugins.checkers, StageSpec(kind="checks", name=args.checker, options=options, where="check"))
    if not args.subject.exists():
        raise VcppError(f"not found: {args.subject}")
    # judged against a plan, the subject (e.g. the user's COLMAP model) is not written into
    base = args.plan if args.plan is not None else (
        args.subject if args.subject.is_dir() else args.subject.parent)
    out = args.out or (base / "checks" / args.checker)
    created = [p for p in (out.parent, out) if not p.exists()]
    out.mkdir(parents=True, exist_ok=True)
    ctx = StageContext(mission_dir=Path.cwd(), rng=np.random.default_rng(args.seed),
                       progress=Progress.auto(args.quiet))
    try:
        with ctx.progress.activate():
            report = run_check(checker, args.subject, args.plan, out, ctx)
    except BaseException:
        for folder in reversed(created):  # a refused input leaves no empty report folder behind
            if folder.is_dir() and not any(folder.iterdir()):
                folder.rmdir()
        raise
    write_report(report, out)
    print(f"check {report.checker}: {'passed' if report.passed else 'FAILED'}")
    for line in report.lines:
        print(f"  {line}")
    return 0 if report.passed else 1


def cmd_plugins(args, plugins) -> int:
    """`vcpp plugins`: the installed plugins and their stages."""
    from vcpp.plugins import check_plugins

    failures = check_plugins(plugins) if args.check else 0
    if args.json:
        print(json.dumps([p.__dict__ for p in plugins.plugins], indent=1))
    else:
        print(plugin_table(plugins))
    return 1 if failures else 0


def plugin_table(plugins) -> str:
    """One line per plugin: its distribution, version and stages (or why it is unavailable)."""
    lines = []
    for p in plugins.plugins:
        head = f"{p.name} ({' '.join(x for x in (p.distribution, p.version) if x)})"
        if p.error:
            lines.append(f"{head}: UNAVAILABLE: {p.error}")
            continue
        stages = "; ".join(f"{kind}: {', '.join(names)}" for kind, names in sorted(p.stages.items()))
        lines.append(f"{head}: {stages or 'no stages'}")
        lines += [f"  {where}: FAILS TO IMPORT: {error}" for where, error in sorted(p.failed.items())]
    return "\n".join(lines)


def cmd_stages(args, plugins) -> int:
    """`vcpp stages`: stages and their options, or a mission table's keys."""
    from vcpp.stagedoc import describe

    print(describe(plugins, args.kind, args.name))
    return 0


if __name__ == "__main__":
    sys.exit(main())
