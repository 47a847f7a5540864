"""The recording of a run reaches NumPy and pandas in place: no copy of it in Python, and a long
run's peak memory not much above the recording's own size."""
import gc
import pathlib
import sys
import tracemalloc

import numpy as np
import pytest

from hauv_cosim import System, _native

from conftest import ROOT

SYSTEMS = ROOT / "examples" / "systems"


def status_kib(field: str) -> int:
    """A field of /proc/self/status (VmRSS, VmHWM) in KiB."""
    for line in pathlib.Path("/proc/self/status").read_text().splitlines():
        if line.startswith(field + ":"):
            return int(line.split()[1])
    raise KeyError(field)


def root_base(a: np.ndarray):
    """The object at the bottom of an array's chain of bases (what owns its memory)."""
    while isinstance(a, np.ndarray) and a.base is not None:
        a = a.base
    return a


def test_the_arrays_and_the_data_frame_are_the_recording_in_place():
    run = System(SYSTEMS / "case1.toml").run(stop=1)
    raw = root_base(run.time)
    assert isinstance(raw, _native.RawRun), "the arrays point into the recording"
    assert root_base(run.values) is raw and root_base(run["plant.z"]) is raw
    df = run.to_pandas()
    assert np.shares_memory(df["plant.z"].to_numpy(), run["plant.z"]), "pandas keeps it in place too"
    assert np.shares_memory(df["time"].to_numpy(), run.time)
    with pytest.raises(ValueError, match="read-only"):
        run.time[0] = 1.0
    # The arrays keep the recording alive after the Run and the data frame are gone.
    z = run["plant.z"]
    expected = z.copy()
    del run, df
    gc.collect()
    junk = [np.full(1000, 7.0) for _ in range(1000)]
    assert np.array_equal(z, expected) and len(junk) == 1000


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/self/status")
def test_a_long_all_outputs_run_peaks_at_most_at_1_2_times_the_recording():
    system = System(SYSTEMS / "case1.toml", all_outputs=True)
    system.run(stop=0.1)  # opens the FMUs: what is measured below is the run and its arrays
    gc.collect()
    # Resets the process's peak resident size (VmHWM) to the current one (Linux 4.0 and later).
    try:
        pathlib.Path("/proc/self/clear_refs").write_text("5")
    except OSError:
        pass
    before = status_kib("VmRSS")
    tracemalloc.start()
    run = system.run(stop=500)
    columns = run.to_dict()
    df = run.to_pandas()
    _, python_peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    peak = status_kib("VmHWM") - before
    size = run.rows * (len(run.columns) + 1) * 8
    assert run.rows == 250_001 and len(run.columns) > 70 and len(columns) == len(df.columns)
    print(f"recording {size / 2**20:.1f} MiB; peak above the start {peak / 1024:.1f} MiB "
          f"({peak * 1024 / size:.2f}x); Python's own allocations at most {python_peak / 2**20:.2f} MiB")
    assert peak * 1024 <= 1.2 * size, f"peak {peak} KiB for a recording of {size // 1024} KiB"
    assert python_peak <= 0.05 * size, f"Python allocated {python_peak} bytes: a copy of the recording"
