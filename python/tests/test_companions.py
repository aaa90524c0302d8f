"""The companion FMUs of the plant (issue 22): InductionMotorDrive, FrequencyConverter and
Foundation, FMI 2.0 and FMI 3.0 archives built from the table's one library. fmpy validates
each, runs Co-Simulation and Model Exchange (its own CVODE integrating our derivatives: another
method than our Rodas5P), and every archive carries the very binaries of the table's archive
under its own model identifier."""

import pathlib
import zipfile

import fmpy
import fmpy.validation
import numpy as np
import pytest

NAMES = ["InductionMotorDrive", "FrequencyConverter", "Foundation", "AmplitudeController"]
# Held inputs that excite each model (start values otherwise).
INPUTS = {
    "InductionMotorDrive": {"shaft_speed": 280.0, "omega0": 300.0, "u_supply": 0.95},
    "FrequencyConverter": {"speed_setpoint": 250.0, "speed": 240.0},
    "Foundation": {"F_x": 300.0, "F_y": -800.0, "M": 40.0},
    "AmplitudeController": {"acceleration": 15.0},
}
OUTPUTS = {
    "InductionMotorDrive": ["M", "P_shaft"],
    "FrequencyConverter": ["omega0", "u_supply", "omega_command"],
    "Foundation": ["x", "y", "phi", "y_dot", "E", "P_soil"],
    "AmplitudeController": ["amplitude", "speed_setpoint"],
}


def archive(fmu_path, name, fmi3=False):
    path = pathlib.Path(fmu_path).with_name(name + ("-fmi3" if fmi3 else "") + ".fmu")
    if not path.exists():
        pytest.fail(f"{path} is missing: build_fmu writes it beside {fmu_path}")
    return str(path)


@pytest.mark.parametrize("fmi3", [False, True])
@pytest.mark.parametrize("name", NAMES)
def test_fmpy_validates_each_companion(fmu_path, name, fmi3):
    path = archive(fmu_path, name, fmi3)
    assert fmpy.validation.validate_fmu(path) == []
    md = fmpy.read_model_description(path)
    assert md.coSimulation.modelIdentifier == name and md.modelExchange.modelIdentifier == name
    assert md.fmiVersion == ("3.0" if fmi3 else "2.0")


@pytest.mark.parametrize("fmi3", [False, True])
@pytest.mark.parametrize("name", NAMES)
def test_co_simulation_agrees_with_model_exchange_under_cvode(fmu_path, name, fmi3):
    path = archive(fmu_path, name, fmi3)
    common = dict(stop_time=1.0, output_interval=0.01, start_values=INPUTS[name], output=OUTPUTS[name])
    cs = fmpy.simulate_fmu(path, fmi_type="CoSimulation", **common)
    me = fmpy.simulate_fmu(path, fmi_type="ModelExchange", relative_tolerance=1e-9, **common)
    for out in OUTPUTS[name]:
        scale = max(np.max(np.abs(cs[out])), 1e-12)
        # The converter's ramp corners and anti-windup switch cost CVODE some accuracy at them.
        bound = 1e-4 if name == "FrequencyConverter" else 1e-6
        assert np.max(np.abs(cs[out] - np.interp(cs["time"], me["time"], me[out]))) <= bound * scale, out


@pytest.mark.parametrize("name", NAMES)
def test_fmi2_and_fmi3_archives_give_the_same_bits(fmu_path, name):
    common = dict(stop_time=0.5, output_interval=0.01, start_values=INPUTS[name], output=OUTPUTS[name])
    two = fmpy.simulate_fmu(archive(fmu_path, name), fmi_type="CoSimulation", **common)
    three = fmpy.simulate_fmu(archive(fmu_path, name, True), fmi_type="CoSimulation", **common)
    for out in OUTPUTS[name]:
        assert np.array_equal(two[out], three[out]), out


def binaries(path):
    with zipfile.ZipFile(path) as z:
        return {n: z.read(n) for n in z.namelist() if n.startswith("binaries/") and not n.endswith("/")}


@pytest.mark.parametrize("fmi3", [False, True])
@pytest.mark.parametrize("name", NAMES)
def test_each_archive_carries_the_tables_binaries_under_its_own_name(fmu_path, fmu3_path, name, fmi3):
    """The same library answers every model identifier: the binary checks of test_binaries.py
    (exports, dependencies, no C math) hold for these files as they are the same bytes."""
    table = binaries(fmu3_path if fmi3 else fmu_path)
    own = binaries(archive(fmu_path, name, fmi3))
    renamed = {n.replace("VibrationTable.", name + "."): b for n, b in table.items()}
    assert sorted(own) == sorted(renamed)
    for n, b in own.items():
        assert b == renamed[n], n


def test_every_model_has_its_own_guid(fmu_path):
    guids = {fmpy.read_model_description(archive(fmu_path, n)).guid for n in NAMES}
    guids.add(fmpy.read_model_description(fmu_path).guid)
    assert len(guids) == len(NAMES) + 1
