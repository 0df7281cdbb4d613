"""Stages that use other stages get them from the pipeline: resolved when the mission loads, a
misspelt name refused before any stage runs, the instance handed over through the context."""

import subprocess
import sys
import types
from dataclasses import dataclass
from pathlib import Path

import pytest

import vcpp
from vcpp.errors import MissionError, StageError
from vcpp.model.mission import StageSpec, load_mission
from vcpp.model.scene import Scene
from vcpp.options import Options
from vcpp.pipeline import build_stages, resolve_uses, run
from vcpp.plugins import load_plugins
from vcpp.testing import context

MISSIONS = Path(__file__).resolve().parents[1] / "missions"
BOX = MISSIONS / "01_box_inspection.toml"


class RecordingTarget:
    """A target that records that it ran (then gives up), to show what ran before an error."""

    name = "recording"
    ran: list = []

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        pass

    def __init__(self, options=None):
        self.options = options

    def build(self, ctx) -> Scene:
        RecordingTarget.ran.append("target")
        raise StageError("the recording target ran")


def with_stages(mission, **specs):
    stages = {**mission.stages, **{k: StageSpec(kind=k, name=v.pop("name"), options=v, where=k)
                                   for k, v in specs.items()}}
    return mission.__class__(**{**mission.__dict__, "stages": stages})


@pytest.fixture(scope="module")
def recording_plugins():
    mod = types.ModuleType("recording_plugin")
    mod.vcpp_register_targets = vcpp.hookimpl(lambda register: register.add(RecordingTarget))
    return load_plugins(extra=[("recording", mod)])


@pytest.mark.parametrize("solver", [{"name": "lkh", "cover": "gredy"},
                                    {"name": "cover-lkh-ls", "covers": ["greedy", "lp-rond"]},
                                    {"name": "rkga-sctsp", "seed_cover": "ilpp"}])
def test_a_misspelt_solver_option_fails_before_any_stage_runs(recording_plugins, solver):
    option, wrong = next((k, v) for k, v in solver.items() if k != "name")
    wrong = wrong if isinstance(wrong, str) else wrong[-1]
    mission = with_stages(load_mission(BOX), target={"name": "recording"}, solver=dict(solver))
    RecordingTarget.ran.clear()
    with pytest.raises(MissionError, match=rf"^solver\.{option}: no solver named '{wrong}' is installed "
                                           r"\(did you mean '[a-z-]+'\?\)"):
        run(mission, recording_plugins)
    assert RecordingTarget.ran == []  # refused when the mission loaded
    mission = with_stages(load_mission(BOX), target={"name": "recording"})
    with pytest.raises(StageError, match="the recording target ran"):  # the same mission, spelt right, runs it
        run(mission, recording_plugins)


def test_the_cli_refuses_a_misspelt_cover_in_one_line_with_exit_2(tmp_path):
    text = BOX.read_text().replace('[solver]\nname = "greedy"', '[solver]\nname = "lkh"\ncover = "gredy"')
    assert 'cover = "gredy"' in text
    mission = tmp_path / "misspelt.toml"
    mission.write_text(text)
    done = subprocess.run([sys.executable, "-m", "vcpp.cli", "plan", str(mission), "-o", str(tmp_path / "out"),
                           "--quiet"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip().splitlines() == [
        "vcpp: error: solver.cover: no solver named 'gredy' is installed (did you mean 'greedy'?) "
        f"(installed: {', '.join(load_plugins().solvers.names())})"]
    assert not (tmp_path / "out").exists()


def test_the_resolved_instance_is_what_the_stage_calls(plugins):
    mission = with_stages(load_mission(BOX), solver={"name": "lkh", "cover": "lp-round"})
    stages = build_stages(mission, plugins)
    uses = resolve_uses(stages, plugins.registries)
    # lkh uses lp-round, which uses greedy (its warm start): both resolved, with default options
    assert set(uses) == {("solvers", "lp-round"), ("solvers", "greedy")}
    assert uses[("solvers", "lp-round")].options == plugins.solvers.get("lp-round").Options()
    ctx = context(uses=uses)
    assert ctx.stage("solvers", "lp-round") is uses[("solvers", "lp-round")]
    with pytest.raises(StageError, match=r"solvers 'ilp' was not resolved for this run: a stage must "
                                         r"declare the stages it calls in its 'uses'"):
        ctx.stage("solvers", "ilp")


def test_the_plan_with_a_resolved_cover_names_it(plugins):
    mission = with_stages(load_mission(BOX), solver={"name": "lkh", "cover": "lp-round"})
    plan = run(mission, plugins)
    assert plan.selection.info["cover"] == "lp-round" and plan.coverage.met
