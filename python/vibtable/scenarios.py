"""The coupling scenarios that the example scripts and the tests run, as `System`s. The plant's
structure (which FMUs, how they connect, their values) comes from the SSP packages build_fmu
writes (`vibtable.ssp`), not from a second description here; a scenario only records what it
needs, changes a value or schedules an event."""

from dataclasses import replace

from .cosim import System
from .paths import TABLE_FMU
from . import ssp

TABLE_RECORD = ["phi2_dot", "y1", "y1_ddot", "M", "omega0", "u_supply"]


def builtin_motor(table=TABLE_FMU):
    """The table alone with its built-in motor (the reference for the external drive)."""
    return System(fmus={"table": table}, record=[("table", v) for v in TABLE_RECORD])


def plant_drive(table=TABLE_FMU):
    """The drive package (out/VibrationTablePlant-drive.ssp) as it is: the table driven by the
    InductionMotorDrive FMU on the FrequencyConverter FMU's supply, speed setpoint 290 rad/s,
    a 1.5 N m load torque on the shaft from 4 s."""
    system = ssp.read(ssp.DRIVE_SSP)
    return replace(system, fmus=dict(system.fmus, table=table))


def _with(system, start=None, drop=(), record=None, events=()):
    """`system` without the components `drop`, with start values `start` added."""
    fmus = {k: v for k, v in system.fmus.items() if k not in drop}
    connections = [c for c in system.connections if c[0] in fmus and c[2] in fmus]
    merged = {k: dict(v) for k, v in system.start.items() if k in fmus}
    for inst, values in (start or {}).items():
        merged.setdefault(inst, {}).update(values)
    return System(fmus=fmus, start=merged, connections=connections, events=list(events),
                  record=system.record if record is None else record)


def external_drive(table=TABLE_FMU):
    """The table in external_torque mode driven by the InductionMotorDrive FMU on the rated supply
    (its inputs' start values: omega0 = 314 rad/s, u_supply = 1), no load: the drive package
    without its converter and load step."""
    return _with(plant_drive(table), drop=("converter",), start={"drive": {"M_load": 0.0}},
                 record=[("table", v) for v in TABLE_RECORD] + [("drive", "M")])


def frequency_control(table=TABLE_FMU, setpoint=None, load_time=4.0, load=150.0):
    """The drive package's plant under speed control: the converter's PI holds the shaft speed at
    `setpoint` (None: the package's, 290 rad/s) with the V/f voltage, no load torque on the
    shaft; a load of `load` kg is put on the table at `load_time` (m_load is tunable)."""
    record = [("table", v) for v in ("phi2_dot", "y1", "y1_ddot")] + [
        ("converter", "omega0"), ("converter", "u_supply"), ("drive", "M")]
    start = {"drive": {"M_load": 0.0}}
    if setpoint is not None:
        start["converter"] = {"speed_setpoint": setpoint}
    return _with(plant_drive(table), start=start, events=[(load_time, "table", "m_load", load)], record=record)


def amplitude_control(table=TABLE_FMU, target=24.5, load_time=4.0, load=150.0):
    """The drive package's plant under amplitude control: the AmplitudeController FMU (an outer
    loop on the table's vertical acceleration) sets the speed the converter's PI holds, so that
    the acceleration amplitude reaches `target`; no load torque on the shaft; a load of `load` kg
    is put on the table at `load_time`."""
    system = frequency_control(table=table, load_time=load_time, load=load)
    fmus = dict(system.fmus, controller=ssp.DRIVE_SSP.parent / "AmplitudeController.fmu")
    start = dict(system.start, controller={"target": target})
    connections = system.connections + [("table", "y1_ddot", "controller", "acceleration"),
                                        ("controller", "speed_setpoint", "converter", "speed_setpoint")]
    record = system.record + [("controller", "amplitude"), ("controller", "speed_setpoint")]
    return System(fmus=fmus, start=start, connections=connections, events=system.events, record=record)


def start_stop(table=TABLE_FMU, off_time=3.0):
    """Supply on at 0, off at `off_time`: run-up, operation, run-down through resonance."""
    return System(
        fmus={"table": table},
        events=[(off_time, "table", "u_supply", 0.0)],
        record=[("table", v) for v in TABLE_RECORD + ["F_found_y", "u_supply"]],
    )


FOUNDATION_RECORD = ["x", "y", "phi", "x_dot", "y_dot", "phi_dot", "E", "P_soil"]


def on_foundation(table=TABLE_FMU, k_soil=1.0e6, off_time=None, extra_record=()):
    """The foundation package (out/VibrationTablePlant-foundation.ssp): the table on the
    Foundation FMU (a block on soil springs and dampers), coupled both ways, with soil
    stiffness `k_soil`; the supply cut at `off_time` for a run-down (None: it stays on)."""
    system = ssp.read(ssp.FOUNDATION_SSP)
    record = [("table", v) for v in ["x1", "y1", "phi1", "phi2_dot", "x1_dot", "y1_dot", "phi1_dot", "M",
                                     "F_found_x", "F_found_y", "M_found", "P_motor", "P_dissipated", "E_mech",
                                     *extra_record]]
    system = replace(system, fmus=dict(system.fmus, table=table))
    return _with(system, start={"foundation": {"k_soil": k_soil}},
                 events=[] if off_time is None else [(off_time, "table", "u_supply", 0.0)],
                 record=record + [("foundation", v) for v in FOUNDATION_RECORD])
