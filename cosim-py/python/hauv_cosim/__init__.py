"""hauv_cosim: the cosim FMI 2.0 Co-Simulation master, in-process in Python.

Load a system of FMUs (a TOML system file or an SSP archive), override parameters and start
values, choose the coupling scheme and the stop time, run it, and get the recorded series as
NumPy arrays (or a pandas DataFrame). The numbers are the CLI's, bit for bit: the same Rust code
runs them. Runs release the GIL while they step, so threads run systems in parallel.

>>> import hauv_cosim
>>> system = hauv_cosim.System("examples/systems/case1.toml", stop=10)
>>> run = system.run(set=["plant.seed=7"])
>>> run["plant.z"][-1], run.time[-1]

Errors raise :class:`CosimError`, whose message is the CLI's and whose attributes say which
instance, function, time and FMI status it concerns.

Sweeps over parameters and seeds, on this machine or a Dask cluster: :mod:`hauv_cosim.sweep`
and its console script ``hauv-sweep``.
"""

from __future__ import annotations

import os
from typing import Iterable, Mapping, Sequence, Union

import numpy as np

from . import _native
from ._native import CosimError, algorithms, summary_csv, variants

__all__ = ["System", "Run", "CosimError", "run", "algorithms", "variants", "summary_csv", "__version__"]
__version__ = _native.__version__

PathLike = Union[str, "os.PathLike[str]"]


def _assignments(set: Union[None, Mapping[str, object], Iterable[str]]) -> list[str]:
    """'inst.var=value' strings from a mapping {"inst.var": value} or an iterable of strings."""
    if set is None:
        return []
    if isinstance(set, str):
        return [set]
    if isinstance(set, Mapping):
        out = []
        for k, v in set.items():
            if isinstance(v, (bool, np.bool_)):
                v = "true" if v else "false"
            out.append(f"{k}={v}")
        return out
    return [str(a) for a in set]


class Run:
    """What a run recorded.

    ``time`` is the array of communication points (row 0 is after initialization), ``values``
    the 2-D array of the recorded columns (one column per name in ``columns``), and
    ``run["inst.var"]`` one column. ``wall`` is the run's wall time in s, ``counts`` the FMI calls
    per instance as (doStep, get, set), ``ended`` (instance, time, message) when an FMU ended
    the simulation itself, ``solvers`` what the integration of each Model Exchange instance
    cost (``{"plant": {"steps": ..., "rhs": ..., "jacobians": ..., ...}}``).
    """

    def __init__(self, raw: "_native.RawRun"):
        self.columns: list[str] = list(raw.columns)
        # The recording in place (no copy): RawRun hands NumPy its block of doubles through
        # __array_interface__, and the array keeps it alive. Read-only, as the recording is.
        table = np.asarray(raw)
        self._table = table
        self.time: np.ndarray = table[:, 0]
        self.values: np.ndarray = table[:, 1:]
        self.rows: int = raw.rows
        self.end_time: float = raw.time
        self.wall: float = raw.wall
        self.counts: dict[str, tuple[int, int, int]] = dict(raw.counts)
        self.ended = raw.ended
        self.solvers: dict[str, dict[str, int]] = {k: dict(v) for k, v in raw.solvers.items()}
        self._index = {c: k for k, c in enumerate(self.columns)}

    def __getitem__(self, name: str) -> np.ndarray:
        """One recorded column by its name, ``"inst.var"`` (or ``"time"``)."""
        if name == "time":
            return self.time
        try:
            return self.values[:, self._index[name]]
        except KeyError:
            raise KeyError(f"{name!r} is not recorded; recorded: {', '.join(self.columns)}") from None

    def __contains__(self, name: str) -> bool:
        return name == "time" or name in self._index

    def __len__(self) -> int:
        return self.rows

    def to_dict(self) -> dict[str, np.ndarray]:
        """{"time": ..., "inst.var": ...} of arrays."""
        d = {"time": self.time}
        d.update({c: self.values[:, k] for k, c in enumerate(self.columns)})
        return d

    def to_pandas(self):
        """A pandas DataFrame with a ``time`` column and one column per recorded variable, over
        the recording in place (no copy: it is read-only, as the arrays are; ``.copy()`` it to
        write)."""
        import pandas as pd

        return pd.DataFrame(self._table, columns=["time", *self.columns], copy=False)

    def plot(self, *variables: str, ax=None):
        """Draw the recorded ``variables`` (``"inst.var"``) over time with matplotlib, one line each,
        in ``ax`` when given (else a new Figure); return the Figure (see :mod:`hauv_cosim.plot`)."""
        from .plot import plot_columns

        return plot_columns(self.to_dict(), variables, ax=ax)

    def __repr__(self) -> str:
        return f"Run({self.rows} rows to t = {self.end_time} s, {len(self.columns)} columns, {self.wall:.3f} s wall)"


class System(_native.System):
    """A system of FMU instances read from a ``.toml`` system file or an ``.ssp`` archive.

    ``System(path, *, set=[], algorithm=None, step=None, stop=None, all_outputs=False,
    inputs=[], tolerance=None, parameter_set=None)`` reads it with the same overrides as the
    ``cosim`` command line: ``parameter_set`` names one of the system's named parameter sets
    (``"case2"``), applied before ``set``, a list of ``"instance.variable=value"`` (parameters
    and start values),
    ``algorithm`` is a coupling scheme's name (``"gauss-seidel"``, ``"jacobi"``, …: see
    :func:`algorithms`), ``inputs`` are CSV tables that drive
    unconnected inputs. ``fmus`` (``{"controller": "PDController.fmu"}``) replaces instances'
    FMUs as the command line's ``--fmu`` does: the system's parameter values and record entries
    that the new FMU lacks are dropped (a note on stderr names each); ``preload`` lists shared
    libraries to load with global symbols first (an FMU written in Python needs none here: it runs
    inside Python). The FMUs are opened once, on first use, and shared by every run of this
    object.
    """

    def run(
        self,
        *,
        stop: float | None = None,
        set: Union[None, Mapping[str, object], Iterable[str]] = None,
        algorithm: str | None = None,
        all_outputs: bool = False,
        output: PathLike | None = None,
        timeout: float | None = None,
    ) -> Run:
        """Run the system and return its :class:`Run`.

        Per-run overrides (the system itself is not changed): ``stop`` (s), ``set`` (a mapping
        ``{"inst.var": value}`` or a list of ``"inst.var=value"``), ``algorithm``, ``all_outputs``
        (record every output of every instance). ``output`` also writes the recording as the
        CLI does: CSV, or Parquet when the name ends in ``.parquet``. ``timeout`` stops the run
        after that many seconds of wall time. The GIL is released while the run steps.

        Raises :class:`CosimError` when an FMU fails; its ``run`` attribute holds the rows
        recorded until then.
        """
        try:
            raw = self.run_raw(
                stop=stop,
                set=_assignments(set),
                algorithm=algorithm,
                all_outputs=all_outputs,
                output=None if output is None else os.fspath(output),
                timeout=timeout,
            )
        except CosimError as e:
            if getattr(e, "run", None) is not None:
                e.run = Run(e.run)
            raise
        return Run(raw)


def run(path: PathLike, **kwargs) -> Run:
    """Read the system at ``path`` and run it once: ``run(path, stop=10, set={...})``.

    Keyword arguments of :meth:`System.run` go to the run; ``step``, ``inputs``, ``tolerance``
    and ``parameter_set`` to :class:`System`.
    """
    load = {k: kwargs.pop(k) for k in ("step", "inputs", "tolerance", "parameter_set") if k in kwargs}
    return System(os.fspath(path), **load).run(**kwargs)
