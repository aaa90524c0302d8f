"""Importers nobody here wrote, from the package registries (issue 24, item 5): Ecos (ecospy
0.7.2, on fmi4c) runs both archives and agrees with fmpy; libcosim (libcosimpy 0.0.6) is run by
the coupling tests (test_coupling.py, test_foundation.py) and refuses FMI 3.0 (test_fmi3.py).
The README's compatibility table says how the importers that are not on a registry were checked.

Expected answers: fmpy's run of the same archive with the same communication step. The masters
call the same fmi2DoStep/fmi3DoStep sequence; the only difference is how each adds up the
communication times (Ecos adds the step, fmpy multiplies), which moves a step's end by a few
units in the last place, so the outputs agree to round-off (1e-9 of their amplitude here)."""

import numpy as np
import pytest
from fmpy import simulate_fmu

STEP = 1e-3
STEPS = 500
OUTPUTS = ["y1", "phi2_dot", "M"]
SCALES = {"y1": 3.2e-4, "phi2_dot": 300.0, "M": 3.7}


def ecos_run(path):
    from ecospy import EcosSimulation, EcosSimulationStructure

    structure = EcosSimulationStructure()
    structure.add_model("table", path)
    with EcosSimulation(structure=structure, step_size=STEP) as sim:
        sim.init()
        sim.step(STEPS)
        values = {name: sim.get_real(f"table::{name}") for name in OUTPUTS}
        values["time"] = sim.get_time()
        values["solver_steps"] = sim.get_integer("table::solver_steps")
        sim.terminate()
    return values


@pytest.fixture(scope="module")
def fmpy_reference(fmu_path):
    r = simulate_fmu(fmu_path, stop_time=STEP * STEPS, output_interval=STEP, output=OUTPUTS)
    return {name: r[name][-1] for name in OUTPUTS} | {"time": r["time"][-1]}


@pytest.mark.parametrize("archive", ["fmi2", "fmi3"])
def test_ecos_runs_the_archive_and_agrees_with_fmpy(archive, fmu_path, fmu3_path, fmpy_reference):
    ecos = ecos_run(fmu_path if archive == "fmi2" else fmu3_path)
    assert ecos["time"] == pytest.approx(fmpy_reference["time"], abs=1e-12)
    for name in OUTPUTS:
        assert abs(ecos[name] - fmpy_reference[name]) <= 1e-9 * SCALES[name], (name, ecos[name], fmpy_reference[name])
    # The counters (Integer in FMI 2.0, UInt64 in FMI 3.0) read back: at least one stepper step
    # per communication step.
    assert STEPS <= ecos["solver_steps"] < 10 * STEPS
    assert np.isfinite(list(ecos.values())).all()
