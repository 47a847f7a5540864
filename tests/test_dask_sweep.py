"""Sweeps on a Dask cluster (hauv-sweep): a real scheduler and two workers started here as
separate processes on 127.0.0.1, against `cosim sweep`; a worker killed mid-sweep; an invalid
value; a scheduler that is not there. Every process a test starts is ended by its PID."""
import csv
import os
import pathlib
import signal
import socket
import subprocess
import sys
import time

import pyarrow.parquet as pq
import pytest

from conftest import ROOT
from test_cosim import cosim

VENV_BIN = pathlib.Path(sys.executable).parent
CASE1 = ROOT / "examples" / "systems" / "case1.toml"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def stop_processes(procs):
    for p in procs:
        if p.poll() is None:
            os.kill(p.pid, signal.SIGTERM)
    deadline = time.monotonic() + 10
    for p in procs:
        try:
            p.wait(timeout=max(0.1, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            os.kill(p.pid, signal.SIGKILL)
            p.wait(timeout=10)


class Cluster:
    """`dask scheduler` and `dask worker` processes (one thread each, no nanny: the PID is the
    worker's own)."""

    def __init__(self, tmp, workers=2):
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        self.log = open(tmp / "cluster.log", "w")
        self.scheduler = self._start(["scheduler", "--host", "127.0.0.1", "--port", str(self.port), "--no-dashboard"])
        self.workers = []
        try:
            self._wait(lambda c: True)
            for k in range(workers):
                self.workers.append(self._start([
                    "worker", self.address, "--nthreads", "1", "--no-nanny", "--no-dashboard",
                    "--host", "127.0.0.1", "--name", f"w{k}", "--local-directory", str(tmp / f"w{k}"),
                ]))
            self._wait(lambda c: len(c.nthreads()) == workers)
        except BaseException:
            self.close()
            raise

    def _start(self, args):
        return subprocess.Popen([str(VENV_BIN / "dask"), *args], stdout=self.log, stderr=subprocess.STDOUT,
                                cwd=ROOT)

    def _wait(self, ready, timeout=60):
        from distributed import Client

        deadline = time.monotonic() + timeout
        while True:
            try:
                with Client(self.address, timeout=2) as c:
                    if ready(c):
                        return
            except OSError:
                pass
            if time.monotonic() > deadline:
                raise AssertionError(f"the cluster at {self.address} did not come up")
            time.sleep(0.2)

    def close(self):
        stop_processes([*self.workers, self.scheduler])
        self.log.close()


@pytest.fixture
def cluster(tmp_path):
    c = Cluster(tmp_path)
    yield c
    c.close()


def hauv_sweep(*args, timeout=300):
    return subprocess.run([str(VENV_BIN / "hauv-sweep"), *map(str, args)], capture_output=True, text=True,
                          cwd=ROOT, timeout=timeout)


def summary_rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def without(rows, column):
    k = rows[0].index(column)
    return [r[:k] + r[k + 1:] for r in rows]


def assert_same_sweep(dask_dir, cosim_dir, n):
    for k in range(n):
        a, b = dask_dir / f"run_{k}.csv", cosim_dir / f"run_{k}.csv"
        assert a.read_bytes() == b.read_bytes(), f"run {k}"
    assert not (dask_dir / f"run_{n}.csv").exists()
    d, c = summary_rows(dask_dir / "summary.csv"), summary_rows(cosim_dir / "summary.csv")
    assert len(d) == n + 1
    assert without(d, "wall_s") == without(c, "wall_s"), "the same summary but for the wall times"


def start_sweep(cluster, out, runs):
    """hauv-sweep of `runs` seeds of case 1 to 30 s, one run per task, on `cluster`, running."""
    return subprocess.Popen([str(VENV_BIN / "hauv-sweep"), str(CASE1), "--vary", f"plant.seed=1:{runs}", "--stop", "30",
                             "--chunk", "1", "--out-dir", str(out), "--scheduler", cluster.address],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)


def wait_for_runs(p, out, n, timeout=120):
    """Until `n` runs of the sweep `p` have come back into `out` (the sweep still running)."""
    deadline = time.monotonic() + timeout
    while len(list(out.glob("run_*.csv"))) < n:
        assert p.poll() is None, p.communicate()
        assert time.monotonic() < deadline, "no run came back"
        time.sleep(0.01)


VARY = ["--vary", "plant.seed=1:16", "--vary", "controller.algorithm=1,2"]


def test_a_sweep_on_a_cluster_equals_cosim_sweep(cluster, tmp_path):
    r = hauv_sweep(CASE1, *VARY, "--stop", 3, "--out-dir", tmp_path / "dask", "--scheduler", cluster.address)
    assert r.returncode == 0, r.stderr
    assert "32 runs in" in r.stdout and "0 failed" in r.stdout
    cosim("sweep", CASE1, *VARY, "--stop", 3, "--out-dir", tmp_path / "cosim", "--jobs", 2)
    assert_same_sweep(tmp_path / "dask", tmp_path / "cosim", 32)
    # The summary names the values that made each run, and the Parquet table is the CSV's.
    rows = summary_rows(tmp_path / "dask" / "summary.csv")
    head = rows[0]
    assert head[:7] == ["run", "assignments", "time", "wall_s", "status", "plant.seed", "controller.algorithm"]
    assert rows[3][5:7] == ["2", "1"], "run 2: seed 2, algorithm 1 (the first --vary varies slowest)"
    t = pq.read_table(tmp_path / "dask" / "summary.parquet")
    assert t.column_names == head and t.num_rows == 32
    assert t.column("plant.seed").to_pylist() == [int(r[5]) for r in rows[1:]]
    for c in head:
        if c.startswith("final "):
            k = head.index(c)
            assert t.column(c).to_pylist() == [float(r[k]) for r in rows[1:]], c
    # Neither the scheduler nor a worker failed on the way.
    logs = (tmp_path / "cluster.log").read_text()
    assert "Traceback" not in logs, logs[-2000:]


def test_killing_a_worker_mid_sweep_loses_nothing(cluster, tmp_path):
    out = tmp_path / "dask"
    p = start_sweep(cluster, out, 32)
    try:
        wait_for_runs(p, out, 2)
        victim = cluster.workers[1]
        from distributed import Client

        with Client(cluster.address, timeout=5) as c:
            addr = next(a for a, w in c.scheduler_info()["workers"].items() if w.get("name") == "w1")
            busy = c.processing()[addr]
        os.kill(victim.pid, signal.SIGKILL)
        done_at_kill = len(list(out.glob("run_*.csv")))
        victim.wait(timeout=10)
        stdout, stderr = p.communicate(timeout=300)
    finally:
        stop_processes([p])
    assert done_at_kill < 32 and busy, ("the worker was killed mid-sweep, with work of it in hand", done_at_kill, busy)
    assert p.returncode == 0, stderr
    assert "32 runs in" in stdout and "0 failed" in stdout
    cosim("sweep", CASE1, "--vary", "plant.seed=1:32", "--stop", 30, "--out-dir", tmp_path / "cosim", "--jobs", 2)
    assert_same_sweep(out, tmp_path / "cosim", 32)


def test_an_invalid_value_is_an_error_row_and_the_other_runs_complete(tmp_path):
    # The default cluster: a LocalCluster of this machine, its workers writing the CSVs.
    out = tmp_path / "dask"
    r = hauv_sweep(CASE1, "--vary", "plant.seed=1,-3,2", "--stop", 1, "--out-dir", out, "--workers", 2)
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert "run 1 (plant.seed=-3): plant.seed = -3: -3 is below the declared min 0" in r.stderr
    assert "1 of 3 runs failed" in r.stderr
    rows = summary_rows(out / "summary.csv")
    assert [row[4] for row in rows[1:]] == ["ok", "plant.seed = -3: -3 is below the declared min 0", "ok"]
    assert rows[2][-1] == "", "no final values for the run that could not start"
    assert sorted(p.name for p in out.glob("run_*.csv")) == ["run_0.csv", "run_2.csv"]
    cosim("run", CASE1, "--set", "plant.seed=2", "--stop", 1, "--output", tmp_path / "single.csv")
    assert (out / "run_2.csv").read_bytes() == (tmp_path / "single.csv").read_bytes()
    assert not list(out.glob("*.part-*")), "no temporary files left"
    t = pq.read_table(out / "summary.parquet")
    assert t.column(rows[0][-1]).to_pylist()[1] is None


def test_a_scheduler_that_is_not_there_is_a_clear_error_within_seconds(tmp_path):
    port = free_port()
    t0 = time.monotonic()
    r = hauv_sweep(CASE1, "--vary", "plant.seed=1:2", "--out-dir", tmp_path / "x",
                   "--scheduler", f"tcp://127.0.0.1:{port}", "--timeout", 2, timeout=60)
    took = time.monotonic() - t0
    assert r.returncode == 8, (r.stdout, r.stderr)
    assert f"hauv-sweep: error: cannot reach the Dask scheduler at tcp://127.0.0.1:{port} within 2 s" in r.stderr
    assert "Traceback" not in r.stderr
    assert took < 20, took


def test_bad_arguments_are_clear_errors(tmp_path):
    r = hauv_sweep(CASE1, "--vary", "plant.seed", "--out-dir", tmp_path / "x")
    assert r.returncode == 2 and "is not of the form inst.var=a:b" in r.stderr and "Traceback" not in r.stderr
    r = hauv_sweep(tmp_path / "none.toml", "--vary", "plant.seed=1:2", "--out-dir", tmp_path / "x")
    assert r.returncode == 4 and "none.toml" in r.stderr and "Traceback" not in r.stderr
    r = hauv_sweep(CASE1, "--vary", "plant.seed=1:2", "--chunk", 0)
    assert r.returncode == 2 and "--chunk must be at least 1" in r.stderr


def test_a_worker_unpacks_a_bundle_once_and_keeps_only_the_last_few(tmp_path):
    import gc

    from hauv_cosim import sweep as S

    S._CACHE.clear()
    bundles = [S._bundle(str(CASE1), {"stop": float(k + 1)})[0] for k in range(S._CACHE_SIZE + 2)]
    first = S._system_for(bundles[0])
    folder = pathlib.Path(next(iter(first.fmus().values()))).parent
    assert folder.parent == pathlib.Path(S._workdir()) and folder.is_dir()
    assert S._system_for(bundles[0]) is first, "unpacked once, then reused"
    # What the system runs are the copies sent with the work.
    assert all(pathlib.Path(p).parent == folder for p in first.fmus().values())
    csv, r = first.run_variant(0, ["plant.seed=3"])
    assert r["error"] is None and r["time"] == 1.0 and csv.startswith(b'"time"')
    for b in bundles[1:]:
        S._system_for(b)
    assert list(S._CACHE) == [b["hash"] for b in bundles[-S._CACHE_SIZE:]]
    # Dropped from the cache but still in use: it runs, and its folder stays until it is gone.
    assert folder.is_dir() and first.run_variant(1, ["plant.seed=4"])[1]["error"] is None
    del first
    gc.collect()
    assert not folder.exists(), "the folder goes with the last reference"
    S._CACHE.clear()
    gc.collect()


def test_a_task_that_fails_gives_error_rows_and_the_summary(tmp_path, monkeypatch):
    """A bundle the workers cannot open (its FMU's bytes broken on the way): every task fails, each
    run is an error row naming why, and the summary is still written."""
    from distributed import LocalCluster

    from hauv_cosim import sweep as S

    real = S._bundle

    def broken(path, overrides):
        b, base = real(path, overrides)
        b["fmus"] = [(inst, name, b"not a zip archive") for inst, name, _ in b["fmus"]]
        return b, base

    monkeypatch.setattr(S, "_bundle", broken)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as c:
        r = S.sweep(str(CASE1), ["plant.seed=1:3"], stop=1, out_dir=str(tmp_path / "x"), scheduler=c.scheduler_address)
    assert len(r.failed) == 3 and r.tasks >= 1
    assert all(f["error"].startswith("task failed: CosimError: ") and "fmu-" in f["error"] for f in r.failed)
    rows = summary_rows(tmp_path / "x" / "summary.csv")
    assert len(rows) == 4 and all(row[4].startswith("task failed") for row in rows[1:])
    assert not list((tmp_path / "x").glob("run_*.csv"))


def test_an_ssp_and_an_input_table_sweep_as_in_cosim_with_shared_dir(cluster, tmp_path):
    ssp = ROOT / "out" / "HauvSystem.ssp"
    table = tmp_path / "push.csv"
    table.write_text('"time","plant.f_ext_z"\n0,0\n0.5,20\n1,-20\n')
    for name, system, extra in (("ssp", ssp, []), ("toml", CASE1, ["--input", table])):
        args = [system, "--vary", "plant.seed=1:4", "--stop", 1, *extra]
        r = hauv_sweep(*args, "--out-dir", tmp_path / f"{name}-dask", "--scheduler", cluster.address, "--shared-dir")
        assert r.returncode == 0, r.stderr
        cosim("sweep", *args, "--out-dir", tmp_path / f"{name}-cosim", "--jobs", 2)
        assert_same_sweep(tmp_path / f"{name}-dask", tmp_path / f"{name}-cosim", 4)
    # The table did push: the runs differ from those without it.
    cosim("run", CASE1, "--set", "plant.seed=1", "--stop", 1, "--output", tmp_path / "plain.csv")
    assert (tmp_path / "toml-dask" / "run_0.csv").read_bytes() != (tmp_path / "plain.csv").read_bytes()


def test_more_bad_arguments_are_clear_errors(tmp_path):
    (tmp_path / "file").write_text("")
    r = hauv_sweep(CASE1, "--vary", "plant.seed=1:2", "--out-dir", tmp_path / "file", "--scheduler", "tcp://127.0.0.1:1")
    assert r.returncode == 7 and "--out-dir" in r.stderr and "Traceback" not in r.stderr, r.stderr
    r = hauv_sweep(CASE1, "--vary", "plant.seed=1:2", "--out-dir", tmp_path / "y", "--scheduler", "127.0.0.1", "--timeout", 2)
    assert r.returncode == 8 and "cannot reach the Dask scheduler at 127.0.0.1" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr


def test_a_lost_scheduler_gives_error_rows_and_the_summary(cluster, tmp_path):
    out = tmp_path / "out"
    p = start_sweep(cluster, out, 64)
    try:
        wait_for_runs(p, out, 2)
        os.kill(cluster.scheduler.pid, signal.SIGKILL)
        stdout, stderr = p.communicate(timeout=120)
    finally:
        stop_processes([p])
    assert p.returncode == 2, (stdout, stderr)
    assert "lost the Dask scheduler" in stderr
    rows = summary_rows(out / "summary.csv")
    assert len(rows) == 65, "every run has its row"
    lost = [r for r in rows[1:] if r[4] != "ok"]
    assert lost and all(r[4].startswith("lost the Dask scheduler: ") for r in lost), sorted({r[4][:80] for r in lost})
    ok = [int(r[0]) for r in rows[1:] if r[4] == "ok"]
    assert sorted(int(p.name[4:-4]) for p in out.glob("run_*.csv")) == ok, "a CSV for each run that came back"


def test_a_result_that_cannot_reach_the_killed_scheduler_counts_as_the_scheduler_lost():
    """When the scheduler dies, a result still being fetched can fail with distributed's own
    connection timeout (an OSError naming the scheduler's address) instead of a closed comm; those
    runs were lost with the scheduler, not failed. An OSError of the task itself stays a failure."""
    from distributed.comm.core import CommClosedError

    from hauv_cosim import sweep as S

    addr = "tcp://127.0.0.1:55777"
    timeout = OSError(f"Timed out trying to connect to {addr} after 30 s")
    assert S._task_error(timeout, addr).startswith("lost the Dask scheduler: OSError: Timed out")
    assert S._task_error(CommClosedError("in <TCP (closed)>"), addr).startswith("lost the Dask scheduler")
    # Another address (a worker's), or the task's own I/O error: the task failed.
    other = OSError("Timed out trying to connect to tcp://127.0.0.1:4000 after 30 s")
    assert S._task_error(other, addr).startswith("task failed: OSError")
    assert S._task_error(OSError(28, "No space left on device"), addr).startswith("task failed")
    assert S._task_error(ValueError("bad"), None) == "task failed: ValueError: bad"
