"""Coupling scenarios against the packaged FMU, each with two masters (fmpy's FMU2Slave loop and
libcosim): the native motor-drive FMU, the converter's speed control with a load put on during the
run, and start / run / stop with the supply switch. They run the example scripts' code."""

import pathlib
import runpy
from types import SimpleNamespace

import numpy as np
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
def test_the_converter_holds_the_speed_for_the_acceleration_target_through_a_load(tmp_path, fmu_path, master):
    f = frequency_control.main(outdir=tmp_path, master=master)
    setpoint, target = frequency_control.SETPOINT, frequency_control.TARGET
    # The PI speed controller holds the setpoint before and after the load (0.2 %).
    assert abs(f["speed_before"] / setpoint - 1) < 2e-3 and abs(f["speed_after"] / setpoint - 1) < 2e-3, f
    # At that speed the paper's machine gives the target acceleration (Omega^2 scaling, 2 %).
    assert abs(f["before"] / target - 1) < 0.02, f
    # 150 kg more on a 466.8 kg vibrating mass: above resonance the amplitude falls about as the
    # mass ratio (model-notes 3: y1 ~ m3 eps / m), here to 0.75-0.80 of it.
    assert 0.70 < f["after"] / f["before"] < 0.85, f
    # The converter is V/f: u_supply = omega0 / 314 below the rated frequency; the motor slips, so
    # the synchronous speed lies above the shaft speed.
    for omega, u, speed in [(f["omega_before"], f["u_before"], f["speed_before"]),
                            (f["omega_after"], f["u_after"], f["speed_after"])]:
        assert abs(u - min(1.0, omega / 314.0)) < 1e-3 and omega > speed, f


@pytest.mark.parametrize("master", MASTERS)
def test_the_amplitude_loop_reaches_and_holds_the_acceleration_target(tmp_path, fmu_path, master):
    f = frequency_control.amplitude(outdir=tmp_path, master=master)
    target = frequency_control.TARGET
    assert abs(f["before"] / target - 1) < 0.02, f
    assert abs(f["after"] / target - 1) < 0.02, f
    # A heavier table needs a faster shaft for the same acceleration (above resonance: ~ Omega^2).
    assert f["speed_after"] > f["speed_before"] + 10, f
    # The converter is V/f: rated flux below the rated frequency, rated voltage above it.
    for omega, u in [(f["omega_before"], f["u_before"]), (f["omega_after"], f["u_after"])]:
        assert abs(u - min(1.0, omega / 314.0)) < 1e-3, f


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


def test_a_foreign_pythonfmu_partner_still_couples(tmp_path, fmu_path):
    """A coupling partner nobody here compiled: python/fmus/InductionMotor.py, the motor's
    equations written in Python and built with pythonfmu (its flux integrated exactly for the
    held speed), in place of the native InductionMotorDrive; both masters couple it, and the
    start-up agrees with the native drive's to the accuracy of their integrators."""
    import vibtable as vt
    from vibtable import scenarios
    from vibtable.cosim import System, build_companion

    native = scenarios.external_drive()
    foreign = System(fmus={"table": native.fmus["table"], "motor": build_companion("InductionMotor")},
                     start={"table": {"external_torque": True}},
                     connections=[("table", "phi2_dot", "motor", "w"), ("motor", "M", "table", "M_ext")],
                     record=[("table", "phi2_dot"), ("table", "y1"), ("motor", "M")])
    ours = vt.run_fmpy(native, 1e-3, 1.0)
    for run in (vt.run_fmpy, vt.run_cosim):
        theirs = run(foreign, 1e-3, 1.0)
        k = len(theirs["time"])
        ref = {name: ours[name][-k:] for name in ("table.phi2_dot", "table.y1")}
        assert np.max(np.abs(theirs["table.phi2_dot"] - ref["table.phi2_dot"])) < 1e-4 * 300.0
        assert np.max(np.abs(theirs["table.y1"] - ref["table.y1"])) < 1e-3 * 3.2e-4
