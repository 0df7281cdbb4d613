"""Where the sub-problems run: in-process (serial), on an embedded Dask LocalCluster, or on an
existing Dask cluster by address (or the usual Dask config / DASK_SCHEDULER_ADDRESS)."""

from __future__ import annotations

import sys
from contextlib import contextmanager
from typing import Callable, Iterator

from vcpp.errors import InputFileError
from vcpp.model.mission import Mission, StageSpec
from vcpp.progress import Progress

from vcpp_district.decompose import SubProblem
from vcpp_district.subproblem import SubResult, solve_subproblem

Report = Callable[[int, int, str], None]  # (done, total, name of the building just finished)


def run_subproblems(mission: Mission, subs: list[SubProblem], scheduler: str | None = None,
                    workers: int = 2, progress: Progress | None = None,
                    report: Report | None = None, fallback: StageSpec | None = None) -> tuple[list[SubResult], dict]:
    """Results in sub-problem order, and how they were run. ``scheduler``: "serial" (in this
    process), None (the Dask config's scheduler-address if set, else an embedded LocalCluster of
    ``workers`` single-threaded processes) or a scheduler address such as tcp://host:8786."""
    progress = progress or Progress.quiet()
    if scheduler == "serial":
        with progress.bar(len(subs), "buildings") as bar:
            results = []
            for sub in subs:
                results.append(solve_subproblem(mission, sub, fallback))
                _done(bar, report, len(results), len(subs), sub.name)
        return results, {"engine": "serial", "workers": 1}
    with _client(scheduler, workers) as (client, how):
        from distributed import as_completed

        futures = [client.submit(solve_subproblem, mission, sub, fallback, key=f"vcpp-district-{sub.index}-{id(subs)}",
                                 pure=False) for sub in subs]
        done = 0
        with progress.bar(len(subs), "buildings") as bar:
            for future in as_completed(futures):
                done += 1
                _done(bar, report, done, len(subs), subs[futures.index(future)].name)
        results = client.gather(futures)
        how["workers"] = len(client.scheduler_info(n_workers=-1)["workers"])
    return sorted(results, key=lambda r: r.index), how


def _done(bar, report: Report | None, done: int, total: int, name: str) -> None:
    bar.update(1)
    if report is not None:
        report(done, total, name)


@contextmanager
def _client(scheduler: str | None, workers: int) -> Iterator[tuple[object, dict]]:
    import dask
    from distributed import Client, LocalCluster

    address = scheduler or dask.config.get("scheduler-address", None)
    if address:
        try:
            client = Client(address, timeout="10s")
        except OSError as exc:
            raise InputFileError(f"--scheduler {address}: no Dask scheduler answers there ({exc})") from None
        with client:
            yield client, {"engine": "dask", "scheduler": str(address)}
        return
    if workers < 1:
        raise InputFileError(f"--workers: must be >= 1, got {workers}")
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                      host="127.0.0.1") as cluster, Client(cluster) as client:
        yield client, {"engine": "dask-local", "scheduler": cluster.scheduler_address}


def stderr_report(done: int, total: int, name: str) -> None:
    print(f"district: {done}/{total} buildings done ({name})", file=sys.stderr, flush=True)
