"""The whole plugin contract: one register hook per stage kind.

A plugin is a module reached through an entry point of the ``vcpp`` group. It implements any of
these hooks with ``@vcpp.hookimpl``; each hook is called once per run with that kind's registry,
and the plugin registers each stage it provides, preferably lazily by name and import path,
``register.lazy("name", "package.module:StageClass")`` (imported only when a mission uses it, so
``vcpp --help`` and ``vcpp plugins`` stay instant; keep the plugin's ``__init__`` free of heavy
imports), or eagerly with ``register.add(StageClass)``. A stage class has a
``name`` ClassVar (what missions select), a nested frozen ``Options`` dataclass (deriving from
``vcpp.options.Options``; its fields are the mission table's keys) and the method of its kind,
described by the Protocol in ``vcpp.stages``. Names are unique per kind across all plugins.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pluggy

hookspec = pluggy.HookspecMarker("vcpp")

from vcpp.kinds import KINDS  # the stage kinds (vcpp.kinds: one vocabulary), one hook each

if TYPE_CHECKING:
    from vcpp.registry import Registry
    from vcpp.stages import (Checker, Command, Exporter, Patcher, Platform, Sampler, Solver,
                             Target, VisibilityModel)


# -- scene ---------------------------------------------------------------------------------------

@hookspec
def vcpp_register_targets(register: "Registry[Target]") -> None:
    """Add target adapters (``build(ctx) -> Scene``): mesh files, primitives, map data."""


@hookspec
def vcpp_register_patchers(register: "Registry[Patcher]") -> None:
    """Add patchers (``patch(scene, ctx) -> Patches``) that divide target surfaces into patches."""


# -- view planning -------------------------------------------------------------------------------

@hookspec
def vcpp_register_samplers(register: "Registry[Sampler]") -> None:
    """Add candidate samplers (``sample(problem, ctx) -> Viewpoints``)."""


@hookspec
def vcpp_register_visibility_models(register: "Registry[VisibilityModel]") -> None:
    """Add visibility models (``compute(scene, patches, camera, viewpoints, ctx) -> csr_matrix``)."""


@hookspec
def vcpp_register_solvers(register: "Registry[Solver]") -> None:
    """Add set-cover and sequencing solvers (``solve(problem, ctx) -> Selection``)."""


# -- motion --------------------------------------------------------------------------------------

@hookspec
def vcpp_register_platforms(register: "Registry[Platform]") -> None:
    """Add platforms (admissible / filter / travel_model / route) for a kind of robot."""


# -- results -------------------------------------------------------------------------------------

@hookspec
def vcpp_register_exporters(register: "Registry[Exporter]") -> None:
    """Add exporters (``export(plan, out_dir) -> [paths]``)."""


@hookspec
def vcpp_register_checkers(register: "Registry[Checker]") -> None:
    """Add checkers (``check(subject, plan_dir, out_dir, ctx) -> CheckReport``), run by
    ``vcpp check NAME`` or from a mission's ``[[checks]]``."""


@hookspec
def vcpp_register_commands(register: "Registry[Command]") -> None:
    """Add ``vcpp`` sub-commands (``add_arguments(parser)``, ``run(args) -> int``)."""
