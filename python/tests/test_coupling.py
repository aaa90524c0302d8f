"""Coupling scenarios against the packaged FMU, each with two masters (fmpy's FMU2Slave loop and
libcosim): an external motor-drive FMU, a PI frequency controller with a load put on during the
run, and start / run / stop with the supply switch. They run the example scripts' code."""

import pathlib
import runpy
from types import SimpleNamespace

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"
# The example scripts' functions, loaded from their files (they import the vibtable package).
coupled_drive, frequency_control, start_stop = (
    SimpleNamespace(**runpy.run_path(str(EXAMPLES / f"{name}.py")))
    for name in ("coupled_drive", "frequency_control", "start_stop"))

MASTERS = ["fmpy", "libcosim"]


@pytest.fixture(scope="module")
def drive(tmp_path_factory, fmu_path):
    return coupled_drive.main(outdir=tmp_path_factory.mktemp("drive"), steps=[1e-4, 1e-2])


@pytest.mark.parametrize("master", MASTERS)
def test_external_motor_fmu_reproduces_the_built_in_motor(drive, master):
    rows = {step: row for row in drive["rows"] if row[0] == master for step in [row[1]]}
    _, _, _, _, speed_err, amp_err = rows[1e-4]
    # Issue figures at a 1e-4 s communication step: speed within 0.2 %, amplitude within 1 %.
    # (Measured: 2e-5 % and 1e-5 %: the motor FMU integrates its flux exactly for held speed.)
    assert abs(speed_err) < 0.2 and abs(amp_err) < 1.0, rows[1e-4]
    # The coupling error grows with the communication step (first order: holding w and M).
    assert abs(rows[1e-2][4]) > 10 * abs(speed_err)
    assert abs(rows[1e-2][4]) < 0.2, rows[1e-2]


@pytest.mark.parametrize("master", MASTERS)
def test_frequency_controller_reaches_and_holds_the_acceleration_target(tmp_path, fmu_path, master):
    f = frequency_control.main(outdir=tmp_path, master=master)
    target = frequency_control.TARGET
    assert abs(f["before"] / target - 1) < 0.02, f
    assert abs(f["after"] / target - 1) < 0.02, f
    # A heavier table needs a faster shaft for the same acceleration (above resonance: ~ Omega^2).
    assert f["omega_after"] > f["omega_before"] + 10, f
    # The controller is a V/f converter: rated flux below the rated frequency, 1 above it.
    for omega, u in [(f["omega_before"], f["u_before"]), (f["omega_after"], f["u_after"])]:
        assert abs(u - min(1.0, omega / 314.0)) < 0.01, f


@pytest.mark.parametrize("master", MASTERS)
def test_start_run_stop_has_no_prolonged_transient(tmp_path, fmu_path, master):
    f = start_stop.main(outdir=tmp_path, master=master)
    assert abs(f["steady_amplitude"] / 0.3225e-3 - 1) < 0.01, f
    # Cutting the supply removes the torque at once.
    assert f["torque_after_off"] < 1e-9, f
    # The isolators are over-damped: no resonance peak on run-down; the largest amplitude after
    # switch-off is the operating one, and passing the resonance the table moves far less.
    assert f["peak_rundown"] <= 1.001 * f["steady_amplitude"], f
    assert f["resonance_amplitude"] < 0.5 * f["steady_amplitude"], f
    assert f["settled_time"] - start_stop.OFF < 15.0, f
