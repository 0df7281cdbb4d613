"""The plugin manager: entry points, VCPP_DISABLE_PLUGINS, broken plugins, hook contract."""

import sys
import types

import pytest

import vcpp
from vcpp import hookspecs
from vcpp.options import Options
from vcpp.plugins import load_plugins
from vcpp.stages import KINDS


def test_first_party_stages_are_registered(plugins):
    assert {"box", "boxes", "cylinder", "mesh"} <= set(plugins.targets.names())
    assert "uniform" in plugins.patchers and "pinhole" in plugins.visibility_models
    assert {"offset", "sphere"} <= set(plugins.samplers.names())
    assert "greedy" in plugins.solvers and "multirotor" in plugins.platforms
    assert {"plan-json", "viewpoints-csv", "coverage-ply"} <= set(plugins.exporters.names())


def test_every_kind_has_a_hook():
    for kind in KINDS:
        assert callable(getattr(hookspecs, f"vcpp_register_{kind}")), kind
        assert getattr(hookspecs, f"vcpp_register_{kind}").__doc__


def test_disable_one_and_all(monkeypatch):
    monkeypatch.setenv("VCPP_DISABLE_PLUGINS", "samplers")
    p = load_plugins()
    assert "offset" not in p.samplers and "greedy" in p.solvers
    assert "samplers" not in [i.name for i in p.plugins]
    monkeypatch.setenv("VCPP_DISABLE_PLUGINS", "*")
    assert len(load_plugins().solvers) == 0


def test_broken_hook_marks_plugin_unavailable(monkeypatch):
    broken = types.ModuleType("broken_plugin")

    @vcpp.hookimpl
    def vcpp_register_samplers(register):
        raise RuntimeError("boom")

    broken.vcpp_register_samplers = vcpp_register_samplers
    p = load_plugins(extra=[("broken", broken)])
    info = {i.name: i for i in p.plugins}["broken"]
    assert info.error == "RuntimeError in vcpp_register_samplers: boom" and info.stages == {}
    assert "offset" in p.samplers  # the others still work


def test_misspelt_hook_fails_loudly():
    bad = types.ModuleType("bad_plugin")

    @vcpp.hookimpl
    def vcpp_register_sampler(register):  # missing "s"
        pass

    bad.vcpp_register_sampler = vcpp_register_sampler
    with pytest.raises(Exception, match="unknown hook"):
        load_plugins(extra=[("bad", bad)])


def test_in_process_plugin_adds_a_stage(plugins):
    from vcpp_samplers.offset import OffsetSampler  # reuse a real stage under a new name

    mod = types.ModuleType("extra_plugin")
    renamed = type("Renamed", (OffsetSampler,), {"name": "offset-copy"})

    @vcpp.hookimpl
    def vcpp_register_samplers(register):
        register.add(renamed)

    mod.vcpp_register_samplers = vcpp_register_samplers
    p = load_plugins(extra=[("extra", mod)])
    assert p.samplers.entry("offset-copy").plugin == "extra"


class OldShapeVisibility:
    """A visibility model written for the contract before #12: five loose arguments."""

    name = "old-shape"
    Options = Options

    def __init__(self, options=None):
        self.options = options

    def compute(self, scene, patches, camera, viewpoints, ctx):
        raise AssertionError("never called: refused when registered")


OLD_SHAPE_LINE = (r"plugin 'oldie': visibility model 'old-shape' \(.*OldShapeVisibility\) does not fit the "
                  r"visibility model contract: compute\(scene, patches, camera, viewpoints, ctx\) where vcpp "
                  r"calls compute\(problem, ctx\) \(see vcpp's docs/architecture.md\)")


def test_old_shape_stage_registered_eagerly_is_refused_and_a_mission_says_why():
    from vcpp.errors import MissionError
    from vcpp.model.mission import StageSpec
    from vcpp.pipeline import make_stage

    mod = types.ModuleType("oldie_plugin")
    mod.vcpp_register_visibility_models = vcpp.hookimpl(lambda register: register.add(OldShapeVisibility))
    p = load_plugins(extra=[("oldie", mod)])
    info = {i.name: i for i in p.plugins}["oldie"]
    assert info.error and "compute(scene, patches, camera, viewpoints, ctx) where vcpp calls" in info.error
    assert "pinhole" in p.visibility_models  # the others still work
    spec = StageSpec(kind="visibility", name="old-shape", where="visibility")
    with pytest.raises(MissionError, match="visibility.name: " + OLD_SHAPE_LINE):
        make_stage(p.visibility_models, spec)


def test_old_shape_stage_registered_lazily_is_refused_when_a_mission_uses_it(monkeypatch):
    from vcpp.errors import MissionError
    from vcpp.model.mission import StageSpec
    from vcpp.pipeline import make_stage

    module = types.ModuleType("oldie_stages")
    module.OldShapeVisibility = OldShapeVisibility
    monkeypatch.setitem(sys.modules, "oldie_stages", module)
    mod = types.ModuleType("oldie_plugin")
    mod.vcpp_register_visibility_models = vcpp.hookimpl(
        lambda register: register.lazy("old-shape", "oldie_stages:OldShapeVisibility"))
    p = load_plugins(extra=[("oldie", mod)])
    spec = StageSpec(kind="visibility", name="old-shape", where="visibility")
    with pytest.raises(MissionError, match="visibility.name: .*" + OLD_SHAPE_LINE):
        make_stage(p.visibility_models, spec)
