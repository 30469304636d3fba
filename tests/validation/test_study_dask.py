"""Serial and Dask runs of a study give identical stores, also when a worker process is
killed mid-study, and a study killed by a signal resumes to the clean run's result."""

import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
import xarray as xr
import zarr

from biqs.design import DesignSpace, ImpulseSettings, StudyConfig, open_study, run_study
from biqs.design.engine import runner as study_module

pytestmark = pytest.mark.slow

CHUNK = 6
TOML = """
[space]
sampling = "random"
samples = 60
seed = 5
[space.ranges]
k = [600.0, 2000.0]
theta0_deg = [20.0, 55.0]
[space.choices]
n = [2, 3]
[impulse]
impulse = 3.0
t_end = 2.0
dt = 0.005
"""


def config(samples=60):
    space = DesignSpace(ranges={"k": (600.0, 2000.0), "theta0_deg": (20.0, 55.0)},
                        choices={"n": [2, 3]}, samples=samples, sampling="random", seed=5)
    return StudyConfig(space=space, impulse=ImpulseSettings(impulse=3.0, t_end=2.0, dt=0.005))


@pytest.fixture(scope="module")
def client():
    from dask.distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    with Client(cluster) as c:
        yield c
    cluster.close()


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    path = tmp_path_factory.mktemp("serial") / "s.zarr"
    run_study(config(), path, chunk_size=CHUNK)
    return open_study(path).load()


def done_chunks(path) -> int:
    try:
        status = zarr.open_group(str(path), mode="r")["status"][:]
    except (KeyError, FileNotFoundError, ValueError):
        return 0
    return int(np.sum(status != -1)) // CHUNK


def test_dask_local_cluster_equals_serial(serial, client, tmp_path):
    summary = run_study(config(), tmp_path / "d.zarr", scheduler=client, chunk_size=CHUNK)
    assert summary.engine.startswith("dask scheduler") and summary.counts["pending"] == 0
    xr.testing.assert_identical(open_study(tmp_path / "d.zarr").load(), serial)
    assert int(np.sum(serial["status"].values == 1)) > 0      # some designs hit the limit


def test_a_killed_worker_loses_and_doubles_nothing(serial, client, tmp_path, monkeypatch):
    out, writes, killed = tmp_path / "k.zarr", [], {}
    real_write = study_module.write_chunk

    def counted(arrays, start, stop, designs, values):
        writes.append(start)
        real_write(arrays, start, stop, designs, values)

    def killer():
        while done_chunks(out) < 3:
            time.sleep(0.01)
        pid = next(iter(client.run(os.getpid).values()))
        killed["pid"], killed["done"] = pid, done_chunks(out)
        os.kill(pid, signal.SIGKILL)

    monkeypatch.setattr(study_module, "write_chunk", counted)
    thread = threading.Thread(target=killer, daemon=True)
    thread.start()
    run_study(config(), out, scheduler=client, chunk_size=CHUNK)
    thread.join(timeout=30)
    assert killed and killed["done"] < 60 // CHUNK       # killed mid-study
    assert killed["pid"] not in client.run(os.getpid).values()
    assert sorted(writes) == list(range(0, 60, CHUNK))   # every chunk written once
    xr.testing.assert_identical(open_study(out).load(), serial)


def test_a_study_killed_by_a_signal_resumes_to_the_clean_result(serial, tmp_path):
    (tmp_path / "s.toml").write_text(TOML)
    out = tmp_path / "r.zarr"
    proc = subprocess.Popen([sys.executable, "-m", "biqs", "study", "run",
                             str(tmp_path / "s.toml"), "--out", str(out), "--chunk-size",
                             str(CHUNK), "--no-progress"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        while done_chunks(out) < 2 and proc.poll() is None:
            time.sleep(0.01)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(timeout=60)
    left = int(np.sum(open_study(out)["status"].values == -1))
    assert proc.returncode == -signal.SIGKILL and 0 < left < 60
    summary = run_study(config(), out, resume=True)
    assert summary.computed * CHUNK >= left and summary.counts["pending"] == 0
    xr.testing.assert_identical(open_study(out).load(), serial)


def test_a_scheduler_address_runs_on_that_cluster(client, tmp_path):
    small = config(samples=18)
    run_study(small, tmp_path / "serial.zarr", chunk_size=CHUNK)
    summary = run_study(small, tmp_path / "address.zarr", scheduler=client.scheduler.address,
                        chunk_size=CHUNK)
    assert summary.engine == f"dask scheduler {client.scheduler.address}"
    xr.testing.assert_identical(open_study(tmp_path / "address.zarr").load(),
                                open_study(tmp_path / "serial.zarr").load())
