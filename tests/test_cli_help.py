"""The instant CLI: --help, --version and `plugins` import no heavy library; every argument is
documented with its default; `vcpp stages` lists options from the Options dataclasses."""

import argparse
import dataclasses
import json
import subprocess
import sys
import types

import pytest

import vcpp
from vcpp.cli import build_parser, main, plugin_table
from vcpp.plugins import check_plugins, load_plugins

from pathlib import Path

MISSIONS = Path(__file__).resolve().parents[1] / "missions"
HEAVY = ("numpy", "scipy", "trimesh", "pycolmap", "pinocchio", "numba", "osmium", "pymavlink",
         "highspy", "sklearn", "skimage", "embreex", "shapely", "tqdm")


def modules_after(argv: list[str]) -> set[str]:
    code = ("import json, sys\nfrom vcpp.cli import main\ntry:\n    main(%r)\nexcept SystemExit:\n    pass\n"
            "print(json.dumps(sorted(sys.modules)), file=sys.stderr)" % (argv,))
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    return set(json.loads(done.stderr.strip().splitlines()[-1]))


@pytest.mark.parametrize("argv", [["--help"], ["--version"], ["plugins"], ["plugins", "--json"],
                                  ["plan", "--help"], ["stages"]])
def test_light_commands_import_no_heavy_library(argv):
    loaded = {m.split(".")[0] for m in modules_after(argv)}
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))
    assert not {m for m in loaded if m.startswith("vcpp_") and m != "vcpp_spiral"} - {
        "vcpp_arm", "vcpp_calib", "vcpp_cover", "vcpp_coverage_check", "vcpp_district", "vcpp_exporters",
        "vcpp_mavlink", "vcpp_mesh",
        "vcpp_multirotor", "vcpp_osm", "vcpp_patches", "vcpp_pinhole", "vcpp_recon", "vcpp_samplers",
        "vcpp_sequencing", "vcpp_viewplan"}


def test_first_party_registration_is_lazy():
    """Every first-party stage is registered by import path, so its module is not imported yet."""
    plugins = load_plugins()
    eager = [f"{k}/{e.name}" for k, r in plugins.registries.items() for e in r
             if e.loaded and e.plugin != "spiral"]
    assert eager == [], ("register these first-party stages lazily in the plugin's __init__.py: "
                         "register.lazy('name', 'package.module:Class') instead of register.add(Class)")


def test_a_mission_imports_only_its_stages():
    code = ("import sys\nfrom vcpp.plugins import load_plugins\np = load_plugins()\n"
            "p.solvers.get('greedy')\nprint('vcpp_cover.greedy' in sys.modules, 'vcpp_viewplan.rkga_solver' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.stdout.split() == ["True", "False"], done.stderr


def all_actions(parser: argparse.ArgumentParser, where: str = "vcpp"):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from all_actions(sub, f"{where} {name}")
        elif not isinstance(action, (argparse._HelpAction, argparse._VersionAction)):
            yield where, parser, action


def test_every_argument_has_help_with_its_default(plugins):
    parser = build_parser(plugins, chosen="*")  # every plugin command's arguments too
    undocumented = [f"{w} {a.dest}" for w, _, a in all_actions(parser) if not (a.help or "").strip()]
    assert undocumented == []
    for where, sub, action in all_actions(parser):
        if action.option_strings and action.default not in (None, False, [], ""):
            text = " ".join(sub.format_help().split())
            assert f"(default: {action.default})" in text, f"{where} {action.option_strings[0]}"


def test_help_shows_defaults(capsys):
    with pytest.raises(SystemExit):
        main(["check", "--help"])
    out = capsys.readouterr().out
    assert "random seed of the checker's context (default: 0)" in " ".join(out.split())


def test_stages_lists_options_with_type_unit_default(capsys):
    assert main(["stages", "sampler", "offset"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("sampler 'offset' (plugin samplers): The thesis's")
    assert "distance_m      float | none [m], default none" in out
    from vcpp_samplers.offset import OffsetSampler

    for f in dataclasses.fields(OffsetSampler.Options):  # one line per option, nothing invented
        assert sum(line.split()[0] == f.name for line in out.splitlines()[1:]) == 1


def test_stages_overview_names_every_stage(capsys, plugins):
    assert main(["stages"]) == 0
    out = capsys.readouterr().out
    for kind, registry in plugins.registries.items():
        if len(registry):
            assert f"{kind}: {', '.join(registry.names())}" in out


def test_stages_did_you_mean(capsys):
    assert main(["stages", "solver", "rkgaa"]) == 2
    assert "no solver named 'rkgaa' is installed (did you mean 'rkga'?)" in capsys.readouterr().err
    assert main(["stages", "samplr"]) == 2
    assert "no stage kind 'samplr' (did you mean 'sampler'?)" in capsys.readouterr().err


def test_plugins_check_reports_a_stage_that_fails_to_import():
    mod = types.ModuleType("half_broken")

    @vcpp.hookimpl
    def vcpp_register_samplers(register):
        register.lazy("ghost", "a_module_that_does_not_exist.sampler:Ghost")

    mod.vcpp_register_samplers = vcpp_register_samplers
    plugins = load_plugins(extra=[("half", mod)])
    assert "half ((in process)): samplers: ghost" in plugin_table(plugins)  # listed without importing
    assert check_plugins(plugins) == 1
    table = plugin_table(plugins)
    assert "  samplers/ghost: FAILS TO IMPORT: sampler 'ghost' of plugin 'half' could not be imported" in table
    assert "No module named 'a_module_that_does_not_exist'" in table


def test_plugins_check_passes_for_the_first_party_plugins(capsys):
    assert main(["plugins", "--check"]) == 0
    assert "FAILS TO IMPORT" not in capsys.readouterr().out


def test_stages_describes_every_installed_stage(plugins):
    from vcpp.stagedoc import describe

    for kind, registry in plugins.registries.items():
        if len(registry):
            text = describe(plugins, kind)
            assert all(f"'{name}'" in text for name in registry.names())


def test_stages_show_meaning_unit_and_allowed_values(capsys):
    """`vcpp stages solver ilp`: each option's type, unit, default, declared range and meaning."""
    assert main(["stages", "solver", "ilp"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert ("time_limit_s float [s], default 60.0, > 0: wall time for the lp-round heuristic and "
            "the HiGHS MIP together") in out
    assert "heuristic_share float, default 0.5, in (0, 1): share of time_limit_s" in out
    assert main(["stages", "platform", "multirotor"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "battery_reserve float, default 0.2, in [0, 1): share of battery_s" in out


@pytest.mark.parametrize("table, line", [
    ("camera", "  max_incidence_deg  float [deg], default 90.0, in (0, 90]: largest angle between"),
    ("requirement", "  ratio         float, default 1.0, in (0, 1]: share of the patches"),
    ("origin", "  lat_deg  float [deg], default (required), in [-90, 90]: latitude"),
])
def test_stages_lists_the_mission_tables_from_their_declarations(capsys, table, line):
    """[camera], [requirement] and [origin] are listed like a stage's options, from the same
    declarations that check them (one line per field, nothing invented)."""
    from vcpp.model.camera_table import CameraTable
    from vcpp.model.requirement import Requirement
    from vcpp.model.scene import GeoOrigin

    assert main(["stages", table]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"mission table [{table}]: ") and any(l.startswith(line) for l in out.splitlines())
    cls = {"camera": CameraTable, "requirement": Requirement, "origin": GeoOrigin}[table]
    assert [l.split()[0] for l in out.splitlines()[1:]] == [f.name for f in dataclasses.fields(cls)]
    assert main(["stages"]) == 0 and "mission tables: camera, requirement, origin" in capsys.readouterr().out
