"""The FMI 3.0 archive (out/VibrationTable-fmi3.fmu) as fmpy sees it: it validates, its
Co-Simulation gives the FMI 2.0 archive's result to round-off (both run the same instance core
and stepper), its Model Exchange with fmpy's CVode agrees with the FMI 2.0 archive's within the
tolerance, and a coupling scenario runs with the table on FMI 3.0 in the fmpy master."""

import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

import vibtable as vt
from vibtable import scenarios

OUTPUTS = ["x1", "y1", "phi1", "phi2", "phi3", "phi2_dot", "M", "y1_ddot", "F_found_y", "P_motor"]


def test_fmpy_validates_the_fmi3_archive(fmu3_path):
    assert validate_fmu(fmu3_path) == []
    md = read_model_description(fmu3_path)
    assert md.fmiVersion == "3.0"
    assert md.coSimulation is not None and md.modelExchange is not None
    assert md.scheduledExecution is None
    # The same instantiation token as the FMI 2.0 archive's GUID: one interface, one core.
    assert md.instantiationToken == read_model_description(fmu3_path.replace("-fmi3", "")).guid
    with zipfile.ZipFile(fmu3_path) as z:
        names = z.namelist()
    # FMI 3.0.2 section 2.5.1.4: binaries/<arch>-<sys>/; linux is always built, the others
    # when their cross toolchains are installed (test_binaries.py checks all four).
    assert "binaries/x86_64-linux/VibrationTable.so" in names
    assert not any(n.startswith(("binaries/linux64", "binaries/win64", "binaries/darwin64")) for n in names)
    assert "documentation/index.html" in names
    assert any(n.startswith("extra/org.fmi-standard.fmi-ls-ref/") for n in names)


def _max_relative_difference(a, b, names):
    return max(np.max(np.abs(a[n] - b[n])) / max(np.max(np.abs(b[n])), 1e-300) for n in names)


def test_co_simulation_gives_the_fmi2_archives_result_to_round_off(fmu_path, fmu3_path):
    kwargs = dict(stop_time=2.0, output_interval=1e-3, output=OUTPUTS)
    r3 = simulate_fmu(fmu3_path, **kwargs)
    r2 = simulate_fmu(fmu_path, **kwargs)
    assert len(r3) == len(r2) == 2001
    assert np.array_equal(r3["time"], r2["time"])
    diff = _max_relative_difference(r3, r2, OUTPUTS)
    print(f"\nFMI 3.0 vs FMI 2.0 Co-Simulation, 2 s start-up, {len(OUTPUTS)} outputs: largest relative "
          f"difference {diff:.1e}")
    # The same stepper on the same instance core: equal to round-off (in practice bit for bit).
    assert diff <= 1e-13


def test_model_exchange_with_cvode_agrees_with_the_fmi2_archive(fmu_path, fmu3_path):
    names = ["y1", "phi2_dot", "phi3"]
    kwargs = dict(fmi_type="ModelExchange", stop_time=0.5, output_interval=1e-3, output=names,
                  relative_tolerance=1e-8)
    me3 = simulate_fmu(fmu3_path, **kwargs)
    me2 = simulate_fmu(fmu_path, **kwargs)
    # The built-in stepper at tolerance 1e-9 as the reference.
    cs = simulate_fmu(fmu_path, stop_time=0.5, output_interval=1e-3, output=names,
                      start_values={"tolerance": 1e-9})
    same_interface = _max_relative_difference(me3, me2, names)
    err3 = _max_relative_difference(me3, cs, names)
    err2 = _max_relative_difference(me2, cs, names)
    print(f"\nModel Exchange with fmpy's CVode (rtol 1e-8), 0.5 s: FMI 3.0 vs FMI 2.0 {same_interface:.1e}; "
          f"against the built-in stepper at 1e-9: FMI 3.0 {err3:.1e}, FMI 2.0 {err2:.1e}")
    # Both interfaces hand CVode the same right-hand side: the same result.
    assert same_interface <= 1e-12
    # CVode at rtol 1e-8 (absolute tolerance from the nominals) over the whole run, relative to
    # each signal's largest value: measured 1.1e-5 on both interfaces (phi3, the pendulum, leads;
    # test_fmu.py bounds the end values by 1e-5 and checks that the error falls with rtol).
    assert err3 < 3e-5


@pytest.mark.parametrize("scenario", ["external_drive", "frequency_control", "plant_drive", "start_stop", "on_foundation"])
def test_coupling_with_the_table_on_fmi3_matches_fmi2(fmu3_path, fmu_path, scenario):
    # Every scenario of vibtable.scenarios, each for long enough to pass its events (the supply
    # switched off at 0.5 s, the controller's first corrections, the foundation's response).
    build = getattr(scenarios, scenario)
    if scenario == "start_stop":
        build = lambda table: scenarios.start_stop(table=table, off_time=0.5)  # noqa: E731
    stop = 2.0 if scenario == "external_drive" else 1.0
    r3 = vt.run_fmpy(build(table=fmu3_path), 1e-3, stop)
    r2 = vt.run_fmpy(build(table=fmu_path), 1e-3, stop)
    diff = _max_relative_difference(r3, r2, [k for k in r2 if k != "time"])
    print(f"\n{scenario} on fmpy's master, table on FMI 3.0 vs FMI 2.0: largest relative difference {diff:.1e}")
    assert diff <= 1e-13
    if scenario == "external_drive":
        # The figure for the external motor FMU (as test_coupling.py): the shaft speed of
        # the coupled run within 0.2 % of the built-in motor's.
        ref = vt.analysis.run_figures(vt.run_fmpy(scenarios.builtin_motor(table=fmu3_path), 1e-4, 2.0))
        got = vt.analysis.run_figures(r3)
        assert abs(got["shaft_speed"] / ref["shaft_speed"] - 1) < 2e-3


def test_a_sweep_on_the_fmi3_archive_equals_the_fmi2_archives(fmu3_path, fmu_path):
    # vibtable.sweep's runs (here in the bare loop that is its peer) load either archive.
    parameters = {"m_load": [0.0, 150.0], "solver_method": [0, 2], "exact_kinematics": [False]}
    outputs = ["shaft_speed", "y1_amplitude", "overload"]
    r3, _ = vt.run_locally(fmu3_path, parameters, outputs, stop_time=1.0)
    r2, _ = vt.run_locally(fmu_path, parameters, outputs, stop_time=1.0)
    assert len(r3) == 4
    assert r3.equals(r2), (r3, r2)


def test_libcosim_is_refused_an_fmi3_archive_with_a_reason_not_a_crash(fmu3_path):
    # libcosim (libcosimpy 0.0.6) loads FMI 1.0 and 2.0 only; given the FMI 3.0 archive it
    # reports "Unsupported FMI version" and libcosimpy would crash on the missing slave.
    with pytest.raises(ValueError, match="libcosim loads FMI 1.0 and 2.0"):
        vt.run_cosim(scenarios.builtin_motor(table=fmu3_path), 1e-3, 0.01)
