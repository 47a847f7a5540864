"""Plot recorded variables of a run over time: ``hauv-plot RESULT VAR... [-o out.png]``.

RESULT is a CSV or Parquet file the master wrote (``cosim run``: a ``time`` column, then columns
named ``instance.variable``). Each VAR is drawn over time in one axes, x labelled "time (s)",
y the variables' names, the title the file's name. Without ``-o`` the figure is shown in a
window. Needs matplotlib (``pip install hauv_cosim[plot]``), and pyarrow for Parquet.

From Python: :func:`plot_result` returns the matplotlib Figure; ``hauv_cosim.Run.plot`` draws a
run held in memory.
"""

from __future__ import annotations

import argparse
import csv
import pathlib
import sys
from typing import Mapping, Sequence

import numpy as np

#: The figure's size in inches and its resolution: a PNG of 1000 x 600 pixels.
FIGSIZE = (10.0, 6.0)
DPI = 100


def read_result(path) -> dict[str, np.ndarray]:
    """The columns of a CSV or Parquet result, by name, as float arrays."""
    path = pathlib.Path(path)
    if path.suffix.lower() == ".parquet":
        import pyarrow.parquet as pq

        table = pq.read_table(path)
        return {n: np.asarray(table.column(n).to_numpy(), dtype=float) for n in table.column_names}
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError(f"{path}: empty file")
    names = rows[0]
    data = np.array([[float(x) for x in r] for r in rows[1:] if r], dtype=float).reshape(-1, len(names))
    return {n: data[:, k] for k, n in enumerate(names)}


def plot_columns(columns: Mapping[str, np.ndarray], variables: Sequence[str], title: str = "", ax=None):
    """Draw ``columns[v]`` over ``columns["time"]`` for each v in ``variables``; return the Figure.

    An unknown name raises KeyError with the names there are."""
    if ax is None:
        import matplotlib.figure

        fig = matplotlib.figure.Figure(figsize=FIGSIZE, dpi=DPI)
        ax = fig.add_subplot()
    else:
        fig = ax.figure
    if not variables:
        raise ValueError("name at least one variable to plot")
    missing = [v for v in variables if v not in columns]
    if missing:
        known = ", ".join(n for n in columns if n != "time")
        raise KeyError(f"not in the result: {', '.join(missing)}; there are: {known}")
    for v in variables:
        ax.plot(columns["time"], columns[v], label=v)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(", ".join(variables))
    if title:
        ax.set_title(title)
    if len(variables) > 1:
        ax.legend()
    ax.grid(True, alpha=0.3)
    return fig


def plot_result(result, variables: Sequence[str], output=None, ax=None):
    """Plot ``variables`` of the result file ``result`` (in ``ax`` when given); save to ``output``
    (PNG, SVG, PDF, by its extension) when given. Returns the matplotlib Figure."""
    result = pathlib.Path(result)
    fig = plot_columns(read_result(result), variables, title=result.name, ax=ax)
    if output is not None:
        fig.savefig(output, dpi=DPI)
    return fig


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="hauv-plot", description=__doc__.split("\n\n")[0])
    p.add_argument("result", help="a CSV or Parquet file written by cosim run")
    p.add_argument("variables", nargs="+", metavar="VAR", help="columns to plot, instance.variable")
    p.add_argument("-o", "--output", help="write the figure to this file (PNG by default) instead of showing it")
    a = p.parse_args(argv)
    ax = None
    if a.output is None:
        import matplotlib.pyplot as plt

        ax = plt.subplots(figsize=FIGSIZE, dpi=DPI)[1]
    try:
        plot_result(a.result, a.variables, a.output, ax=ax)
    except (OSError, KeyError, ValueError) as e:
        print(f"hauv-plot: error: {e.args[0] if isinstance(e, KeyError) else e}", file=sys.stderr)
        return 2
    if a.output is None:
        plt.show()
    else:
        print(f"{a.output}: {', '.join(a.variables)} over time")
    return 0


if __name__ == "__main__":
    sys.exit(main())
