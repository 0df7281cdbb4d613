"""District planning: decomposition, the merge, and the same plan serially, on an embedded
LocalCluster and on a real `dask scheduler` + two `dask worker` processes on 127.0.0.1."""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

from vcpp.cli import main
from vcpp.model.mission import load_mission
from vcpp_district.decompose import decompose
from vcpp_district.options import DistrictOptions
from vcpp_district.planner import plan_district

ROOT = Path(__file__).resolve().parents[3]
MISSION = ROOT / "missions" / "23_helsinki_district_dask.toml"  # three Senate Square blocks, [district] on Dask
SERIAL = DistrictOptions(scheduler="serial")


def _fingerprint(plan):
    return (plan.route.order.tolist(), np.round(plan.viewpoints.positions_m, 9).tolist(),
            plan.coverage.per_patch_count.tolist(), round(plan.route.total_s, 6))


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    mission = load_mission(MISSION)
    return mission, plan_district(mission, options=SERIAL)


def test_decomposition_gives_one_subproblem_per_target_mesh_with_its_occluders(serial):
    mission, plan = serial
    subs = decompose(plan.scene, plan.info["district"]["reach_m"])
    assert [s.name for s in subs] == list(plan.scene.target_names) and len(subs) >= 2
    solids = dict(zip((*plan.scene.target_names, *plan.scene.obstacle_names),
                      (*plan.scene.targets, *plan.scene.obstacles)))
    reach = plan.info["district"]["reach_m"]
    for s in subs:
        assert len(s.scene.targets) == 1 and s.scene.origin == plan.scene.origin
        assert s.name not in s.scene.obstacle_names and len(s.scene.obstacles) >= 1
        mine = cKDTree(s.scene.targets[0].vertices)
        for name, mesh in solids.items():  # what is left out is farther than the camera reaches
            if name != s.name and name not in s.scene.obstacle_names:
                assert mine.query(mesh.vertices)[0].min() > reach


def test_merge_covers_the_district_with_fewer_viewpoints_than_the_sub_covers(serial, recheck_coverage):
    _, plan = serial
    recheck_coverage(plan)  # samples, pieces and faces of every building kept through the merge
    d = plan.info["district"]
    assert d["all_subproblems_met"] and plan.coverage.met
    assert d["merged_viewpoints"] <= d["pooled_viewpoints"] == sum(t["chosen"] for t in d["targets"])
    # every building's patches are in the district's patch set, tagged with the target index
    assert sorted(set(plan.patches.part.tolist())) == list(range(d["subproblems"]))
    assert len(plan.route.order) == d["merged_viewpoints"]


@pytest.mark.slow
def test_embedded_local_cluster_gives_the_serial_plan(serial):
    mission, plan = serial
    seen = []
    dask_plan = plan_district(mission, options=DistrictOptions(workers=2), report=lambda d, t, n: seen.append((d, t)))
    assert dask_plan.info["district"]["engine"] == "dask-local" and dask_plan.info["district"]["workers"] == 2
    assert _fingerprint(dask_plan) == _fingerprint(plan)
    n = plan.info["district"]["subproblems"]
    assert seen == [(k, n) for k in range(1, n + 1)]  # progress: buildings done / total


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
def test_real_scheduler_and_two_workers_on_loopback_give_the_serial_plan(serial, tmp_path):
    mission, plan = serial
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    dask = [sys.executable, "-m", "dask"]
    procs = [subprocess.Popen([*dask, "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        for _ in range(2):
            procs.append(subprocess.Popen([*dask, "worker", address, "--nworkers", "1", "--nthreads", "1",
                                           "--host", "127.0.0.1", "--no-dashboard"], env=env,
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        _wait_for_workers(address, 2)
        remote = plan_district(mission, options=DistrictOptions(scheduler=address))
        assert remote.info["district"]["engine"] == "dask" and remote.info["district"]["workers"] == 2
        assert _fingerprint(remote) == _fingerprint(plan)
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            p.wait(timeout=20)


def _wait_for_workers(address: str, n: int, timeout_s: float = 40.0) -> None:
    from distributed import Client

    deadline = time.monotonic() + timeout_s
    while True:
        try:
            with Client(address, timeout="5s") as client:
                client.wait_for_workers(n, timeout=max(1.0, deadline - time.monotonic()))
                return
        except (OSError, TimeoutError):
            if time.monotonic() > deadline:
                raise


def test_unreachable_scheduler_is_one_clear_error(serial):
    from vcpp.errors import InputFileError

    mission, _ = serial
    with pytest.raises(InputFileError, match="no Dask scheduler answers there"):
        plan_district(mission, options=DistrictOptions(scheduler=f"tcp://127.0.0.1:{_free_port()}"))


@pytest.mark.slow
def test_district_command_writes_the_plan_and_reports_buildings_done(serial, tmp_path):
    _, plan = serial
    out = tmp_path / "out"
    run = subprocess.run([sys.executable, "-m", "vcpp.cli", "district", str(MISSION), "-o", str(out),
                          "--scheduler", "serial"], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-2000:]
    n = plan.info["district"]["subproblems"]
    assert [line.split(" (")[0] for line in run.stderr.splitlines() if line.startswith("district: ")] == \
        [f"district: {k}/{n} buildings done" for k in range(1, n + 1)]
    assert (out / "plan.json").is_file() and f"district: {n} sub-problems on serial" in run.stdout


def test_district_command_with_no_scheduler_there_is_one_line_and_exit_2(tmp_path):
    out = tmp_path / "out"
    run = subprocess.run([sys.executable, "-m", "vcpp.cli", "district", str(MISSION), "-o", str(out),
                          "--scheduler", f"tcp://127.0.0.1:{_free_port()}", "--quiet"],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 2 and "no Dask scheduler answers there" in run.stderr
    assert len(run.stderr.strip().splitlines()) == 1 and not out.exists()


@pytest.mark.slow
def test_vcpp_plan_of_the_district_mission_runs_it_on_dask_and_gets_the_serial_plan(serial, tmp_path):
    _, plan = serial
    out = tmp_path / "out"
    run = subprocess.run([sys.executable, "-m", "vcpp.cli", "plan", str(MISSION), "-o", str(out)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-2000:]
    assert "subproblems" in run.stdout and "decompose" in run.stdout  # the district's stages ran
    doc = json.loads((out / "plan.json").read_text())
    assert doc["mission"]["district"] == {"workers": 2}
    got = np.array([r["position_m"] for r in doc["viewpoints"]], float)
    assert np.allclose(got, plan.viewpoints.positions_m, atol=1e-6)
    assert doc["coverage"]["per_patch_count"] == plan.coverage.per_patch_count.tolist()


@pytest.mark.parametrize("table, message", [
    ("workers = 0", "district.workers: must be >= 1, got 0"),
    ("reach_m = 5.0", "district.reach_m: 5 m is less than the camera's depth_max_m + the platform's clearance_m (33 m)"),
    ("schedular = 'serial'", "unknown key 'schedular'"),
    ("fallback_sampler = { name = 'dilatoin' }", "no sampler named 'dilatoin'"),
    ("fallback_sampler = { count = 3 }", 'district.fallback_sampler: must be a table with name = "SAMPLER", got'),
])
def test_a_bad_district_table_is_one_line_and_exit_2(tmp_path, capsys, table, message):
    text = MISSION.read_text().replace("workers = 2 ", table + " ").replace(
        "../../shared", str(ROOT.parent / "shared"))
    path = tmp_path / "bad.toml"
    path.write_text(text)
    assert main(["plan", str(path), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "out").exists()


def _kiosk_mission(tmp_path, fallback: str = ""):
    """A 3 m pavilion of the Esplanadi (way 165642842): its walls lie below the 3 m minimum
    altitude, where the offset sampler puts its candidates, so only its roof is seen."""
    text = MISSION.read_text().replace("bbox_latlon_deg = [60.1695, 24.9505, 60.1705, 24.9525]",
                                       'targets = ["way/165642842"]').replace(
        "../../shared", str(ROOT.parent / "shared")).replace("target_patches = 200", "target_patches = 120")
    text = text.replace("workers = 2 ", 'scheduler = "serial"\n' + fallback + "\n")
    path = tmp_path / "kiosk.toml"
    path.write_text(text)
    return load_mission(path)


def test_a_fallback_sampler_covers_what_the_missions_sampler_cannot(tmp_path):
    from vcpp.pipeline import run

    plain = run(_kiosk_mission(tmp_path))
    assert not plain.coverage.met and plain.info["district"]["targets"][0]["sampler"] == "offset"
    mission = _kiosk_mission(tmp_path, 'fallback_sampler = { name = "dilation", count = 300, depth_min_m = 4.0 }')
    plan = run(mission)
    t = plan.info["district"]["targets"][0]
    assert t["sampler"] == "dilation" and t["met"] and plan.coverage.met
    assert plan.coverage.covered_ratio > plain.coverage.covered_ratio + 0.3
    again = plan_district(mission, options=DistrictOptions(scheduler="serial", fallback_sampler=mission.raw["district"]["fallback_sampler"]))
    assert _fingerprint(again) == _fingerprint(plan)  # the fallback's random stream is fixed by the seed too
