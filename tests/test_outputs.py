"""Outputs are all-or-nothing: one failing exporter leaves the output folder untouched."""

import types
from dataclasses import dataclass
from pathlib import Path

import pytest

import vcpp
from vcpp.errors import UnsafePlanError
from vcpp.model.mission import StageSpec, load_mission
from vcpp.options import Options
from vcpp.outputs import write_outputs
from vcpp.pipeline import run
from vcpp.plugins import load_plugins

MISSIONS = Path(__file__).resolve().parents[1] / "missions"


class Refuser:
    name = "refuser"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        pass

    def __init__(self, options):
        self.options = options

    def export(self, problem, ctx):
        (problem.out_dir / "half-written.txt").write_text("x")
        raise UnsafePlanError("leg 3 comes within 0.4 m of a wall (clearance 2 m)")


def test_failing_exporter_leaves_no_partial_output(tmp_path):
    mod = types.ModuleType("refuser_plugin")
    mod.vcpp_register_exporters = vcpp.hookimpl(lambda register: register.add(Refuser))
    plugins = load_plugins(extra=[("refuser", mod)])
    mission = load_mission(MISSIONS / "01_box_inspection.toml")
    mission = mission.__class__(**{**mission.__dict__, "outputs": mission.outputs + (StageSpec(kind="outputs", name="refuser", where="outputs[3]"),)})
    plan = run(mission, plugins)
    out = tmp_path / "out"
    with pytest.raises(UnsafePlanError, match="leg 3"):
        write_outputs(plan, out, plugins)
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []
