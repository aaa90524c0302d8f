"""The Python side of the vibration-table FMU.

- `vibtable.cosim`: the co-simulation masters (fmpy loop, libcosim) and `System`;
- `vibtable.scenarios`: the coupling scenarios of the examples and tests;
- `vibtable.analysis`: the steady-state figures (one first-harmonic fit);
- `vibtable.sweeps`: parameter sweeps on Dask (`vibtable.sweep(...)`);
- `vibtable.calibrate`: parameters fitted to measured runs, with their uncertainty
  (`vibtable.calibrate.fit(...)`, `python -m vibtable.calibrate`);
- `vibtable.reference`: independent equations of the model, for tests and benchmarks;
- `vibtable.paths`: where the project's FMU and outputs are.
"""

from . import analysis, cosim, paths, scenarios, sweeps
from .analysis import harmonic_amplitude, steady_figures
from .cosim import System, build_companion, run_cosim, run_fmpy, write_csv
from .paths import OUT, ROOT, TABLE_FMU, TABLE_FMU3
from .sweeps import SweepError, run_locally, sweep

__version__ = "0.2.0"
__all__ = ["analysis", "calibrate", "cosim", "paths", "scenarios", "sweeps", "harmonic_amplitude", "steady_figures", "System",
           "build_companion", "run_cosim", "run_fmpy", "write_csv", "OUT", "ROOT", "TABLE_FMU", "TABLE_FMU3", "SweepError",
           "run_locally", "sweep"]


def __getattr__(name):
    # `vibtable.calibrate` and `vibtable.wasm` on first use: imported here at the package's import,
    # `python -m vibtable.calibrate` would find its module loaded before runpy runs it and warn
    # (RuntimeWarning), and every user would pay for scipy and wasmtime.
    if name in ("calibrate", "wasm"):
        import importlib
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
