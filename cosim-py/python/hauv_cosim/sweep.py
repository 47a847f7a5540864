"""Sweeps of a system over parameters and seeds on a Dask cluster (dask.distributed).

The same runs as ``cosim sweep``, with the same arguments, but on any number of machines: each
Dask task runs a chunk of the variants in-process through the master (the GIL released while
it steps). The system file and its FMUs travel to the workers with the work (scattered once to
every worker; no shared filesystem is assumed) and are unpacked once per worker process. Each
run's CSV comes back to the client, which writes ``run_<k>.csv`` byte-identical to ``cosim
sweep``'s, and ``summary.csv`` (the same table ``cosim sweep`` writes) and ``summary.parquet``:
one row per run, with the value of each varied variable and the final value of each recorded
column.

A worker that dies mid-sweep loses only the runs it was doing; Dask gives them to another
worker. A run whose values are invalid (outside an FMU's range, a name that does not exist)
comes back as an error row with its message; the other runs complete.

    hauv-sweep examples/systems/case1.toml --vary plant.seed=1:256 --stop 10 --out-dir sweep
    hauv-sweep ... --scheduler tcp://10.0.0.5:8786     # an existing cluster

Without ``--scheduler`` the sweep starts a LocalCluster on this machine (``--workers``
processes of ``--threads-per-worker`` threads).
"""

from __future__ import annotations

import argparse
import atexit
import contextlib
import hashlib
import os
import pickle
import shutil
import sys
import tempfile
import threading
import time
import uuid
import weakref
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Mapping, Optional, Sequence, Union

from . import CosimError, System, _assignments, algorithms, summary_csv, variants

__all__ = ["sweep", "main", "SweepError", "SweepResult"]

# Exit codes of hauv-sweep: those of `cosim` (`cosim --help`, docs/master.md), and one of its own (8).
EXIT_UNEXPECTED = 1
EXIT_BAD_INPUT = 2
EXIT_RUNS_FAILED = 2
EXIT_IO = 7
EXIT_NO_SCHEDULER = 8


class SweepError(Exception):
    """The sweep could not run (no scheduler, a bad system or --vary); ``exit_code`` is the
    console script's."""

    def __init__(self, message: str, exit_code: int):
        super().__init__(message)
        self.exit_code = exit_code


@dataclass
class SweepResult:
    """What a sweep did: ``results`` are the summary fields of every run, by index."""

    out_dir: str
    columns: list
    results: list = field(default_factory=list)
    wall: float = 0.0
    tasks: int = 0

    @property
    def failed(self) -> list:
        """The runs that ended with an error."""
        return [r for r in self.results if r["error"] is not None]


# --- the worker side -------------------------------------------------------------------------

# Systems unpacked in this process, by bundle hash, most recent last. A long-lived worker that
# serves many sweeps keeps the last few (their FMUs stay loaded); an older one is dropped from the
# cache, and its folder is removed once no chunk still runs it.
_CACHE: "OrderedDict[str, tuple[System, str]]" = OrderedDict()
_CACHE_SIZE = 4
_CACHE_LOCK = threading.Lock()
_WORKDIR: Optional[str] = None


def _workdir() -> str:
    """This process's folder for unpacked bundles: inside the Dask worker's own local directory
    when this is a worker (Dask clears the directories of dead workers when a worker next starts
    there), else a temporary folder; removed when the process exits normally."""
    global _WORKDIR
    # Gone when the directory it was in went (an in-process cluster's worker that closed).
    if _WORKDIR is None or not os.path.isdir(_WORKDIR):
        base = None
        try:
            from distributed import get_worker

            base = get_worker().local_directory
        except (ImportError, ValueError):
            pass
        _WORKDIR = tempfile.mkdtemp(prefix="hauv-sweep-", dir=base)
        atexit.register(shutil.rmtree, _WORKDIR, True)
    return _WORKDIR


def _system_for(bundle: dict) -> System:
    """The bundle's system in this process, unpacked, checked and opened the first time only."""
    key = bundle["hash"]
    with _CACHE_LOCK:
        hit = _CACHE.get(key)
        if hit is not None and os.path.isdir(hit[1]):
            _CACHE.move_to_end(key)
            return hit[0]
        _CACHE.pop(key, None)
        d = tempfile.mkdtemp(prefix=key[:16] + "-", dir=_workdir())
        try:
            def put(name: str, data: bytes) -> str:
                path = os.path.join(d, name)
                with open(path, "wb") as f:
                    f.write(data)
                return path

            system_path = put(bundle["name"], bundle["system"])
            o = dict(bundle["overrides"])
            o["inputs"] = [os.path.join(d, "missing-input.csv")] * len(o.get("inputs", []))
            s = System(system_path, **o)
            fmus = {inst: put(f"fmu-{k}-{name}", data) for k, (inst, name, data) in enumerate(bundle["fmus"])}
            # One copy of an FMU that several instances share.
            for inst, same in bundle["shared"].items():
                fmus[inst] = fmus[same]
            inputs = [put(f"input-{k}-{name}", data) for k, (name, data) in enumerate(bundle["inputs"])]
            s.relocate(fmus, inputs if bundle["inputs"] else None)
            # Open the FMUs now, so that a bad bundle fails here, once, with its reason.
            s.check()
        except BaseException:
            shutil.rmtree(d, ignore_errors=True)
            raise
        # The folder goes with the last reference to the system: a chunk still running a system
        # that was dropped from the cache keeps its input tables.
        weakref.finalize(s, shutil.rmtree, d, True)
        _CACHE[key] = (s, d)
        while len(_CACHE) > _CACHE_SIZE:
            _CACHE.popitem(last=False)
        return s


def _write(path: str, data: bytes):
    """Write a file whole or not at all (a worker killed mid-write leaves no partial CSV, and
    the run's second attempt replaces the file)."""
    part = f"{path}.part-{os.getpid()}-{threading.get_ident()}"
    with open(part, "wb") as f:
        f.write(data)
    os.replace(part, path)


def _run_chunk(bundle: dict, items: list, out_dir: Optional[str] = None) -> list:
    """Run the variants ``items`` [(index, assignments)] of the bundle's system: a list of
    (index, csv bytes, summary fields). With ``out_dir`` (a folder this worker can reach) the
    worker writes each CSV there itself and sends back no bytes."""
    s = _system_for(bundle)
    out = []
    for index, assignments in items:
        path = None if out_dir is None else os.path.join(out_dir, f"run_{index}.csv")
        csv, result = s.run_variant(index, assignments, path)
        out.append((index, csv, result))
    return out


# --- the client side -------------------------------------------------------------------------


def _read(path: str) -> bytes:
    with open(path, "rb") as f:
        return f.read()


def _bundle(path: str, overrides: dict) -> tuple[dict, System]:
    """The system file, its FMUs and input tables as one picklable dict (with its hash), and the
    system as the client reads it."""
    base = System(path, **overrides)
    is_ssp = path.lower().endswith(".ssp")
    fmus, shared, seen = [], {}, {}
    if not is_ssp:
        for inst, fmu in sorted(base.fmus().items()):
            fmu = os.path.realpath(fmu)
            if fmu in seen:
                shared[inst] = seen[fmu]
                continue
            seen[fmu] = inst
            fmus.append((inst, os.path.basename(fmu), _read(fmu)))
    # The input tables of the system file and of the command line.
    inputs = [(os.path.basename(p), _read(p)) for p in base.inputs()]
    b = {
        "name": os.path.basename(path),
        "system": _read(path),
        "overrides": overrides,
        "fmus": fmus,
        "shared": shared,
        "inputs": inputs,
    }
    b["hash"] = hashlib.sha256(pickle.dumps(b, protocol=pickle.HIGHEST_PROTOCOL)).hexdigest()
    return b, base


def _connect(scheduler: Optional[str], workers: int, threads: int, timeout: float):
    """A dask.distributed Client: to `scheduler` (with at least one worker within `timeout`), or
    to a new LocalCluster. Returns (client, cluster or None)."""
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            client = Client(scheduler, timeout=timeout)
        except (OSError, TimeoutError, ValueError) as e:
            raise SweepError(
                f"cannot reach the Dask scheduler at {scheduler} within {timeout:g} s ({type(e).__name__}: {e})",
                EXIT_NO_SCHEDULER,
            ) from None
        try:
            client.wait_for_workers(1, timeout=timeout)
        except (OSError, TimeoutError) as e:
            client.close()
            raise SweepError(
                f"the Dask scheduler at {scheduler} has no worker (waited {timeout:g} s: {type(e).__name__})",
                EXIT_NO_SCHEDULER,
            ) from None
        return client, None
    cluster = LocalCluster(
        n_workers=workers,
        threads_per_worker=threads,
        processes=True,
        dashboard_address=None,
        silence_logs=40,
    )
    try:
        return Client(cluster), cluster
    except BaseException:
        cluster.close()
        raise


class _Progress:
    """A progress bar on stderr (when it is a terminal, or when asked for)."""

    def __init__(self, total: int, enabled: Optional[bool]):
        self.total = total
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self.t0 = time.monotonic()
        self.last = 0.0

    def update(self, done: int, failed: int):
        if not self.enabled:
            return
        now = time.monotonic()
        if done < self.total and now - self.last < 0.2:
            return
        self.last = now
        frac = done / max(self.total, 1)
        bar = "=" * int(30 * frac)
        sys.stderr.write(f"\r[{bar:<30}] {done}/{self.total} runs, {failed} failed, {now - self.t0:.1f} s")
        if done == self.total:
            sys.stderr.write("\n")
        sys.stderr.flush()


def _chunks(items: list, size: int) -> list:
    return [items[k : k + size] for k in range(0, len(items), size)]


def sweep(
    system: str,
    vary: Sequence[str],
    *,
    out_dir: str = "out/sweep",
    set: Union[Sequence[str], Mapping[str, object]] = (),
    algorithm: Optional[str] = None,
    step: Optional[float] = None,
    stop: Optional[float] = None,
    all_outputs: bool = False,
    inputs: Sequence[str] = (),
    tolerance: Optional[float] = None,
    scheduler: Optional[str] = None,
    workers: int = 2,
    threads_per_worker: int = 1,
    chunk: Optional[int] = None,
    timeout: float = 10.0,
    progress: Optional[bool] = None,
    shared_dir: Optional[bool] = None,
) -> SweepResult:
    """Run every combination of the ``vary`` specifications (as ``cosim sweep --vary``) of the
    system at ``system`` on a Dask cluster, writing ``out_dir/run_<k>.csv``, ``summary.csv`` and
    ``summary.parquet``.

    ``scheduler`` is a Dask scheduler's address (``tcp://host:8786``); without it a LocalCluster
    of ``workers`` processes with ``threads_per_worker`` threads each is started and shut down.
    ``chunk`` is the number of runs per task (default: about 16 tasks per worker thread, at
    most 16 runs each: few enough that Dask's cost per task stays small, many enough that no
    thread waits long at the end). ``timeout`` is how long to wait for the scheduler, in s.

    ``shared_dir``: whether every worker can reach ``out_dir`` (this machine's folder, or a
    shared filesystem), so that the workers write the CSVs themselves instead of sending them
    to the client. Default: yes on the LocalCluster this function starts, no on a scheduler
    given by address (no shared filesystem assumed). The files are the same either way.

    The other arguments are those of :class:`hauv_cosim.System`.
    """
    t0 = time.monotonic()
    timeout = 10.0 if timeout is None else float(timeout)
    overrides = {
        "set": _assignments(set),
        "algorithm": algorithm,
        "step": step,
        "stop": stop,
        "all_outputs": all_outputs,
        "inputs": [os.fspath(p) for p in inputs],
        "tolerance": tolerance,
    }
    try:
        import distributed  # noqa: F401
        import pyarrow  # noqa: F401
    except ImportError as e:
        raise SweepError(f"the sweep needs dask.distributed and pyarrow ({e}): pip install 'hauv_cosim[sweep]'",
                         EXIT_BAD_INPUT) from None
    try:
        runs = variants(list(vary))
        bundle, base = _bundle(os.fspath(system), overrides)
        columns, _warnings = base.check()
    except CosimError as e:
        raise SweepError(str(e), e.exit_code) from None
    except OSError as e:
        raise SweepError(str(e), EXIT_IO) from None
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as e:
        raise SweepError(f"--out-dir {out_dir}: {e}", EXIT_IO) from None

    client, cluster = _connect(scheduler, workers, threads_per_worker, timeout)
    result = SweepResult(out_dir=os.fspath(out_dir), columns=list(columns))
    try:
        try:
            _run_on(client, cluster is not None, bundle, runs, base.start, out_dir, result, chunk,
                    workers * threads_per_worker, shared_dir, progress)
        finally:
            try:
                client.close()
            finally:
                if cluster is not None:
                    cluster.close()
    finally:
        # A worker killed while it wrote a CSV (--shared-dir) leaves its temporary file.
        with contextlib.suppress(OSError):
            for name in os.listdir(out_dir):
                if name.startswith("run_") and ".csv.part-" in name:
                    with contextlib.suppress(OSError):
                        os.remove(os.path.join(out_dir, name))
    # A run that did not run has no CSV (not one of an earlier sweep into this folder, nor a
    # whole one of a worker that died after writing it, for a task that then failed).
    for r in result.results:
        if r["error"] is not None and not r["last_row"]:
            with contextlib.suppress(FileNotFoundError):
                os.remove(os.path.join(out_dir, f"run_{r['index']}.csv"))
    result.results.sort(key=lambda r: r["index"])
    text = summary_csv(result.columns, result.results)
    try:
        with open(os.path.join(out_dir, "summary.csv"), "w", encoding="utf-8", newline="") as f:
            f.write(text)
        _write_parquet(os.path.join(out_dir, "summary.csv"), os.path.join(out_dir, "summary.parquet"))
    except OSError as e:
        raise SweepError(f"writing the summary into {out_dir}: {e}", EXIT_IO) from None
    result.wall = time.monotonic() - t0
    return result


def _run_on(client, local: bool, bundle: dict, runs: list, start: float, out_dir: str, result: SweepResult,
            chunk: Optional[int], threads_hint: int, shared_dir: Optional[bool], progress: Optional[bool]):
    """Run the variants on the client's cluster, collecting the rows into `result`. Runs that did
    not come back (a task that failed, the scheduler lost) become error rows."""
    from distributed import as_completed

    if shared_dir is None:
        shared_dir = local
    target = os.path.abspath(out_dir) if shared_dir else None
    parts, pending = {}, set()
    bar = _Progress(len(runs), progress)
    done, failed = 0, 0

    def collect(rows):
        nonlocal done, failed
        for index, csv, r in rows:
            if csv:
                try:
                    _write(os.path.join(out_dir, f"run_{index}.csv"), csv)
                except OSError as e:
                    raise SweepError(f"writing into {out_dir}: {e}", EXIT_IO) from None
            result.results.append(r)
            done += 1
            failed += r["error"] is not None
        bar.update(done, failed)

    # The scheduler's address as distributed names it in its connection errors.
    scheduler = getattr(getattr(client, "scheduler", None), "address", None)
    try:
        threads = sum(client.nthreads().values()) or max(1, threads_hint)
        size = chunk or max(1, min(16, len(runs) // (16 * threads)))
        b = client.scatter(bundle, broadcast=True, hash=False)
        # Keys of this sweep alone: two sweeps of one system on one cluster never share a task.
        tag = uuid.uuid4().hex
        for k, part in enumerate(_chunks(list(enumerate(runs)), size)):
            parts[f"hauv-sweep-{tag}-{k}"] = part
        pending = set(parts)
        futures = [client.submit(_run_chunk, b, part, target, key=key, pure=False) for key, part in parts.items()]
        result.tasks = len(futures)
        for fut in as_completed(futures):
            pending.discard(fut.key)
            try:
                rows = fut.result()
            except Exception as e:  # noqa: BLE001 - any failure of a task is that task's runs' error
                # A task that failed as a whole (its workers died again and again, the worker
                # could not unpack the system, a worker without this package): error rows.
                why = _task_error(e, scheduler)
                rows = [(i, b"", _error_row(i, a, start, why)) for i, a in parts[fut.key]]
            collect(rows)
            fut.release()
    except (OSError, TimeoutError) as e:
        # The scheduler was lost (distributed's CommClosedError is an OSError): the runs that did
        # not come back are error rows, and the summary says so.
        why = f"lost the Dask scheduler: {type(e).__name__}: {e}"
        if not parts:
            parts = {"all": list(enumerate(runs))}
            pending = {"all"}
        collect([(i, b"", _error_row(i, a, start, why)) for key in sorted(pending) for i, a in parts[key]])


def _task_error(e: BaseException, scheduler) -> str:
    """The summary's error of the runs of a task whose result raised `e`: "lost the Dask
    scheduler: ..." when the connection to the scheduler at `scheduler` went (the client cancels
    what it was waiting for, its comm closed, or fetching the result timed out reconnecting to it),
    else "task failed: ..."."""
    from distributed.comm.core import CommClosedError

    text = f"{type(e).__name__}: {e}"
    lost = (
        isinstance(e, CommClosedError)
        or "scheduler-connection-lost" in str(e)
        or (isinstance(e, OSError) and bool(scheduler) and f"connect to {scheduler} " in str(e))
    )
    return f"lost the Dask scheduler: {text}" if lost else f"task failed: {text}"


def _error_row(index: int, assignments: list, start: float, error: str) -> dict:
    """The summary fields of a run that did not run (the keys System.run_variant returns)."""
    return {"index": index, "assignments": list(assignments), "time": start, "wall": 0.0, "last_row": [],
            "error": error, "ended": None}


def _write_parquet(csv_path: str, parquet_path: str):
    """summary.parquet: summary.csv's table, typed (numbers as numbers; empty final values of a
    run that could not start as nulls)."""
    import pyarrow as pa
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    with open(csv_path, newline="", encoding="utf-8") as f:
        header = next(__import__("csv").reader(f))
    real = {c: pa.float64() for c in header if c in ("time", "wall_s") or c.startswith("final ")}
    table = pacsv.read_csv(csv_path, convert_options=pacsv.ConvertOptions(column_types=real))
    pq.write_table(table, parquet_path, compression="zstd")


def main(argv: Optional[Sequence[str]] = None) -> int:
    """The console script ``hauv-sweep``: the arguments of ``cosim sweep`` plus the cluster's."""
    p = argparse.ArgumentParser(
        prog="hauv-sweep",
        description="Run variants of a system on a Dask cluster: one CSV per run, summary.csv and summary.parquet.",
    )
    p.add_argument("system", help="the system: a .toml system file or a .ssp archive")
    p.add_argument("--vary", action="append", required=True, metavar="INST.VAR=A:B|V1,V2",
                   help="inst.var=a:b (integers a..=b) or inst.var=v1,v2,... ; several give their product")
    p.add_argument("--set", action="append", default=[], metavar="INST.VAR=VALUE",
                   help="override a parameter or start value (repeatable)")
    p.add_argument("--algorithm", choices=[name for name, _ in algorithms()], help="coupling scheme (overrides the file)")
    p.add_argument("--step", type=float, help="communication step in s (overrides the file)")
    p.add_argument("--stop", type=float, help="stop time in s (overrides the file)")
    p.add_argument("--all-outputs", action="store_true", help="record every output of every instance")
    p.add_argument("--input", action="append", default=[], metavar="FILE", help="a CSV table that drives unconnected inputs")
    p.add_argument("--tolerance", type=float, help="relative tolerance for every FMU")
    p.add_argument("--out-dir", default="out/sweep", help="folder for the CSV files (default: out/sweep, which git ignores)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler, e.g. tcp://host:8786 (default: a LocalCluster here)")
    p.add_argument("--workers", "--jobs", dest="workers", type=int, default=2,
                   help="worker processes of the LocalCluster (default: 2; --jobs as in cosim sweep)")
    p.add_argument("--threads-per-worker", type=int, default=1, help="threads per LocalCluster worker (default: 1)")
    p.add_argument("--chunk", type=int, help="runs per Dask task (default: about 16 tasks per worker thread, at most 16 runs each)")
    p.add_argument("--timeout", type=float, default=10.0, help="seconds to wait for the scheduler (default: 10)")
    d = p.add_mutually_exclusive_group()
    d.add_argument("--shared-dir", dest="shared_dir", action="store_true", default=None,
                   help="every worker can reach --out-dir (one machine, or a shared filesystem): the workers write "
                        "the CSVs (default on a LocalCluster)")
    d.add_argument("--no-shared-dir", dest="shared_dir", action="store_false",
                   help="the workers send the CSVs to this process (default with --scheduler)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--progress", dest="progress", action="store_true", default=None, help="show the progress bar")
    g.add_argument("--no-progress", dest="progress", action="store_false", help="hide the progress bar")
    a = p.parse_args(argv)
    # The sweep reports what the client meets (a lost scheduler, failed tasks) as error rows and
    # exit codes; the client's own log of it is a traceback a console user does not need.
    import logging

    with contextlib.suppress(ImportError):
        import distributed  # noqa: F401 - it sets its loggers' levels when imported
    for name in ("distributed.client", "distributed.batched"):
        logging.getLogger(name).setLevel(logging.CRITICAL)
    for name in ("workers", "threads_per_worker", "chunk"):
        v = getattr(a, name)
        if v is not None and v < 1:
            p.error(f"--{name.replace('_', '-')} must be at least 1")
    try:
        r = sweep(
            a.system, a.vary, out_dir=a.out_dir, set=a.set, algorithm=a.algorithm, step=a.step, stop=a.stop,
            all_outputs=a.all_outputs, inputs=a.input, tolerance=a.tolerance, scheduler=a.scheduler,
            workers=a.workers, threads_per_worker=a.threads_per_worker, chunk=a.chunk, timeout=a.timeout,
            progress=a.progress, shared_dir=a.shared_dir,
        )
    except SweepError as e:
        print(f"hauv-sweep: error: {e}", file=sys.stderr)
        return e.exit_code
    except Exception as e:  # noqa: BLE001 - the console script says what went wrong, never a traceback
        print(f"hauv-sweep: error: unexpected {type(e).__name__}: {e}", file=sys.stderr)
        return EXIT_UNEXPECTED
    failed = r.failed
    print(
        f"{len(r.results)} runs in {r.tasks} Dask tasks in {r.wall:.3f} s wall; {len(failed)} failed; "
        f"summary: {os.path.join(r.out_dir, 'summary.csv')} and summary.parquet"
    )
    if failed:
        for f in failed[:5]:
            print(f"hauv-sweep: run {f['index']} ({' '.join(f['assignments'])}): {f['error']}", file=sys.stderr)
        print(f"hauv-sweep: error: {len(failed)} of {len(r.results)} runs failed (see summary.csv)", file=sys.stderr)
        return EXIT_RUNS_FAILED
    return 0


if __name__ == "__main__":
    sys.exit(main())
