"""Occlusion rays emitted and cast batch by batch, on as many threads as numba may use.

Each worker takes the next batch of cameras, writes its rays into its own cache-sized buffer
(compiled, without the GIL) and hands them to Embree (which releases the GIL too), so emission
and ray casting of different batches overlap across the cores.
"""

from __future__ import annotations

import threading

import numba
import numpy as np

from vcpp_pinhole.frustum_jit import PointBlocks, RayBuffer, Scan
from vcpp_pinhole.occlusion import Occluders


def cast_batches(scan: Scan, blocks: PointBlocks, occluders: Occluders | None, buffers: list[RayBuffer],
                 batch_rays: int) -> tuple[np.ndarray, np.ndarray]:
    """(test point of each pair, Embree's answer per pair: -1 = clear), pairs in ``scan`` order.
    One buffer per worker; each must hold ``batch_rays`` or the widest camera's pairs."""
    pj = np.empty(scan.total, np.int32)
    hits = np.full(scan.total, -1, np.int32)
    lift, shift = (occluders.lift_m, occluders.shift) if occluders is not None else (0.0, np.zeros(3))
    blocks.lifted(lift, shift)  # computed once here, read by every worker
    pending = iter(list(scan.batches(batch_rays)))
    lock, failures = threading.Lock(), []

    def work(rays: RayBuffer) -> None:
        try:
            while True:
                with lock:
                    batch = next(pending, None)
                if batch is None:
                    return
                first, last = batch
                k = int(scan.offsets[first])
                n = blocks.emit(scan, first, last, rays, pj[k:], lift, shift)
                if occluders is not None and n:
                    hits[k:k + n] = occluders.hits(*rays.head(n))
        except BaseException as exc:  # re-raised in the caller's thread
            failures.append(exc)

    helpers = [threading.Thread(target=work, args=(rays,), daemon=True) for rays in buffers[1:]]
    for thread in helpers:
        thread.start()
    work(buffers[0])
    for thread in helpers:
        thread.join()
    if failures:
        raise failures[0]
    return pj, hits


def worker_count(scan: Scan, batch_rays: int) -> int:
    """Threads worth starting: numba's current thread count, at most one per batch."""
    batches = -(-scan.total // max(1, batch_rays))
    return max(1, min(numba.get_num_threads(), batches))
