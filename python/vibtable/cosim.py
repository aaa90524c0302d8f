"""Co-simulation of the vibration-table FMU with other FMUs, through two masters:

- `run_fmpy`: a fixed-step master loop on fmpy's `FMU2Slave` or `FMU3Slave` (by each FMU's
  fmiVersion; Jacobi coupling: every slave reads the outputs of the previous communication point);
- `run_cosim`: the Open Simulation Platform's libcosim (through libcosimpy), with its fixed-step
  algorithm, connections, and an override manipulator for the scheduled changes.

A `System` names the FMUs, their start values, the connections, scheduled changes of variables
("events": a supply switched off, a load put on the table) and the variables to record; the
scenarios (`vibtable.scenarios`) are built from it.
"""

import pathlib
import shutil
import subprocess
import sys
from dataclasses import dataclass, field

import numpy as np

from .paths import COMPANIONS, OUT, TABLE_FMU


@dataclass
class System:
    fmus: dict  # instance name -> FMU path
    start: dict = field(default_factory=dict)  # instance -> {variable: value}
    connections: list = field(default_factory=list)  # (src instance, src var, dst instance, dst var)
    events: list = field(default_factory=list)  # (time, instance, variable, value)
    record: list = field(default_factory=list)  # (instance, variable)


def build_companion(name, outdir=OUT / "companions"):
    """Build python/fmus/<name>.py into an FMU with pythonfmu (again only if the source is newer)."""
    outdir.mkdir(parents=True, exist_ok=True)
    src = COMPANIONS / f"{name}.py"
    fmu = outdir / f"{name}.fmu"
    if not fmu.exists() or fmu.stat().st_mtime < src.stat().st_mtime:
        exe = pathlib.Path(sys.executable).with_name("pythonfmu")
        subprocess.run([str(exe), "build", "-f", str(src), "-d", str(outdir)], check=True,
                       stdout=subprocess.DEVNULL)
    return fmu


def _variables(path):
    from fmpy import read_model_description
    md = read_model_description(str(path))
    return md, {v.name: v for v in md.modelVariables}


def _events_at(events, t, step):
    return [e for e in events if abs(e[0] - t) < 0.5 * step]


class FmpySlave:
    """One Co-Simulation FMU on fmpy: its FMU2Slave or FMU3Slave, by the FMU's fmiVersion,
    behind the few calls the masters and the sweeps need (FMI 3.0 has typed getters and setters
    and sets the experiment up when entering Initialization Mode). `from_path` unpacks the FMU
    (and `close` removes it); the sweeps pass a directory they unpacked once."""

    def __init__(self, md, variables, unzip, name, owned=False):
        from fmpy.fmi2 import FMU2Slave
        from fmpy.fmi3 import FMU3Slave

        self.md, self.variables, self.unzip, self.owned = md, variables, unzip, owned
        self.fmi3 = md.fmiVersion.startswith("3")
        kind = FMU3Slave if self.fmi3 else FMU2Slave
        # fmpy passes FMI 3.0's instantiationToken as `guid` too.
        self.fmu = kind(guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.coSimulation.modelIdentifier,
                        instanceName=name)
        self.fmu.instantiate()

    @classmethod
    def from_path(cls, path, name):
        from fmpy import extract
        md, variables = _variables(path)
        return cls(md, variables, extract(str(path)), name, owned=True)

    def set(self, var, value):
        v = self.variables[var]
        if v.type == "Boolean":
            self.fmu.setBoolean([v.valueReference], [bool(value)])
        elif v.type in ("Integer", "Int32"):
            (self.fmu.setInt32 if self.fmi3 else self.fmu.setInteger)([v.valueReference], [int(value)])
        else:
            (self.fmu.setFloat64 if self.fmi3 else self.fmu.setReal)([v.valueReference], [float(value)])

    def get_reals(self, vrs):
        return (self.fmu.getFloat64 if self.fmi3 else self.fmu.getReal)(vrs)

    def get(self, var):
        return self.get_reals([self.variables[var].valueReference])[0]

    def initialize(self, stop_time=None):
        if self.fmi3:
            self.fmu.enterInitializationMode(startTime=0.0, stopTime=stop_time)
        else:
            self.fmu.setupExperiment(startTime=0.0, stopTime=stop_time)
            self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def do_step(self, t, step):
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)

    def terminate(self):
        self.fmu.terminate()

    def free(self):
        self.fmu.freeInstance()
        if self.owned:
            shutil.rmtree(self.unzip, ignore_errors=True)

    def close(self):
        self.terminate()
        self.free()


def run_fmpy(system, step, stop):
    """Fixed-step Jacobi master on fmpy's FMU2Slave / FMU3Slave (each FMU by its fmiVersion).
    Returns {"time": ..., "inst.var": ...}."""
    slaves = {name: FmpySlave.from_path(path, name) for name, path in system.fmus.items()}
    for inst, values in system.start.items():
        for var, value in values.items():
            slaves[inst].set(var, value)
    for s in slaves.values():
        s.initialize()
    n = int(round(stop / step))
    out = {"time": np.arange(n + 1) * step}
    for inst, var in system.record:
        out[f"{inst}.{var}"] = np.empty(n + 1)
    for k in range(n + 1):
        t = k * step
        for _, inst, var, value in _events_at(system.events, t, step):
            slaves[inst].set(var, value)
        values = [slaves[src].get(sv) for src, sv, _, _ in system.connections]
        for (_, _, dst, dv), value in zip(system.connections, values):
            slaves[dst].set(dv, value)
        for inst, var in system.record:
            out[f"{inst}.{var}"][k] = slaves[inst].get(var)
        if k < n:
            for s in slaves.values():
                s.do_step(t, step)
    for s in slaves.values():
        s.close()
    return out


def run_cosim(system, step, stop):
    """The same system on libcosim (Open Simulation Platform) through libcosimpy."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    descriptions = {name: _variables(path) for name, path in system.fmus.items()}
    for name, (md, _) in descriptions.items():
        if not md.fmiVersion.startswith(("1.", "2.")):
            # libcosim answers "Unsupported FMI version" and libcosimpy 0.0.6 then hands its
            # NULL slave on, which crashes the process: refuse here, with what to do instead.
            raise ValueError(f"{name}: libcosim loads FMI 1.0 and 2.0 FMUs, not FMI {md.fmiVersion}; use the "
                             f"FMI 2.0 archive ({TABLE_FMU.name}) with libcosim, or run_fmpy for FMI 3.0")
    log_output_level(CosimLogLevel.ERROR)
    ticks = int(round(step * 1e9))
    ex = CosimExecution.from_step_size(step_size=ticks)
    index, variables = {}, {}
    for name, path in system.fmus.items():
        index[name] = ex.add_local_slave(CosimLocalSlave(fmu_path=str(path), instance_name=name))
        variables[name] = descriptions[name][1]
    for inst, values in system.start.items():
        for var, value in values.items():
            v = variables[inst][var]
            if v.type == "Boolean":
                ex.boolean_initial_value(index[inst], v.valueReference, bool(value))
            else:
                ex.real_initial_value(index[inst], v.valueReference, float(value))
    for src, sv, dst, dv in system.connections:
        ex.connect_real_variables(index[src], variables[src][sv].valueReference,
                                  index[dst], variables[dst][dv].valueReference)
    manipulator = CosimManipulator.create_override()
    ex.add_manipulator(manipulator)
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    # libcosim initializes on the first step; values are observed after each step, so the
    # samples are at t = step, 2 step, ..., stop. Overrides act from the next step on.
    n = int(round(stop / step))
    out = {"time": np.arange(1, n + 1) * step}
    for inst, var in system.record:
        out[f"{inst}.{var}"] = np.empty(n)
    by_instance = {}
    for inst, var in system.record:
        by_instance.setdefault(inst, []).append(var)
    for k in range(n):
        for _, inst, var, value in _events_at(system.events, k * step, step):
            manipulator.slave_real_values(index[inst], [variables[inst][var].valueReference], [float(value)])
        ex.step()
        for inst, names in by_instance.items():
            vals = observer.last_real_values(index[inst], [variables[inst][v].valueReference for v in names])
            for v, value in zip(names, vals):
                out[f"{inst}.{v}"][k] = value
    ex.stop()
    return out




def write_csv(path, result):
    path.parent.mkdir(parents=True, exist_ok=True)
    keys = list(result)
    np.savetxt(path, np.column_stack([result[k] for k in keys]), delimiter=",", header=",".join(keys),
               comments="")
