"""The `pinhole` visibility model (thesis Alg. 2 with the four conditions of ch. 3.2.3)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Literal

import numba
import numpy as np
import scipy.sparse as sp

from vcpp.model.camera import Camera
from vcpp.model.patches import Patches
from vcpp.model.scene import Scene
from vcpp.model.viewpoints import Viewpoints
from vcpp.options import Annotated, Ge, Options
from vcpp.stages import StageBase, StageContext, Visibility, VisibilityProblem

from vcpp_pinhole.frustum import frustum_pairs
from vcpp_pinhole.casting import cast_batches, worker_count
from vcpp_pinhole.csr_jit import clear_csr
from vcpp_pinhole.frustum_jit import PointBlocks, RayBuffer
from vcpp_pinhole.jit_notice import compile_notice
from vcpp_pinhole.occlusion import Occluders

RAY_BATCH = 32768  # occlusion rays per Embree call: ~0.9 MB of rays, reused while still in cache


class PinholeVisibility(StageBase):
    """A patch is seen when its test points (the centre, or all three vertices with
    ``test = "vertices"``) project into the image, lie within the depth range along the optical
    axis, face the camera within the maximum incidence angle, and have a clear line of sight
    past targets, obstacles and ground.

    An instance keeps the occluders' Embree scene, the culling blocks and its ray buffers for the
    next call with the same scene and patches (the sampler's rounds); it casts on numba's thread
    count itself, so one instance is not meant to be called from several threads at once."""

    name: ClassVar[str] = "pinhole"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        test: Literal["centre", "vertices"] = "centre"
        """which points of a patch must pass every test: its centre or all three vertices"""
        occlusion: bool = True
        """cast rays so that a patch hidden behind a surface is not seen"""
        backend: Literal["jit", "numpy"] = "jit"
        """compiled (numba) kernels or the plain-numpy reference"""
        chunk_pairs: Annotated[int, Ge(1000)] = 4_000_000
        """viewpoint-point pairs held at once (bounds memory use): found by the jit scan, tested by numpy"""

    def __init__(self, options: Options | None = None) -> None:
        super().__init__(options)
        self._rays: list[RayBuffer] = []  # one per worker thread, kept between calls (the sampler's rounds)
        self._prepared_for: tuple | None = None

    def compute(self, problem: VisibilityProblem, ctx: StageContext) -> Visibility:
        return Visibility(matrix=self._matrix(problem.scene, problem.patches, problem.camera, problem.viewpoints, ctx))

    def _matrix(self, scene: Scene, patches: Patches, camera: Camera, viewpoints: Viewpoints,
                ctx: StageContext) -> sp.csr_matrix:
        points, owner, blocks, occluders = self._prepared(scene, patches)
        need = 1 if self.options.test == "centre" else 3
        parts, start = [], 0
        with ctx.progress.bar(len(viewpoints), "visibility") as bar, compile_notice(ctx.progress):
            while start < len(viewpoints):  # chunks of at most chunk_pairs pairs (or one viewpoint)
                centres, rotations = viewpoints.positions_m[start:], viewpoints.rotations[start:]
                if blocks is not None:
                    offsets, pj, hits = self._cast_jit(camera, centres, rotations, blocks, occluders)
                else:
                    step = max(1, self.options.chunk_pairs // max(1, len(points)))
                    offsets, pj, hits = self._cast_numpy(camera, centres[:step], rotations[:step], points, owner,
                                                         patches, occluders)
                stop = start + len(offsets) - 1
                indptr, indices = clear_csr(offsets, pj, hits, owner, len(patches), need)
                parts.append(sp.csr_matrix((np.ones(len(indices), bool), indices, indptr),
                                           shape=(stop - start, len(patches))))
                bar.update(stop - start)
                start = stop
        if not parts:
            return sp.csr_matrix((0, len(patches)), dtype=bool)
        matrix = parts[0] if len(parts) == 1 else sp.vstack(parts, format="csr")
        matrix.has_sorted_indices = True  # clear_csr emits each row's patches ascending, once
        return matrix

    def _prepared(self, scene: Scene, patches: Patches):
        """Test points, their owners, culling blocks and the occluders' Embree scene, built once
        per (scene, patches): the sampler's later rounds call again with the same ones."""
        if self._prepared_for is None or self._prepared_for[0] is not scene or self._prepared_for[1] is not patches:
            points, owner = self._test_points(patches)
            blocks = PointBlocks(points, patches.normals[owner]) if self.options.backend == "jit" else None
            occluders = Occluders(occluder_triangles(scene)) if self.options.occlusion else None
            self._prepared_for = (scene, patches, (points, owner, blocks, occluders))
        return self._prepared_for[2]

    def _test_points(self, patches: Patches) -> tuple[np.ndarray, np.ndarray]:
        if self.options.test == "centre":
            return patches.centers_m, np.arange(len(patches), dtype=np.int32)
        points = patches.vertex_samples_m.reshape(-1, 3)
        return points, np.repeat(np.arange(len(patches), dtype=np.int32), 3)

    def _cast_jit(self, camera, centres, rotations, blocks: PointBlocks, occluders: Occluders | None):
        """Compiled tests for the first viewpoints, as many as keep their pairs within
        ``chunk_pairs`` (the tree walk's memory grows with the pairs found, not those tested),
        then their occlusion rays in cache-sized batches on worker threads, each through its own
        reused buffer: (offsets per viewpoint, test point of each pair, Embree's answer per pair)."""
        scan = blocks.scan(camera, centres, rotations, self.options.chunk_pairs, numba.get_num_threads())
        size = max(RAY_BATCH, int(np.diff(scan.offsets).max(initial=0)))
        workers = worker_count(scan, RAY_BATCH)
        self._rays = [b for b in self._rays if len(b) >= size][:workers]
        self._rays += [RayBuffer(size) for _ in range(workers - len(self._rays))]
        pj, hits = cast_batches(scan, blocks, occluders, self._rays, RAY_BATCH)
        return scan.offsets, pj, hits

    def _cast_numpy(self, camera, centres, rotations, points, owner, patches, occluders: Occluders | None):
        """The same with plain numpy tests and one Embree call (the reference backend)."""
        vi, pj = frustum_pairs(camera, centres, rotations, points, patches.normals, owner)
        offsets = np.concatenate([[0], np.cumsum(np.bincount(vi, minlength=len(centres)))])
        hits = np.full(len(pj), -1, np.int32)
        if occluders is not None:
            hits = occluders.hits(*occluders.rays(points[pj], patches.normals[owner[pj]], centres[vi]))
        return offsets, pj.astype(np.int32), hits


def occluder_triangles(scene: Scene) -> np.ndarray:
    """(t, 3, 3): what blocks sight: the real scene (the target mesh itself, the obstacles and
    the ground plane); the patches' samples lie on the target's faces and their rays start
    ``Occluders.lift_m`` off them."""
    ground = scene.ground_mesh()
    meshes = scene.targets + scene.obstacles + ((ground,) if ground is not None else ())
    return np.concatenate([m.triangles for m in meshes])
