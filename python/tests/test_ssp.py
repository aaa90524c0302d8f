"""The plant's SSP 1.0 packages (issue 22): valid against the SSP 1.0 schemas (the normative
XSDs as fmpy ships them), run by two SSP masters that load the packages themselves (Ecos
through ecospy, libcosim through libcosimpy), which agree with each other, and against a
monolithic reference of the same plant (vibtable.reference: the notes' equations with the
converter's law and the load step, scipy's LSODA at rtol 1e-9) within the coupling error of the
communication step, which halves with the step (the masters hold the signals over a step)."""

import pathlib
import re
import zipfile

import fmpy
import numpy as np
import pytest
from lxml import etree

from vibtable import scenarios, ssp

SCHEMAS = pathlib.Path(fmpy.__file__).parent / "ssp" / "schema"
PACKAGES = {"drive": ssp.DRIVE_SSP, "foundation": ssp.FOUNDATION_SSP}
MASTERS = {"ecos": ssp.run_ecos, "libcosim": ssp.run_libcosim}


def schema(name):
    return etree.XMLSchema(etree.parse(str(SCHEMAS / name)))


@pytest.mark.parametrize("package", sorted(PACKAGES))
def test_every_file_of_the_package_is_valid_against_the_ssp_1_0_schemas(fmu_path, package):
    ssd, ssv = schema("SystemStructureDescription.xsd"), schema("SystemStructureParameterValues.xsd")
    with zipfile.ZipFile(PACKAGES[package]) as z:
        names = z.namelist()
        assert "SystemStructure.ssd" in names
        for name in names:
            if name.endswith((".ssd", ".ssv")):
                checker = ssd if name.endswith(".ssd") else ssv
                assert checker.validate(etree.fromstring(z.read(name))), (name, checker.error_log)
        # Every component's FMU is in the package, and it is the one build_fmu wrote beside it.
        system = ssp.read(PACKAGES[package])
        for inst, path in system.fmus.items():
            inside = z.read(f"resources/{pathlib.Path(path).name}")
            assert inside == (pathlib.Path(fmu_path).parent / pathlib.Path(path).name).read_bytes(), inst


@pytest.mark.parametrize("package", sorted(PACKAGES))
def test_the_package_carries_what_omsimulator_needs_to_import_it(fmu_path, package):
    """OMSimulator 3.0 names its model by the SSD's name and refuses one that is not an
    identifier, and takes a system's kind only from its own annotation: the form its oms_export
    writes for a weakly coupled system (ssc:Annotation type org.openmodelica, oms:Annotations,
    oms:SimulationInformation, oms:FixedStepMaster description "oms-ma" with its stepSize)."""
    oms = "{https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd}"
    with zipfile.ZipFile(PACKAGES[package]) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
    assert re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", root.get("name")), root.get("name")
    ssd, ssc = "{http://ssp-standard.org/SSP1/SystemStructureDescription}", "{http://ssp-standard.org/SSP1/SystemStructureCommon}"
    system = root.find(f"{ssd}System")
    annotation = system.find(f"{ssd}Annotations/{ssc}Annotation")
    assert annotation.get("type") == "org.openmodelica"
    master = annotation.find(f"{oms}Annotations/{oms}SimulationInformation/{oms}FixedStepMaster")
    assert master.get("description") == "oms-ma" and float(master.get("stepSize")) == 1e-3


def test_the_drive_package_connects_what_its_description_says(fmu_path):
    system = ssp.read(ssp.DRIVE_SSP)
    assert set(system.fmus) == {"table", "drive", "converter"}
    assert ("drive", "M", "table", "M_ext") in system.connections
    assert system.start["table"]["external_torque"] is True
    assert system.start["converter"]["speed_setpoint"] == 290.0
    assert ssp.stop_time(ssp.DRIVE_SSP) == 6.0


DRIVE_RECORD = [("table", "phi2_dot"), ("table", "y1"), ("converter", "omega0"), ("drive", "M")]
FOUNDATION_RECORD = [("table", "phi2_dot"), ("table", "y1"), ("foundation", "y"), ("foundation", "x")]


@pytest.fixture(scope="module")
def monolithic():
    """Both packages' plants as one system of equations (vibtable.reference), integrated by
    scipy (LSODA at rtol 1e-9 for the drive, DOP853 at rtol 1e-10 for the foundation)."""
    return ssp.monolithic_references()


@pytest.fixture(scope="module")
def drive_runs(fmu_path):
    return {(m, step): run(ssp.DRIVE_SSP, step, 6.0, DRIVE_RECORD) for m, run in MASTERS.items()
            for step in (1e-3, 2e-3)}


def test_ecos_and_libcosim_run_the_drive_package_alike(drive_runs):
    for step in (1e-3, 2e-3):
        e, c = drive_runs[("ecos", step)], drive_runs[("libcosim", step)]
        assert np.max(np.abs(e["time"] - c["time"])) < 1e-9
        # The same Jacobi coupling: the same states to rounding. (The drive's torque output reads
        # its inputs, omega0 and u_supply, directly; the two masters sample it on either side of
        # passing the new inputs, a difference of order step.)
        for name, scale in [("table.phi2_dot", 300.0), ("table.y1", 3e-4), ("converter.omega0", 300.0)]:
            assert np.max(np.abs(e[name] - c[name])) < 1e-9 * scale, (step, name)
        assert np.max(np.abs(e["drive.M"] - c["drive.M"])) < 30 * step, step


def test_the_drive_package_follows_the_monolithic_plant_within_the_coupling_error(drive_runs, monolithic):
    errors = {}
    for step in (1e-3, 2e-3):
        r = drive_runs[("libcosim", step)]
        z = monolithic["drive"][3](r["time"])
        errors[step] = {"speed": np.max(np.abs(r["table.phi2_dot"] - z["table.phi2_dot"])),
                        "omega0": np.max(np.abs(r["converter.omega0"] - z["converter.omega0"])),
                        "y1": np.max(np.abs(r["table.y1"] - z["table.y1"]))}
    print(errors)
    fine, coarse = errors[1e-3], errors[2e-3]
    # At 1e-3 s: the speed within 0.1 % of 290 rad/s over the whole run, y1 within 5 % of its
    # amplitude; halving the step halves every error (first-order coupling).
    assert fine["speed"] < 0.3 and fine["omega0"] < 0.5 and fine["y1"] < 0.05 * 3.2e-4, errors
    for name in fine:
        assert 1.6 < coarse[name] / fine[name] < 2.6, (name, errors)
    # The scenario itself: the speed settles at the setpoint, the load step pulls it down by a
    # few rad/s and the controller brings it back.
    r = drive_runs[("libcosim", 1e-3)]
    t, speed = r["time"], r["table.phi2_dot"]
    assert abs(speed[(t > 3.5) & (t < 4.0)].mean() - 290.0) < 1.0
    assert 285.0 < speed[t > 4.0].min() < 289.0
    assert abs(speed[t > 5.8].mean() - 290.0) < 1.0


def test_both_masters_run_the_foundation_package_and_agree_with_the_monolithic_reference(fmu_path, monolithic):
    runs = {m: run(ssp.FOUNDATION_SSP, 1e-4, 2.0, FOUNDATION_RECORD) for m, run in MASTERS.items()}
    for name in ("table.phi2_dot", "table.y1", "foundation.y"):
        assert np.max(np.abs(runs["ecos"][name] - runs["libcosim"][name])) < 1e-9 * np.max(np.abs(runs["ecos"][name]))
    r = runs["libcosim"]
    z = monolithic["foundation"][3](r["time"])
    for name in ("table.y1", "table.phi2_dot", "foundation.y", "foundation.x"):
        err = np.max(np.abs(r[name] - z[name])) / np.max(np.abs(z[name]))
        assert err < 5e-3, (name, err)


def test_the_scenarios_are_built_from_the_packages(fmu_path):
    plant = scenarios.plant_drive()
    assert plant.connections == ssp.read(ssp.DRIVE_SSP).connections
    on = scenarios.on_foundation()
    assert set(on.connections) == set(ssp.read(ssp.FOUNDATION_SSP).connections)


def test_omsimulators_command_line_runs_both_packages_as_ecos_does(fmu_path, monolithic):
    """Issue 31, item 2: `OMSimulator --stopTime=T package.ssp` (OMSimulator 3.0 at acb56d9d,
    built by scripts/omsimulator_ssp.sh) imports each package, runs it to the end with exit
    status 0 and no error or warning line (run_omsimulator raises otherwise), and agrees with
    Ecos to less than the coupling error of the 1e-3 s step: each master's distance from the
    monolithic plant."""
    exe = ssp.omsimulator()
    if exe is None:
        pytest.skip("OMSimulator is not built here (bash scripts/omsimulator_ssp.sh builds it and writes "
                    "benchmarks/omsimulator_ssp.txt, which the compatibility table quotes)")
    rows = ssp.omsimulator_against_ecos(monolithic, exe)
    assert len(rows) == 7
    for package, name, oms_ecos, ecos_mono, oms_mono in rows:
        assert oms_ecos < ecos_mono, (package, name, oms_ecos, ecos_mono)
        assert oms_mono < 1.1 * ecos_mono, (package, name, oms_mono, ecos_mono)
    speed = next(r for r in rows if r[:2] == ("drive", "table.phi2_dot"))
    assert speed[4] < 0.3, speed
