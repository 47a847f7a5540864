"""The fixtures of the FMUs that tests are about by name (the plant's physics, the controller's
algorithms, the ocean's seas, the export layer's test FMU): a pytest plugin of conftest.py. A test
that holds for every FMU is parametrised over the FMU manifest instead (conftest.every_fmu); a new
FMU needs nothing here."""
import pathlib

import pytest

from conftest import fmu_path


@pytest.fixture(scope="session")
def oscillator_fmu() -> pathlib.Path:
    return fmu_path("Oscillator")


@pytest.fixture(scope="session")
def plant_fmu() -> pathlib.Path:
    return fmu_path("HauvPlant")


@pytest.fixture(scope="session")
def controller_fmu() -> pathlib.Path:
    return fmu_path("HauvController")


@pytest.fixture(scope="session")
def ocean_fmu() -> pathlib.Path:
    return fmu_path("HauvOcean")


@pytest.fixture(scope="session")
def pendulum_fmu() -> pathlib.Path:
    return fmu_path("Pendulum")
