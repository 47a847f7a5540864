"""HauvOcean, the environment as its own component, through the packaged FMUs: the
validators, the three-FMU system in the master, fmpy, libcosim and from its SSP against the plant's
built-in environment, zero external inputs against the two-FMU system, and the sea, wind and current
the ocean makes against their spectra and formulas."""
import math
import shutil

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from conftest import ROOT
from test_cosim import cosim, read_csv

import sys
sys.path.insert(0, str(ROOT / "examples"))
from hauv_fmpy import ENVIRONMENT, POSE, run  # noqa: E402

SYSTEMS = ROOT / "examples" / "systems"


def test_the_outputs_are_the_plants_external_inputs_and_depend_on_the_pose(ocean_fmu, plant_fmu):
    o = read_model_description(str(ocean_fmu))
    p = read_model_description(str(plant_fmu))
    outputs = [v.name for v in o.modelVariables if v.causality == "output"]
    assert outputs == ENVIRONMENT + ["wave_elevation"]
    plant_inputs = {v.name for v in p.modelVariables if v.causality == "input"}
    assert set(ENVIRONMENT) <= plant_inputs
    assert [v.name for v in o.modelVariables if v.causality == "input"] == POSE
    # Direct feedthrough declared: every output depends on the seven inputs.
    inputs = [v for v in o.modelVariables if v.causality == "input"]
    for u in o.outputs:
        assert u.dependencies == inputs, u.variable.name


def position_error(a, b):
    return np.sqrt(sum((a[f"plant.{k}"] - b[f"plant.{k}"]) ** 2 for k in "xyz"))


def rms(m, axis, t0=5.0):
    sel = m["time"] > t0
    return float(np.sqrt(np.mean(m[f"controller.e_{axis}"][sel] ** 2)))


@pytest.mark.parametrize("case", [1, 2])
def test_the_ocean_with_its_defaults_reproduces_the_plants_built_in_environment(tmp_path, case):
    """Plant (built-in wind, current, waves off) + ocean against the plant with them on: the
    ocean's loads are held over each 2 ms communication step (evaluated at its end, at the
    vehicle's pose of its start), the built-in ones follow every RK4 stage."""
    built_in, ocean = tmp_path / "built_in.csv", tmp_path / "ocean.csv"
    cosim("run", SYSTEMS / f"case{case}.toml", "--output", built_in)
    cosim("run", SYSTEMS / f"case{case}_ocean.toml", "--output", ocean)
    a, b = read_csv(built_in), read_csv(ocean)
    assert np.array_equal(a["time"], b["time"])
    err = position_error(a, b)
    ratios = [rms(b, k) / rms(a, k) - 1 for k in "xyz"]
    print(f"case {case}: max position difference {err.max() * 1e3:.4f} mm at t = {a['time'][err.argmax()]}; "
          f"RMS error e_x, e_y, e_z {[round(rms(a, k) * 1e3, 4) for k in 'xyz']} mm built in, "
          f"{[round(rms(b, k) * 1e3, 4) for k in 'xyz']} mm with the ocean ({[f'{r:+.3%}' for r in ratios]})")
    assert err.max() < 0.01
    assert all(abs(r) < 0.10 for r in ratios)
    # The sea the ocean reports is the one the plant reported.
    assert np.max(np.abs(a["plant.wave_elevation"] - b["ocean.wave_elevation"])) < 1e-3


@pytest.mark.importer("a plain fmpy loop (FMU2Slave)", "HauvPlant", "HauvController", "HauvOcean")
@pytest.mark.parametrize("case", [1, 2])
def test_fmpy_runs_the_three_fmu_system_like_the_master(plant_fmu, controller_fmu, ocean_fmu, tmp_path, case):
    out = tmp_path / "master.csv"
    cosim("run", SYSTEMS / f"case{case}_ocean.toml", "--output", out)
    m = read_csv(out)
    record = {"plant": ["x", "y", "z", "q0", "q1", "q2", "q3"], "controller": ["thrust", "torque_x"],
              "ocean": ["f_ext_x", "f_ext_z", "wind_x", "wave_elevation"]}
    f, _ = run(plant_fmu, controller_fmu, case=case, record=record, ocean_path=ocean_fmu)
    assert np.array_equal(m["time"], f["time"])
    for inst, names in record.items():
        for n in names:
            key = f"ocean.{n}" if inst == "ocean" else n
            assert np.array_equal(m[f"{inst}.{n}"], f[key]), f"{inst}.{n}"
    # And it is the built-in environment's flight to within a centimetre.
    g, _ = run(plant_fmu, controller_fmu, case=case, record={"plant": ["x", "y", "z"], "controller": []})
    assert max(np.max(np.abs(g[k] - f[k])) for k in "xyz") < 0.01


def test_zero_external_inputs_leave_the_two_fmu_system_bit_identical(tmp_path):
    """The ocean made silent (calm, no wind, no current) and the plant's built-in environment on:
    the plant gets zeros on all twelve external inputs every step and flies the two-FMU flight."""
    two, three = tmp_path / "two.csv", tmp_path / "three.csv"
    cosim("run", SYSTEMS / "case1.toml", "--output", two)
    cosim("run", SYSTEMS / "case1_ocean.toml", "--output", three,
          "--set", "ocean.wave_model=0", "--set", "ocean.gust_model=0", "--set", "ocean.wind_speed=0",
          "--set", "ocean.current_speed=0", "--set", "plant.enable_wind=true",
          "--set", "plant.enable_current=true", "--set", "plant.enable_waves=true")
    a, b = read_csv(two), read_csv(three)
    for col in a:
        if col in b:
            assert np.array_equal(a[col], b[col]), col
    for n in ENVIRONMENT:
        if f"ocean.{n}" in b:
            assert not np.any(b[f"ocean.{n}"]), n


def test_the_ssp_of_the_three_fmu_system_runs_like_its_system_file(tmp_path):
    ssp = ROOT / "out" / "HauvOceanSystem.ssp"
    assert ssp.exists(), "build-fmu writes out/HauvOceanSystem.ssp"
    a, b = tmp_path / "ssp.csv", tmp_path / "toml.csv"
    cosim("run", ssp, "--stop", "5", "--output", a)
    cosim("run", SYSTEMS / "case1_ocean.toml", "--stop", "5", "--output", b)
    x, y = read_csv(a), read_csv(b)
    common = [c for c in y if c in x]
    assert len(common) >= 8, common
    for c in common:
        assert np.array_equal(x[c], y[c]), c


@pytest.mark.importer("libcosim (libcosimpy), SSP", "HauvPlant", "HauvController", "HauvOcean")
def test_libcosim_runs_the_three_fmu_system_from_its_ssp_like_the_master(plant_fmu, ocean_fmu, tmp_path):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    log_output_level(CosimLogLevel.ERROR)
    ssp_dir = tmp_path / "ssp"
    shutil.unpack_archive(str(ROOT / "out" / "HauvOceanSystem.ssp"), str(ssp_dir), "zip")
    # The SSD names the FMUs relative to itself (resources/); libcosim reads the unpacked folder,
    # and its step from the archive's OSP annotation (no step given here).
    ex = CosimExecution.from_ssp_file(str(ssp_dir))
    pi, oi = ex.slave_index_from_instance_name("plant"), ex.slave_index_from_instance_name("ocean")
    vr_p = {v.name: v.valueReference for v in read_model_description(str(plant_fmu)).modelVariables}
    vr_o = {v.name: v.valueReference for v in read_model_description(str(ocean_fmu)).modelVariables}
    obs = CosimObserver.create_last_value()
    ex.add_observer(observer=obs)
    stop, step = 4.0, 0.002
    out = tmp_path / "jacobi.csv"
    cosim("run", SYSTEMS / "case1_ocean.toml", "--algorithm", "jacobi", "--stop", stop, "--output", out)
    m = read_csv(out)
    worst = 0.0
    for k in range(int(round(stop / step))):
        ex.step(step_count=1)
        for n, x in zip("xyz", obs.last_real_values(pi, [vr_p[n] for n in "xyz"])):
            worst = max(worst, abs(m[f"plant.{n}"][k + 1] - x))
        (fx,) = obs.last_real_values(oi, [vr_o["f_ext_x"]])
        worst = max(worst, abs(m["ocean.f_ext_x"][k + 1] - fx))
    print(f"libcosim from HauvOceanSystem.ssp vs the master (Jacobi), {stop} s: max difference {worst:.2e}")
    assert worst == 0.0


class Ocean:
    """One HauvOcean instance driven alone, its inputs (the vehicle's pose) set by hand."""

    def __init__(self, path, **params):
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier="HauvOcean", instanceName="ocean")
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        for n, x in params.items():
            if self.types[n] == "Integer":
                self.fmu.setInteger([self.vr[n]], [int(x)])
            else:
                self.fmu.setReal([self.vr[n]], [float(x)])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.t = 0.0

    def pose(self, x=0.0, y=0.0, z=-1.0, q=(1.0, 0.0, 0.0, 0.0)):
        self.fmu.setReal([self.vr[n] for n in POSE], [x, y, z, *q])

    def get(self, *names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def record(self, names, seconds, dt):
        out = []
        n = int(round(seconds / dt))
        for k in range(n):
            self.fmu.doStep(currentCommunicationPoint=k * dt, communicationStepSize=dt)
            out.append(self.get(*names))
        return np.array(out)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def welch(x, fs, nperseg):
    """One-sided Welch density with a Hann window and 50 % overlap (numpy only)."""
    w = np.hanning(nperseg)
    step = nperseg // 2
    segs = [x[i:i + nperseg] - np.mean(x[i:i + nperseg]) for i in range(0, len(x) - nperseg + 1, step)]
    p = np.mean([np.abs(np.fft.rfft(s * w)) ** 2 for s in segs], axis=0)
    p *= 2.0 / (fs * np.sum(w ** 2))
    p[0] /= 2.0
    return np.fft.rfftfreq(nperseg, 1.0 / fs), p


def jonswap_hz(f, hs, tp, gamma):
    """The target JONSWAP spectrum (DNV-RP-C205 3.5.5) in Hz, written out here from the standard."""
    w, wp = 2 * np.pi * f, 2 * np.pi / tp
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        pm = 5 / 16 * hs ** 2 * wp ** 4 * w ** -5 * np.exp(-1.25 * (w / wp) ** -4)
        sigma = np.where(w <= wp, 0.07, 0.09)
        s = (1 - 0.287 * np.log(gamma)) * pm * gamma ** np.exp(-((w - wp) ** 2) / (2 * sigma ** 2 * wp ** 2))
    return np.nan_to_num(s) * 2 * np.pi


@pytest.mark.parametrize("hs,tp,gamma", [(1.0, 6.0, 3.3), (1.25, 8.0, 2.0)])
def test_a_jonswap_sea_recorded_at_a_point_has_its_height_peak_and_spectrum(ocean_fmu, hs, tp, gamma):
    o = Ocean(ocean_fmu, wave_model=2, hs=hs, tp=tp, gamma=gamma, wave_seed=3)
    try:
        o.pose(x=4.0, y=-2.0, z=-1.0)
        zeta = o.record(["wave_elevation"], 1800.0, 0.1)[:, 0]
    finally:
        o.close()
    h = 4 * np.std(zeta)
    f, p = welch(zeta, 10.0, 1024)
    fp = f[np.argmax(p)]
    target = jonswap_hz(f, hs, tp, gamma)
    # The spectrum in bands of 0.1 f_p over [0.7, 2] f_p, each against the target's variance there.
    df = f[1] - f[0]
    bands = []
    for lo in np.arange(0.7, 2.0, 0.1) / tp:
        sel = (f >= lo) & (f < lo + 0.1 / tp)
        bands.append(np.sum(p[sel]) / np.sum(target[sel]))
    print(f"Hs {hs}, Tp {tp}, gamma {gamma}: 4 std = {h:.4f} m ({h / hs - 1:+.2%}), Welch peak {fp:.4f} Hz "
          f"(1/Tp = {1 / tp:.4f}, {fp * tp - 1:+.2%}); band ratios {np.round(bands, 3).tolist()}; "
          f"variance below 0.5 f_p {np.sum(p[f < 0.5 / tp]) * df:.2e} m2")
    assert abs(h / hs - 1) < 0.05
    assert abs(fp * tp - 1) < 0.10
    assert all(0.6 < r < 1.6 for r in bands), bands


def test_the_same_wave_seed_gives_the_same_sea_and_another_another(ocean_fmu):
    def record(seed):
        o = Ocean(ocean_fmu, wave_model=2, wave_seed=seed)
        try:
            o.pose(z=-0.5)
            return o.record(["wave_elevation", "f_ext_x", "f_ext_z", "tau_ext_y"], 20.0, 0.05)
        finally:
            o.close()
    a, b, c = record(5), record(5), record(6)
    assert np.array_equal(a, b)
    assert not np.allclose(a, c)
    assert np.std(a[:, 1]) > 1.0


def test_kaimal_gusts_have_the_standard_deviation_of_their_spectrum(ocean_fmu):
    speed, intensity, direction = 8.0, 0.12, 1.0
    o = Ocean(ocean_fmu, gust_model=2, wind_speed=speed, turbulence_intensity=intensity,
              wind_direction=direction, gust_seed=9)
    try:
        w = o.record(["wind_x", "wind_y", "wind_z"], 3600.0, 0.25)
    finally:
        o.close()
    along = np.array([math.cos(direction), math.sin(direction)])
    u, v = w[:, :2] @ along, w[:, :2] @ np.array([-along[1], along[0]])
    # The target, written out from IEC 61400-1's Kaimal spectrum over the band the FMU documents
    # (1/600 Hz to 2 Hz): sigma^2 [(1 + 6 f1 L/V)^(-2/3) - (1 + 6 f2 L/V)^(-2/3)].
    def band_sigma(sigma, length):
        a = lambda f: (1 + 6 * f * length / speed) ** (-2 / 3)  # noqa: E731
        return sigma * math.sqrt(a(1 / 600) - a(2.0))
    su = band_sigma(intensity * speed, 56.7)
    sv = band_sigma(0.8 * intensity * speed, 56.7 / 3)
    print(f"Kaimal, {speed} m/s, I = {intensity}: mean {np.mean(u):.4f} m/s, std along {np.std(u):.4f} "
          f"(band {su:.4f}), across {np.std(v):.4f} (band {sv:.4f})")
    assert abs(np.mean(u) - speed) < 0.05 * intensity * speed
    assert abs(np.mean(v)) < 0.05 * intensity * speed
    assert abs(np.std(u) / su - 1) < 0.07
    assert abs(np.std(v) / sv - 1) < 0.07
    assert not np.any(w[:, 2])


def test_the_power_law_current_at_several_depths(ocean_fmu):
    o = Ocean(ocean_fmu, current_profile=1, current_speed=1.0, current_direction=0.0, water_depth=30.0)
    try:
        for z in [0.0, -1.0, -5.0, -15.0, -29.0, -30.0, -40.0]:
            o.pose(z=z)
            (cx,) = o.get("current_x")
            want = ((30.0 + z) / 30.0) ** (1 / 7) if z > -30.0 else 0.0
            assert abs(cx - want) < 1e-12, (z, cx, want)
    finally:
        o.close()


def test_a_setter_updates_the_outputs_between_steps(ocean_fmu):
    """Direct feedthrough: the wave load follows the pose just set, without a step."""
    o = Ocean(ocean_fmu)
    try:
        o.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.5)
        o.pose(z=-1.0)
        wet = o.get("f_ext_x", "f_ext_z")
        o.pose(z=2.0)
        dry = o.get("f_ext_x", "f_ext_z")
        o.pose(z=-1.0)
        again = o.get("f_ext_x", "f_ext_z")
    finally:
        o.close()
    assert dry == [0.0, 0.0]
    assert wet == again and wet != [0.0, 0.0]


def test_invalid_parameters_and_inputs_are_refused_with_a_reason(ocean_fmu):
    from conftest import logged_instance, refused
    # An error ends the instance (FMI 2.0: only free/reset after fmi2Error), so one each.
    for name, text, value, setter in [
        ("wave_model", '"wave_model" = 3 is above its maximum 2', 3, "setInteger"),
        ("tp", '"tp" = 0 is below its minimum 0.5', 0.0, "setReal"),
        ("gamma", '"gamma" = 0.5 is below its minimum 1', 0.5, "setReal"),
        ("z", "non-finite values are refused", float("nan"), "setReal"),
    ]:
        fmu, vr, log = logged_instance(ocean_fmu, f"bad_{name}")
        refused(log, text, getattr(fmu, setter), [vr[name]], [value])
        fmu.freeInstance()
    # In range one by one, refused together at initialization: Kaimal gusts without a mean wind.
    fmu, vr, log = logged_instance(ocean_fmu, "kaimal_without_wind")
    fmu.setInteger([vr["gust_model"]], [2])
    fmu.setReal([vr["wind_speed"]], [0.0])
    fmu.enterInitializationMode()
    refused(log, "wind_speed = 0 must be positive for Kaimal gusts", fmu.exitInitializationMode)
    # fmi2GetReal stays allowed in the error state, for diagnosis: the outputs are still their start
    # values, not those of an ocean the parameters did not make (the placeholder's mean wind would
    # give wind_x = 4).
    assert fmu.getReal([vr["wind_x"], vr["wind_y"], vr["f_ext_x"]]) == [0.0, 0.0, 0.0]
    fmu.freeInstance()


def test_a_saved_state_of_an_irregular_sea_continues_bit_for_bit(ocean_fmu):
    """fmi2GetFMUstate / SetFMUstate and the serialized state, restored in a fresh instance: the same
    sea (the realisation travels with the state) and the same outputs."""
    names = ["wave_elevation", "f_ext_x", "f_ext_z", "tau_ext_y", "wind_x", "current_y"]
    a = Ocean(ocean_fmu, wave_model=2, gust_model=2, wave_seed=11, gust_seed=4, hs=1.5)
    b = Ocean(ocean_fmu)  # defaults: another sea, until the state arrives
    try:
        a.pose(x=1.0, y=2.0, z=-0.8, q=(0.99, 0.05, -0.1, 0.02))
        a.record(names, 3.0, 0.01)
        state = a.fmu.getFMUstate()
        blob = a.fmu.serializeFMUstate(state)

        def ten_steps(o):
            out = [o.get(*names)]
            for k in range(300, 310):
                o.fmu.doStep(currentCommunicationPoint=k * 0.01, communicationStepSize=0.01)
                out.append(o.get(*names))
            return out

        ahead = ten_steps(a)
        a.fmu.setFMUstate(state)
        assert ten_steps(a) == ahead
        a.fmu.freeFMUstate(state)
        restored = b.fmu.deSerializeFMUstate(blob)
        b.fmu.setFMUstate(restored)
        b.fmu.freeFMUstate(restored)
        assert ten_steps(b) == ahead
    finally:
        a.close()
        b.close()
