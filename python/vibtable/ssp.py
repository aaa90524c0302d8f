"""The plant's SSP 1.0 packages (out/VibrationTablePlant-drive.ssp and -foundation.ssp, which
build_fmu writes): read into a `System` (the FMUs under resources/, their values from the .ssv
parameter sets, the connections) for vibtable's own masters, and run by two SSP masters that
nobody here wrote, each loading the package itself:

- Ecos (ecospy): `EcosSimulation(ssp_path=...)`; it applies parameter sets by their name at
  `init`, and every set of these packages is named "default".
- libcosim (libcosimpy): `CosimExecution.from_ssp_file`, which applies every binding.

fmpy 0.3.32's `fmpy.ssp.simulate_ssp` does not run them: it applies only a parameter set passed
by the caller, not the components' ParameterBindings, and sets every input connector at every
step, an unconnected one (the converter's speed_setpoint) to 0.
"""

import pathlib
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
