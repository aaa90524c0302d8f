"""The plant's SSP 1.0 packages (out/VibrationTablePlant-drive.ssp and -foundation.ssp, which
build_fmu writes): read into a `System` (the FMUs under resources/, their values from the .ssv
parameter sets, the connections) for vibtable's own masters, and run by two SSP masters that
nobody here wrote, each loading the package itself:

- Ecos (ecospy): `EcosSimulation(ssp_path=...)`; it applies parameter sets by their name at
  `init`, and every set of these packages is named "default".
- libcosim (libcosimpy): `CosimExecution.from_ssp_file`, which applies every binding.
- OMSimulator's command line (and so OMEdit, which imports the same way), when built
  (`scripts/omsimulator_ssp.sh`): it takes the system's kind and step from the package's
  `org.openmodelica` annotation and the stop time only from its `--stopTime` option.

fmpy 0.3.32's `fmpy.ssp.simulate_ssp` does not run them: it applies only a parameter set passed
by the caller, not the components' ParameterBindings, and sets every input connector at every
step, an unconnected one (the converter's speed_setpoint) to 0.
"""

import os
import pathlib
import subprocess
import tempfile
import xml.etree.ElementTree as ET
import zipfile

import numpy as np

from .cosim import System
from .paths import OUT

NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
DRIVE_SSP = OUT / "VibrationTablePlant-drive.ssp"
FOUNDATION_SSP = OUT / "VibrationTablePlant-foundation.ssp"
PARAMETER_SET = "default"


def _unpacked(path):
    """The package unpacked under out/ssp/<stem>/ (again when the archive is newer)."""
    path = pathlib.Path(path)
    target = OUT / "ssp" / path.stem
    stamp = target / ".unpacked"
    if not stamp.exists() or stamp.stat().st_mtime < path.stat().st_mtime:
        target.mkdir(parents=True, exist_ok=True)
        with zipfile.ZipFile(path) as z:
            z.extractall(target)
        stamp.touch()
    return target


def _value(parameter):
    real = parameter.find("ssv:Real", NS)
    if real is not None:
        return float(real.get("value"))
    boolean = parameter.find("ssv:Boolean", NS)
    if boolean is not None:
        return boolean.get("value") == "true"
    raise ValueError(f"parameter {parameter.get('name')}: only Real and Boolean values are used here")


def read(path):
    """The package as a System: its components' FMUs, the values of their parameter sets as
    start values, its connections; it records every connector."""
    root = _unpacked(path)
    ssd = ET.parse(root / "SystemStructure.ssd").getroot()
    fmus, start, record = {}, {}, []
    for comp in ssd.findall("ssd:System/ssd:Elements/ssd:Component", NS):
        name = comp.get("name")
        fmus[name] = root / comp.get("source")
        for binding in comp.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS):
            values = ET.parse(root / binding.get("source")).getroot()
            for p in values.findall("ssv:Parameters/ssv:Parameter", NS):
                start.setdefault(name, {})[p.get("name")] = _value(p)
        record += [(name, c.get("name")) for c in comp.findall("ssd:Connectors/ssd:Connector", NS)
                   if c.get("kind") in ("input", "output")]
    connections = [(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
                   for c in ssd.findall("ssd:System/ssd:Connections/ssd:Connection", NS)]
    return System(fmus=fmus, start=start, connections=connections, record=record)


def stop_time(path):
    ssd = ET.parse(_unpacked(path) / "SystemStructure.ssd").getroot()
    return float(ssd.find("ssd:DefaultExperiment", NS).get("stopTime"))


def run_ecos(path, step, stop, record):
    """Ecos runs the package: {"time": t_1..t_n, "inst.var": ...} after every step."""
    from ecospy import EcosSimulation

    n = int(round(stop / step))
    out = {"time": np.empty(n)} | {f"{i}.{v}": np.empty(n) for i, v in record}
    with EcosSimulation(ssp_path=str(path), step_size=step) as sim:
        sim.init(0, PARAMETER_SET)
        for k in range(n):
            sim.step(1)
            out["time"][k] = sim.get_time()
            for i, v in record:
                out[f"{i}.{v}"][k] = sim.get_real(f"{i}::{v}")
        sim.terminate()
    return out


def run_libcosim(path, step, stop, record):
    """libcosim runs the package: {"time": t_1..t_n, "inst.var": ...} after every step."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(ssp_path=str(path), step_size=int(round(step * 1e9)))
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    index = {s.name.decode(): s.index for s in ex.slave_infos()}
    refs = {}
    for inst, var in record:
        names = {v.name.decode(): v.reference for v in ex.slave_variables(index[inst])}
        refs[(inst, var)] = names[var]
    n = int(round(stop / step))
    out = {"time": np.arange(1, n + 1) * step} | {f"{i}.{v}": np.empty(n) for i, v in record}
    for k in range(n):
        ex.step()
        for (inst, var), ref in refs.items():
            out[f"{inst}.{var}"][k] = observer.last_real_values(index[inst], [ref])[0]
    ex.stop()
    return out


def omsimulator():
    """The OMSimulator executable: $OMSIMULATOR, or where ../shared/tools/build_omsimulator.sh
    installs it; None when neither is there."""
    for exe in (os.environ.get("OMSIMULATOR"),
                pathlib.Path.home() / ".cache/fmitools/omsimulator/install/bin/OMSimulator"):
        if exe and pathlib.Path(exe).is_file():
            return str(exe)
    return None


def run_omsimulator(path, stop, record, exe=None):
    """OMSimulator's command line runs the package to `stop` at the step of its annotation:
    {"time": ..., "inst.var": ...} at every communication point after the start, and the lines
    it printed. Raises on a non-zero exit or any error or warning line."""
    exe = exe or omsimulator()
    with tempfile.TemporaryDirectory() as tmp:
        result = pathlib.Path(tmp) / "result.csv"
        run = subprocess.run([exe, f"--stopTime={stop}", f"--resultFile={result}",
                              f"--tempDir={tmp}", str(pathlib.Path(path).resolve())], cwd=tmp,
                             capture_output=True, text=True, timeout=600)
        log = (run.stdout + run.stderr).splitlines()
        bad = [line for line in log if line.lower().startswith(("error", "warning"))]
        if run.returncode != 0 or bad:
            raise RuntimeError(f"OMSimulator {path.name}: rc {run.returncode}\n" + "\n".join(log))
        with open(result) as f:
            header = [h.strip().strip('"') for h in f.readline().split(",")]
        data = np.loadtxt(result, delimiter=",", skiprows=1, ndmin=2)
    t = data[:, 0]
    # A communication point can stand twice (before and after the step's events): keep the last.
    last = np.r_[t[1:] != t[:-1], True] & (t > 0)
    model = header[1].split(".")[0]
    out = {"time": t[last]}
    for inst, var in record:
        out[f"{inst}.{var}"] = data[last, header.index(f"{model}.Plant.{inst}.{var}")]
    return out, log


# The signals compared with the monolithic plants, and their rows in the plants' state vectors
# (vibtable.reference: the table's 12 states, then the converter's omega0 and z, or the
# foundation's x, y, phi and rates).
COMPARED = {"drive": {"table.phi2_dot": 8, "table.y1": 1, "converter.omega0": 12},
            "foundation": {"table.phi2_dot": 8, "table.y1": 1, "foundation.y": 13, "foundation.x": 12}}


def monolithic_references():
    """{package: (path, record, stop, f(t) -> {signal: value})}: the packages' plants as one
    system of equations (vibtable.reference), integrated by scipy far below the coupling error."""
    from scipy.integrate import solve_ivp

    from . import reference

    rhs = reference.rhs_with_drive(converter=dict(speed_setpoint=290.0), load=dict(M_load=1.5, t_load=4.0, t_rise=0.01))
    y0 = np.zeros(14)
    y0[12] = reference.CONVERTER["omega0_start"]
    drive = solve_ivp(rhs, (0.0, 6.0), y0, method="LSODA", rtol=1e-9, atol=1e-11, max_step=1e-3, dense_output=True)
    foundation = solve_ivp(reference.rhs_on_foundation(), (0.0, 2.0), np.zeros(18), method="DOP853", rtol=1e-10,
                           atol=1e-13, dense_output=True)
    out = {}
    for package, path, stop, sol in (("drive", DRIVE_SSP, 6.0, drive), ("foundation", FOUNDATION_SSP, 2.0, foundation)):
        if sol.status != 0:
            raise RuntimeError(f"the monolithic {package} plant did not integrate: {sol.message}")
        rows = COMPARED[package]
        record = [tuple(name.split(".")) for name in rows]

        def signals(t, sol=sol, rows=rows):
            z = sol.sol(t)
            return {name: z[row] for name, row in rows.items()}

        out[package] = (path, record, stop, signals)
    return out


def omsimulator_against_ecos(references, exe=None):
    """Both packages by OMSimulator's command line and by Ecos at the packages' 1e-3 s, each
    against the monolithic plant (`references`: {package: (record, stop, f(t) -> {name: value})}):
    rows (package, signal, max |OMSimulator - Ecos|, max |Ecos - monolithic|,
    max |OMSimulator - monolithic|)."""
    rows = []
    for package, (path, record, stop, reference) in references.items():
        oms, _ = run_omsimulator(path, stop, record, exe)
        ecos = run_ecos(path, 1e-3, stop, record)
        assert np.allclose(oms["time"], ecos["time"], rtol=0, atol=1e-9), package
        exact = reference(ecos["time"])
        for inst, var in record:
            name = f"{inst}.{var}"
            rows.append((package, name, np.max(np.abs(oms[name] - ecos[name])),
                         np.max(np.abs(ecos[name] - exact[name])), np.max(np.abs(oms[name] - exact[name]))))
    return rows


def omsimulator_report(exe=None):
    """The comparison as the compatibility table quotes it (scripts/omsimulator_ssp.sh)."""
    lines = ["OMSimulator's command line and Ecos (ecospy 0.7.2) on the SSP packages at 1e-3 s, each against "
             "the monolithic plant (max over the run)",
             f"{'package':<11} {'signal':<17} {'|OMS - Ecos|':>13} {'|Ecos - mono|':>14} {'|OMS - mono|':>13}"]
    for package, name, oe, em, om in omsimulator_against_ecos(monolithic_references(), exe):
        lines.append(f"{package:<11} {name:<17} {oe:13.3e} {em:14.3e} {om:13.3e}")
    return "\n".join(lines)
