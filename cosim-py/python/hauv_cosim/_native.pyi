"""Type stubs of the extension module hauv_cosim._native (the Rust master; see cosim-py/src/lib.rs)."""

import os
import pathlib
from typing import Mapping, Optional, Sequence, Union

_Path = Union[str, "os.PathLike[str]"]

__version__: str

class CosimError(Exception):
    """An error of the master; the message is what the `cosim` CLI prints."""

    kind: str
    instance: Optional[str]
    function: Optional[str]
    time: Optional[float]
    status: Optional[str]
    fmu_message: Optional[str]
    exit_code: int
    run: object

class RawRun:
    """The rows of a run, read in place by NumPy through ``__array_interface__`` (hauv_cosim.Run
    makes its arrays so); ``data`` is a copy of them as bytes."""

    columns: list[str]
    data: bytes
    rows: int
    time: float
    wall: float
    counts: dict[str, tuple[int, int, int]]
    solvers: dict[str, dict[str, int]]
    ended: Optional[tuple[str, float, str]]

class System:
    """A system of FMU instances read from a .toml system file or a .ssp archive."""

    def __new__(
        cls,
        path: _Path,
        *,
        set: Sequence[str] = ...,
        algorithm: Optional[str] = ...,
        step: Optional[float] = ...,
        stop: Optional[float] = ...,
        all_outputs: bool = ...,
        inputs: Sequence[_Path] = ...,
        tolerance: Optional[float] = ...,
        fmus: Mapping[str, _Path] = ...,
        preload: Sequence[_Path] = ...,
        parameter_set: Optional[str] = ...,
    ) -> "System": ...
    @property
    def path(self) -> pathlib.Path: ...
    @property
    def instances(self) -> list[str]: ...
    @property
    def start(self) -> float: ...
    @property
    def stop(self) -> float: ...
    @property
    def step(self) -> float: ...
    @property
    def algorithm(self) -> str: ...
    def parameters(self) -> dict[str, dict[str, Union[float, int, bool, str]]]: ...
    def set(self, assignment: str) -> None: ...
    def fmus(self) -> dict[str, pathlib.Path]: ...
    def inputs(self) -> list[pathlib.Path]: ...
    def relocate(self, fmus: dict[str, _Path] = ..., inputs: Optional[Sequence[_Path]] = ...) -> None: ...
    def check(self) -> tuple[list[str], list[str]]: ...
    def run_raw(
        self,
        *,
        stop: Optional[float] = ...,
        set: Sequence[str] = ...,
        algorithm: Optional[str] = ...,
        all_outputs: bool = ...,
        output: Optional[_Path] = ...,
        timeout: Optional[float] = ...,
    ) -> RawRun: ...
    def run_variant(
        self, index: int, assignments: Sequence[str], path: Optional[_Path] = ...
    ) -> tuple[bytes, dict]: ...

def algorithms() -> list[tuple[str, str]]: ...
def variants(vary: Sequence[str]) -> list[list[str]]: ...
def summary_csv(columns: Sequence[str], results: Sequence[dict]) -> str: ...
