"""The `mesh` target: any file trimesh reads, scaled and placed by the mission."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np
import trimesh

from vcpp.errors import InputFileError
from vcpp.model.scene import ImportSummary, Scene
from vcpp.stages import StageBase, StageContext

from vcpp_mesh.diagnosis import diagnose_and_repair
from vcpp_mesh.placement import Placement, place


EXAMPLE_MESH = Path(__file__).parent / "data" / "ellipsoid.obj"


class MeshTarget(StageBase):
    """A part or statue from a mesh file (relative paths start at the mission file's folder),
    diagnosed and repaired before planning (``vcpp_mesh.diagnosis``): refused when it cannot
    define an outside."""

    name: ClassVar[str] = "mesh"
    conformance_options: ClassVar[dict] = {"file": str(EXAMPLE_MESH), "height_m": 3.0}

    @dataclass(frozen=True, kw_only=True)
    class Options(Placement):
        file: str
        """mesh file trimesh reads (OBJ, PLY, STL, glTF/GLB, OFF ...); a relative path starts at the mission file's folder"""
        ground: bool = True
        """add a ground plane at ground_z_m that occludes and bounds the airspace"""
        ground_z_m: float = 0.0
        """height of the ground plane (and where on_ground rests the mesh)"""

    def build(self, ctx: StageContext) -> Scene:
        o = self.options
        path = ctx.resolve(o.file)
        ground = o.ground_z_m if o.ground else None
        repaired, diagnosis = diagnose_and_repair(read_mesh(path), path.name)
        mesh = place(repaired, o, ground)
        extents = "extents " + " x ".join(f"{e:.2f}" for e in mesh.extents) + " m"
        return Scene(targets=(mesh,), ground_z_m=ground, target_names=(path.stem,),
                     summary=ImportSummary(lines=(diagnosis.line(path.name) + f"; {extents}",),
                                           diagnosis=diagnosis.to_dict()))


def read_mesh(path: Path) -> trimesh.Trimesh:
    """One triangle mesh from a file; a clear error when missing, unreadable or empty."""
    if not path.is_file():
        raise InputFileError(f"mesh file not found: {path}")
    try:
        loaded = trimesh.load(path, force="mesh")
    except Exception as exc:  # trimesh raises many kinds for bad files
        raise InputFileError(f"cannot read mesh {path}: {read_problem(exc, path)}") from None
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise InputFileError(f"mesh file {path} holds no triangles")
    if not np.all(np.isfinite(loaded.vertices)):
        raise InputFileError(f"mesh file {path} has non-finite vertex coordinates")
    return loaded


def read_problem(exc: Exception, path: Path) -> str:
    """What a reader's exception means, in words (a KeyError's text alone is just ``'y'``)."""
    kind = path.suffix.lstrip(".").upper() or "mesh"
    if isinstance(exc, KeyError):
        return f"not a valid {kind} file: a required field ({exc.args[0] if exc.args else '?'}) is missing"
    if isinstance(exc, IndexError):
        return f"not a valid {kind} file: a face refers to a vertex that does not exist"
    if isinstance(exc, (UnicodeDecodeError, EOFError)):
        return f"not a valid {kind} file: it ends early or holds bytes that are not {kind} data"
    text = str(exc).strip()
    if len(text.split()) < 3:
        return f"not a valid {kind} file ({type(exc).__name__}{': ' + text if text else ''})"
    return f"not a valid {kind} file: {text}"
