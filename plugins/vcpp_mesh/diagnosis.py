"""What is wrong with a target mesh, what was repaired, and whether it still defines an outside."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np
import trimesh
from trimesh.graph import connected_component_labels

from vcpp.errors import InputFileError

SOUP_SHARE = 0.5  # more faces than this share no edge with another: a triangle soup, no outside


@dataclass
class Diagnosis:
    faces: int = 0
    shells: int = 0
    closed_shells: int = 0
    open_boundary_edges: int = 0
    non_manifold_edges: int = 0
    inconsistent_edges: int = 0  # manifold edges both faces run the same way (before repair)
    isolated_faces: int = 0  # faces sharing no edge with another
    degenerate_faces: int = 0
    duplicate_faces: int = 0
    repairs: list[str] = field(default_factory=list)

    def to_dict(self) -> dict:
        return asdict(self)

    def line(self, name: str) -> str:
        """One summary line."""
        parts = [f"{self.shells} shell(s), {self.closed_shells} closed",
                 f"{self.open_boundary_edges} open boundary edges", f"{self.non_manifold_edges} non-manifold edges",
                 "orientation consistent" if not self.inconsistent_edges
                 else f"{self.inconsistent_edges} edges with inconsistent orientation",
                 f"{self.degenerate_faces} degenerate and {self.duplicate_faces} duplicate faces"]
        repairs = "; repairs: " + ", ".join(self.repairs) if self.repairs else "; no repairs"
        return f"mesh {name}: {self.faces} faces, " + ", ".join(parts) + repairs


def diagnose_and_repair(mesh: trimesh.Trimesh, name: str) -> tuple[trimesh.Trimesh, Diagnosis]:
    """The mesh as geometry only (vertices welded), degenerate and duplicate faces removed,
    winding made consistent and closed shells turned outside out; refused (InputFileError) when it
    cannot define an outside."""
    d = Diagnosis()
    mesh = trimesh.Trimesh(np.asarray(mesh.vertices, float), np.asarray(mesh.faces), process=True)
    faces = mesh.faces
    size = float(np.linalg.norm(mesh.extents)) or 1.0
    degenerate = (mesh.area_faces <= 1e-12 * size * size) | (faces[:, 0] == faces[:, 1]) | \
                 (faces[:, 1] == faces[:, 2]) | (faces[:, 0] == faces[:, 2])
    d.degenerate_faces = int(degenerate.sum())
    _, first = np.unique(np.sort(faces, axis=1), axis=0, return_index=True)
    duplicate = np.ones(len(faces), bool)
    duplicate[first] = False
    duplicate &= ~degenerate
    d.duplicate_faces = int(duplicate.sum())
    if d.degenerate_faces or d.duplicate_faces:
        mesh = trimesh.Trimesh(mesh.vertices, faces[~(degenerate | duplicate)], process=False)
        mesh.remove_unreferenced_vertices()
        d.repairs.append(f"{d.degenerate_faces + d.duplicate_faces} degenerate or duplicate faces removed")
    if len(mesh.faces) == 0:
        raise InputFileError(f"mesh {name}: every face is degenerate (zero area)")
    d.faces = len(mesh.faces)
    counts = _edge_counts(mesh)
    d.open_boundary_edges, d.non_manifold_edges = int((counts == 1).sum()), int((counts > 2).sum())
    d.inconsistent_edges = _inconsistent(mesh)
    labels = connected_component_labels(mesh.face_adjacency, node_count=len(mesh.faces))
    d.shells = int(labels.max()) + 1
    d.isolated_faces = int((np.bincount(labels) == 1).sum())
    if d.isolated_faces > SOUP_SHARE * d.faces:
        raise InputFileError(f"mesh {name} is a triangle soup: {d.isolated_faces} of {d.faces} faces share no "
                             "edge with another, so it has no outside to inspect; weld its vertices or export "
                             "it as a connected surface")
    if d.inconsistent_edges:
        before = mesh.faces.copy()
        trimesh.repair.fix_winding(mesh)
        flipped = int(np.any(mesh.faces != before, axis=1).sum())
        left = _inconsistent(mesh)
        if left:
            raise InputFileError(f"mesh {name} cannot define an outside: {left} edges keep an inconsistent "
                                 "orientation whichever way its faces are turned (a one-sided surface)")
        d.repairs.append(f"orientation made consistent ({flipped} faces turned)")
    mesh, d.closed_shells, inverted = _outward(mesh, labels)
    if inverted:
        d.repairs.append(f"{inverted} closed shell(s) were inside out: turned")
    return mesh, d


def _edge_counts(mesh: trimesh.Trimesh) -> np.ndarray:
    return np.unique(mesh.edges_sorted, axis=0, return_counts=True)[1]


def _inconsistent(mesh: trimesh.Trimesh) -> int:
    """Edges shared by exactly two faces that both run along it the same way."""
    sorted_edges = mesh.edges_sorted
    _, inverse, counts = np.unique(sorted_edges, axis=0, return_inverse=True, return_counts=True)
    forward = mesh.edges[:, 0] < mesh.edges[:, 1]
    ups = np.bincount(inverse.ravel(), weights=forward, minlength=len(counts))
    return int(((counts == 2) & (ups != 1)).sum())


def _outward(mesh: trimesh.Trimesh, labels: np.ndarray) -> tuple[trimesh.Trimesh, int, int]:
    """Closed shells with a negative signed volume turned; (mesh, closed shells, turned)."""
    faces = mesh.faces.copy()
    tri = mesh.triangles
    signed = np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])) / 6.0
    counts = np.unique(mesh.edges_sorted, axis=0, return_inverse=True, return_counts=True)
    inverse, edge_counts = counts[1].ravel(), counts[2]
    face_open = np.zeros(len(faces), bool)
    np.logical_or.at(face_open, mesh.edges_face, edge_counts[inverse] != 2)
    closed = turned = 0
    for shell in range(int(labels.max()) + 1):
        member = labels == shell
        if face_open[member].any():
            continue
        closed += 1
        if signed[member].sum() < 0:
            faces[member] = faces[member][:, ::-1]
            turned += 1
    if turned:
        mesh = trimesh.Trimesh(mesh.vertices, faces, process=False)
    return mesh, closed, turned
