"""Calibration: Real parameters of the table fitted to measured runs, with their uncertainty.

    result = vibtable.calibrate.fit("out/VibrationTable.fmu",
                                    [Experiment.from_csv("runup.csv", sigma={"y1_ddot": 0.5})],
                                    ["cy", "muy", "eps"])
    print(result.report())

An experiment is a measured table (a `time` column, the switch-on at t = 0, and columns named by
the FMU's outputs) with the conditions it was recorded under: start values held fixed
(`omega0`, `u_supply`, `m_load`, `M_ext`, any parameter) and changes during the run (`schedule`:
`[(time, {input: value})]`, for example the supply switched off for a coast-down). A record
whose time origin is not the switch-on (`steady=True`: a segment of steady running) is compared
by what does not depend on that origin: the mean shaft speed and each other column's
first-harmonic amplitude at it (`vibtable.analysis`), after `settle` seconds of simulated run-up.

Weighted least squares (scipy's trust-region reflective method, in parameters scaled by their
start values, bounds as given). Each residual is (model - measured) / sigma of its column: the
sigma given, or else estimated from the fit's residuals of that column. Sensitivities are forward
differences over FMU runs, each run from the switch-on (every parameter acts from t = 0, so an FMU
state saved later would not spare the start), the runs of one Jacobian in parallel on Dask. The
covariance is the Gauss-Newton one at the optimum, (J^T W J)^-1; the 95 % intervals are
estimate +- 1.96 standard errors. The result warns where the records do not determine a
parameter (its interval wider than +-10 % of the estimate) or cannot separate two (correlation
above 0.95, or a near-singular direction, named), and says which record would.
"""

import ctypes
import difflib
import json
import math
import pathlib
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from . import analysis, sweeps

# The FMU's own stepper for every run: auto (DOP853, Rodas5P where stiff) at a tolerance far
# below the finite-difference steps' effect, so that the differences are the parameters' and not
# the step-size controller's (measured: at 1e-10 a 2 s run-up at 1 kHz is 1e-9 of its largest
# acceleration from a 1e-12 run; a relative step of 1e-4 in cy changes y1_ddot by 3e-5).
RUN_SETTINGS = {"tolerance": 1e-10, "solver_method": 3, "interpolate_communication_points": True}
FD_STEP = 1e-4  # relative, in the scaled parameters
Z95 = 1.959963984540054  # two-sided 95 % quantile of the normal distribution

# Which record determines which parameters: the advice a warning gives.
ADVICE = {
    ("cx", "cy", "c_found"): "a coast-down after switch-off (schedule u_supply -> 0), which passes the isolator "
                             "resonances slowly, or a slow supply ramp through them",
    ("mux", "muy"): "a coast-down through the isolator resonances (their peaks' height and width)",
    ("eps", "m3", "m2", "H23", "Hi3", "m_load", "k_load"): "steady-running segments at several loads or supply "
                                                           "frequencies (the amplitudes' dependence)",
    ("Mmax", "s_k", "T_D", "mu2", "mu3", "J2", "omega_nom"): "the shaft speed (phi2_dot) over the run-up and a "
                                                             "coast-down",
}


def advice(name):
    for names, text in ADVICE.items():
        if name in names:
            return text
    return "a longer record, or one under other conditions (load, supply)"


class CalibrationError(ValueError):
    """Bad input to a calibration, said before anything runs."""


@dataclass
class Experiment:
    data: object  # pandas DataFrame: `time`, then measured columns named by FMU outputs
    conditions: dict = field(default_factory=dict)  # start values held fixed
    schedule: list = field(default_factory=list)  # [(time, {input: value})]
    sigma: dict = None  # noise standard deviation per column; None: estimated
    steady: bool = False  # the record is a segment of steady running (its time origin unknown)
    settle: float = 2.0  # simulated run-up before a steady segment, s
    name: str = "experiment"

    @classmethod
    def from_csv(cls, path, **kwargs):
        import pandas as pd

        kwargs.setdefault("name", pathlib.Path(path).name)
        return cls(pd.read_csv(path), **kwargs)

    @property
    def columns(self):
        return [c for c in self.data.columns if c != "time"]


def conditions_from_json(path):
    """An experiment's conditions file: {"conditions": {...}, "schedule": [[t, {...}], ...],
    "sigma": {...}, "steady": false, "settle": 2.0}, every key optional."""
    spec = json.loads(pathlib.Path(path).read_text())
    unknown = set(spec) - {"conditions", "schedule", "sigma", "steady", "settle"}
    if unknown:
        raise CalibrationError(f"{path}: unknown keys {', '.join(sorted(unknown))} (conditions, schedule, sigma, "
                               "steady, settle)")
    spec["schedule"] = [(float(t), dict(change)) for t, change in spec.get("schedule", [])]
    return spec


def _close(name, names):
    near = difflib.get_close_matches(name, names, n=1)
    return f" (did you mean {near[0]}?)" if near else ""


def _check(fmu_path, experiments, parameters, bounds, start):
    """Every bad input named before anything runs; returns (variables by name, start values,
    bounds), the FMU's start values and default bounds where none are given."""
    from fmpy import read_model_description

    variables = {v.name: v for v in read_model_description(str(fmu_path)).modelVariables}
    real_parameters = [n for n, v in variables.items() if v.causality == "parameter" and v.type in ("Real", "Float64")
                       and n != "tolerance"]
    outputs = [n for n, v in variables.items() if v.causality == "output"]
    settable = {n for n, v in variables.items() if v.causality in ("parameter", "input")}
    problems = []
    if not parameters:
        problems.append("no parameters to fit")
    for p in parameters:
        if p not in real_parameters:
            problems.append(f"{p} is not a Real parameter of the FMU{_close(p, real_parameters)}")
    if len(set(parameters)) != len(parameters):
        problems.append("a parameter is named twice")
    if not experiments:
        problems.append("no experiments")
    for e in experiments:
        where = f"{e.name}: "
        d = e.data
        if "time" not in d.columns:
            problems.append(where + "no 'time' column")
            continue
        if not e.columns:
            problems.append(where + "no measured column beside 'time'")
        for c in e.columns:
            if c not in outputs:
                problems.append(where + f"column {c!r} is not an output of the FMU{_close(c, outputs)}")
        values = d.to_numpy(dtype=float, na_value=np.nan)
        bad = ~np.isfinite(values)
        if bad.any():
            row, col = np.argwhere(bad)[0]
            problems.append(where + f"{int(bad.sum())} values are NaN or infinite (first: column {d.columns[col]!r}, "
                            f"row {row})")
            continue
        t = d["time"].to_numpy(float)
        steps = np.diff(t)
        if (steps <= 0).any():
            k = int(np.argmax(steps <= 0))
            kind = "duplicated" if steps[k] == 0 else "decreasing"
            problems.append(where + f"time is not increasing: {kind} at row {k + 1} (t = {t[k + 1]})")
            continue
        if not e.steady and t[0] < 0:
            problems.append(where + f"time starts at {t[0]} < 0, before the switch-on (steady=True for a segment)")
        omega = float(e.conditions.get("omega0", variables["omega0"].start))
        revolution = 2 * math.pi / abs(omega) if omega else math.inf
        if len(t) < 2 or t[-1] - t[0] < revolution:
            problems.append(where + f"the record lasts {t[-1] - t[0]:.4g} s, less than one shaft revolution "
                            f"({revolution:.4g} s at omega0 = {omega})")
        if e.steady and "phi2_dot" not in e.columns:
            problems.append(where + "a steady segment needs the shaft speed phi2_dot, to which its harmonics are "
                            "referred")
        for name in list(e.conditions) + [n for _, change in e.schedule for n in change]:
            if name not in settable:
                problems.append(where + f"condition {name} is not a parameter or input{_close(name, list(settable))}")
            elif name in parameters:
                problems.append(where + f"{name} is fitted and cannot also be a condition")
        for c in (e.sigma or {}):
            if c not in e.columns:
                problems.append(where + f"sigma given for {c!r}, which is not a measured column")
            elif not (np.isfinite(e.sigma[c]) and e.sigma[c] > 0):
                problems.append(where + f"sigma of {c} must be positive and finite, not {e.sigma[c]}")
    for name, what in [(p, "start values") for p in start or {}] + [(p, "bounds") for p in bounds or {}]:
        if name not in parameters:
            problems.append(f"{what} given for {name}, which is not fitted")
    fmu_starts = {p: float(variables[p].start) for p in parameters if p in real_parameters}
    # Physical parameters with a positive start value (all of the table's) stay positive.
    bounds = {p: (0.0, math.inf) if v > 0 else (-math.inf, math.inf) for p, v in fmu_starts.items()} | dict(bounds or {})
    starts = fmu_starts | {p: float(v) for p, v in (start or {}).items() if p in fmu_starts}
    for p, v in starts.items():
        lo, hi = bounds[p]
        if not lo < hi:
            problems.append(f"bounds of {p}: {lo} is not below {hi}")
        elif not lo <= v <= hi:
            problems.append(f"the start value of {p}, {v}, lies outside its bounds [{lo}, {hi}]")
    if problems:
        raise CalibrationError("calibration: " + "; ".join(problems))
    return variables, starts, bounds


# ---- one run (on a worker) -------------------------------------------------------------------

def _plan(experiment):
    """What a worker needs to simulate an experiment: sample times on the model's clock, columns,
    conditions, schedule."""
    t = experiment.data["time"].to_numpy(float)
    times = t - t[0] + experiment.settle if experiment.steady else t
    return {"times": times, "columns": experiment.columns, "conditions": dict(experiment.conditions),
            "schedule": sorted(experiment.schedule, key=lambda s: s[0]), "steady": experiment.steady}


def simulate(fmu_bytes, plan, values):
    """The experiment's columns simulated with the parameter `values` ({name: value}): an array
    (samples x columns), sampled at the plan's times."""
    from .cosim import FmpySlave

    d, md, variables = _extracted(fmu_bytes)
    s = FmpySlave(md, variables, d, "calibration")
    try:
        for name, value in {**RUN_SETTINGS, **plan["conditions"], **values}.items():
            _set(s, name, value)
        times = plan["times"]
        s.initialize(stop_time=float(times[-1]))
        # The outputs read into one buffer through fmpy's bound C function (its getReal builds
        # two ctypes arrays and a list per call: a fifth of a run's time).
        n = len(plan["columns"])
        vrs = (ctypes.c_uint32 * n)(*[variables[c].valueReference for c in plan["columns"]])
        buffer = (ctypes.c_double * n)()
        view = np.frombuffer(buffer, dtype=float)
        if s.fmi3:
            def read():
                s.fmu.fmi3GetFloat64(s.fmu.component, vrs, n, buffer, n)
        else:
            def read():
                s.fmu.fmi2GetReal(s.fmu.component, vrs, n, buffer)
        out = np.empty((len(times), n))
        changes = list(plan["schedule"])
        t = 0.0
        for k, target in enumerate(times):
            # Land on each scheduled change, apply it, go on to the sample.
            while changes and changes[0][0] <= target:
                when, change = changes.pop(0)
                if when > t:
                    s.do_step(t, when - t)
                    t = when
                for name, value in change.items():
                    _set(s, name, value)
            if target > t:
                s.do_step(t, target - t)
                t = target
            read()
            out[k] = view
        s.terminate()
    finally:
        s.free()
    return out


def _set(slave, name, value):
    """A start value or input, with its name in the error where the FMU refuses it."""
    try:
        slave.set(name, value)
    except Exception as e:
        raise ValueError(f"the FMU refused {name} = {value} ({e})") from None


_LAST = [None, None]


def _extracted(fmu_bytes):
    """sweeps._extract, without hashing the archive again for the same bytes object (a worker
    gets the scattered FMU as one object for all its tasks)."""
    if _LAST[0] is not fmu_bytes:
        _LAST[:] = [fmu_bytes, sweeps._extract(fmu_bytes)]
    return _LAST[1]


def simulate_all(fmu_bytes, plans, values):
    return [simulate(fmu_bytes, plan, values) for plan in plans]


def _simulate_sets(fmu_bytes, plans, value_sets):
    return [simulate_all(fmu_bytes, plans, values) for values in value_sets]


def synthetic_record(fmu_path, values, columns, stop=2.0, *, step=1e-3, start=None, noise=0.02, seed=0, schedule=(),
                     conditions=None):
    """A record as an accelerometer and a tachometer would give it, from the FMU at parameter
    `values`: `columns` every `step` s from `step` to `stop` (from `start` on, if given), plus
    Gaussian noise of `noise` times each column's RMS (seeded). Returns (DataFrame, sigma by
    column): for trying which record determines which parameter before measuring."""
    import pandas as pd

    times = step * np.arange(1, int(round(stop / step)) + 1)
    plan = {"times": times, "columns": list(columns), "conditions": dict(conditions or {}),
            "schedule": sorted(schedule, key=lambda s: s[0]), "steady": False}
    clean = simulate(pathlib.Path(fmu_path).read_bytes(), plan, values)
    sigma = noise * np.sqrt(np.mean(clean ** 2, axis=0))
    data = clean + np.random.default_rng(seed).normal(size=clean.shape) * sigma
    keep = times >= (start or 0.0) - 1e-12
    frame = pd.DataFrame(data[keep], columns=list(columns))
    frame.insert(0, "time", times[keep])
    return frame, {c: float(v) for c, v in zip(columns, sigma)}


# ---- residuals -------------------------------------------------------------------------------

def _features(t, block, columns):
    """A steady segment's figures: the mean shaft speed (phi2_dot, which a segment must hold) and
    every other column's first-harmonic amplitude at that speed."""
    speed = analysis.time_mean(t, block[:, columns.index("phi2_dot")])
    return np.array([speed if c == "phi2_dot" else analysis.harmonic_amplitude(t, block[:, j], speed)
                     for j, c in enumerate(columns)])


def _harmonic_noise(t, x, speed):
    """The spread of x about its fitted mean, drift and first harmonic: the noise (and the higher
    harmonics) a steady segment's figures are read through."""
    return float(np.std(x - analysis.harmonic_fit(t, x, speed)[1]))


class _Problem:
    """The measured records as one residual vector, and the weights."""

    def __init__(self, experiments):
        self.experiments = experiments
        self.measured = []
        for e in experiments:
            t = e.data["time"].to_numpy(float)
            block = e.data[e.columns].to_numpy(float)
            self.measured.append(_features(t, block, e.columns) if e.steady else block)
        self.sigma = [self._given_sigma(e, m) for e, m in zip(experiments, self.measured)]

    def _given_sigma(self, e, measured):
        """sigma per residual: from the given noise where there is one; else, for a record, a
        scale (the column's spread) that the fit replaces by the residuals' own
        (`estimate_sigma`), and for a steady segment the spread about its own harmonic fit."""
        t = e.data["time"].to_numpy(float)
        n = len(t)
        sig = []
        for j, c in enumerate(e.columns):
            given = (e.sigma or {}).get(c)
            col = e.data[c].to_numpy(float)
            if e.steady:
                noise = given or max(_harmonic_noise(t, col, measured[e.columns.index("phi2_dot")]), 1e-12)
                # White noise on n samples: sigma / sqrt(n) on a mean, sigma sqrt(2 / n) on a
                # harmonic amplitude (least squares on cos and sin).
                sig.append(noise / math.sqrt(n) if c == "phi2_dot" else noise * math.sqrt(2 / n))
            else:
                sig.append(given or max(float(np.std(col)), 1e-12))
        return np.array(sig)

    def known(self, k, j):
        e = self.experiments[k]
        return bool((e.sigma or {}).get(e.columns[j]))

    def model(self, simulated):
        """The simulated blocks as the measured ones: features for steady segments."""
        out = []
        for e, block in zip(self.experiments, simulated):
            if e.steady:
                t = e.data["time"].to_numpy(float)
                out.append(_features(t, block, e.columns))
            else:
                out.append(block)
        return out

    def residuals(self, simulated):
        parts = [((m - d) / s).ravel() for m, d, s in zip(self.model(simulated), self.measured, self.sigma)]
        return np.concatenate(parts)

    def columns(self):
        """(experiment index, column index, name, slice of the residual vector) of each column."""
        out, pos = [], 0
        for k, (e, d) in enumerate(zip(self.experiments, self.measured)):
            rows = 1 if e.steady else d.shape[0]
            for j, c in enumerate(e.columns):
                idx = pos + np.arange(rows) * len(e.columns) + j if not e.steady else np.array([pos + j])
                out.append((k, j, c, idx))
            pos += d.size
        return out

    def estimate_sigma(self, r):
        """Replace each unknown sigma by the RMS of its column's residuals (in its unit); returns
        how far the weights moved (largest ratio)."""
        moved = 1.0
        for k, j, _, idx in self.columns():
            if self.known(k, j) or self.experiments[k].steady:
                continue
            rms = float(np.sqrt(np.mean(r[idx] ** 2))) * self.sigma[k][j]
            if rms > 0:
                moved = max(moved, rms / self.sigma[k][j], self.sigma[k][j] / rms)
                self.sigma[k][j] = rms
        return moved


# ---- the fit ---------------------------------------------------------------------------------

@dataclass
class Result:
    parameters: list
    start: dict
    estimate: dict
    std_error: dict
    interval: dict
    correlation: np.ndarray
    units: dict
    residual_rms: dict
    warnings: list
    runs: int
    seconds: float
    cluster_seconds: float
    converged: bool
    message: str
    fitted: list = field(repr=False, default=None)  # simulated blocks at the estimate
    sigma: list = field(repr=False, default=None)

    def to_json(self):
        return {
            "parameters": {p: {"start": self.start[p], "estimate": self.estimate[p], "std_error": self.std_error[p],
                               "interval_95": list(self.interval[p]), "unit": self.units[p]} for p in self.parameters},
            "correlation": [[float(v) for v in row] for row in self.correlation],
            "warnings": list(self.warnings), "residual_rms": self.residual_rms, "runs": self.runs,
            "seconds": self.seconds, "cluster_seconds": self.cluster_seconds, "converged": self.converged,
            "message": self.message,
        }

    def report(self):
        head = f"{'parameter':<10} {'start':>12} {'estimate':>12} {'std error':>11} {'95 % interval':>27}  unit"
        lines = [head]
        for p in self.parameters:
            lo, hi = self.interval[p]
            lines.append(f"{p:<10} {self.start[p]:>12.6g} {self.estimate[p]:>12.6g} {self.std_error[p]:>11.3g} "
                         f"[{lo:>12.6g}, {hi:>12.6g}]  {self.units[p]}")
        lines.append(f"{self.runs} FMU runs in {self.seconds:.2f} s (cluster start {self.cluster_seconds:.2f} s apart); "
                     + ("converged: " if self.converged else "NOT CONVERGED: ") + self.message)
        lines.append("residual RMS: " + ", ".join(f"{k} {v:.3g}" for k, v in self.residual_rms.items()))
        lines += [f"warning: {w}" for w in self.warnings]
        return "\n".join(lines)


class _Runner:
    """FMU runs on Dask: one experiment set per task, a Jacobian's runs in parallel."""

    def __init__(self, fmu_path, plans, client, progress):
        self.fmu_bytes = pathlib.Path(fmu_path).read_bytes()
        self.plans, self.runs, self.progress = plans, 0, progress
        self.cluster = None
        t0 = time.perf_counter()
        self.owned = client is None or isinstance(client, str)
        if client is None:
            self.cluster, client = sweeps.local_cluster()
        elif isinstance(client, str):
            from dask.distributed import Client

            client = Client(client)
        self.client = client
        self.data = sweeps.prepare_workers(client, self.fmu_bytes)
        self.plan_data = client.scatter(plans, broadcast=True)
        self.workers = max(1, len(client.scheduler_info()["workers"]))
        self.cluster_seconds = time.perf_counter() - t0

    def many(self, value_sets):
        # One task per worker, each running its share of the value sets: Dask's cost is per task
        # (about 10 ms here, against about 20 ms for a 2 s run-up).
        shares = [value_sets[k::self.workers] for k in range(min(self.workers, len(value_sets)))]
        futures = [self.client.submit(_simulate_sets, self.data, self.plan_data, share, pure=False)
                   for share in shares]
        try:
            done = self.client.gather(futures)
        except Exception as e:  # a run the FMU refused or could not finish, said with its reason
            raise CalibrationError(f"calibration: an FMU run failed near {value_sets[0]}: {e}") from e
        out = [None] * len(value_sets)
        for k, results in enumerate(done):
            out[k::self.workers] = results
        self.runs += len(value_sets) * len(self.plans)
        if self.progress:
            self.progress(self.runs)
        return out

    def close(self):
        if self.owned:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()


class _ProgressLine:
    """The runs so far on one line of a terminal, a line per ten runs otherwise."""

    def __init__(self):
        self.tty, self.t0, self.last = sys.stdout.isatty(), time.perf_counter(), 0

    def __call__(self, runs):
        rate = runs / max(time.perf_counter() - self.t0, 1e-9)
        if self.tty:
            bar = "#" * min(30, runs // 4)
            print(f"\r  [{bar:<30}] {runs} FMU runs, {rate:.0f} runs/s", end="", flush=True)
        elif runs - self.last >= 10:
            print(f"  {runs} FMU runs, {rate:.0f} runs/s", flush=True)
            self.last = runs

    def done(self):
        if self.tty:
            print()


def fit(fmu_path, experiments, parameters, *, start=None, bounds=None, client=None, progress=None, max_runs=400):
    """Fit `parameters` (names of Real parameters) to `experiments` and return a `Result`.

    start: start values by name (default the FMU's); bounds: {name: (low, high)} (default
    (0, inf) for a positive start, else unbounded); client: a dask.distributed Client, a scheduler
    address, or None for an embedded local cluster (one single-threaded worker per core);
    progress: a callable `progress(runs)` or True for a progress line; max_runs: the budget of
    FMU runs, past which the fit stops and says so (the best point found is returned).
    Bad input raises CalibrationError before anything runs.
    """
    from scipy.optimize import least_squares

    experiments = list(experiments)
    parameters = list(parameters)
    variables, starts, bounds = _check(fmu_path, experiments, parameters, bounds, start)
    scale = np.array([abs(starts[p]) if starts[p] != 0 else 1.0 for p in parameters])
    x0 = np.array([starts[p] for p in parameters]) / scale
    lower = np.array([bounds[p][0] for p in parameters]) / scale
    upper = np.array([bounds[p][1] for p in parameters]) / scale
    problem = _Problem(experiments)
    if progress is True:
        progress = _ProgressLine()
    runner = _Runner(fmu_path, [_plan(e) for e in experiments], client, progress)
    cache = {}

    def values(x):
        return {p: float(v) for p, v in zip(parameters, x * scale)}

    def point(x):
        """Residual blocks at x and, speculatively in the same parallel batch, the forward
        differences' runs (the Jacobian a trust-region step asks for next, when x is accepted)."""
        key = x.tobytes()
        if key not in cache:
            steps = [FD_STEP * max(abs(xi), 1.0) for xi in x]
            shifted = []
            for i, h in enumerate(steps):
                xi = x.copy()
                # Step inward at an upper bound.
                xi[i] += h if x[i] + h <= upper[i] else -h
                shifted.append(xi)
            blocks = runner.many([values(x)] + [values(xi) for xi in shifted])
            cache.clear()
            cache[key] = (blocks[0], list(zip(shifted, blocks[1:])))
        return cache[key]

    seen = {"x": x0, "cost": math.inf}

    def fun(x):
        if runner.runs >= max_runs:
            raise _Budget()
        r = problem.residuals(point(x)[0])
        cost = float(r @ r)
        if cost < seen["cost"]:
            seen.update(x=x.copy(), cost=cost)
        return r

    def jac(x):
        base, shifted = point(x)
        r0 = problem.residuals(base)
        columns = [(problem.residuals(b) - r0) / (xi - x).sum() for xi, b in shifted]
        return np.column_stack(columns)

    t0 = time.perf_counter()
    converged, message = True, ""
    best = x0
    try:
        for attempt in range(3):
            try:
                sol = least_squares(fun, best, jac=jac, bounds=(lower, upper), method="trf", x_scale="jac",
                                    xtol=1e-8, ftol=1e-8, gtol=1e-8, max_nfev=max(10, max_runs // (len(x0) + 1)))
            except _Budget:
                converged, message = False, f"stopped after {runner.runs} FMU runs (max_runs = {max_runs})"
                best = seen["x"]
                break
            best = sol.x
            converged, message = sol.status > 0, sol.message
            # Replace the unknown sigmas by the residuals' own; fit again where the weights moved.
            if problem.estimate_sigma(problem.residuals(point(best)[0])) < 1.5:
                break
        if converged and not message:
            message = "converged"
        J = jac(best)
        r = problem.residuals(point(best)[0])
        fitted = point(best)[0]
    finally:
        seconds = time.perf_counter() - t0
        runs = runner.runs
        runner.close()
        if hasattr(progress, "done"):
            progress.done()
    return _result(parameters, starts, best * scale, scale, J, r, problem, variables, runs, seconds,
                   runner.cluster_seconds, converged, str(message), fitted)


class _Budget(Exception):
    pass


def _result(parameters, starts, estimate, scale, J, r, problem, variables, runs, seconds, cluster_seconds, converged,
            message, fitted):
    warnings = []
    JtJ = J.T @ J
    try:
        cov_scaled = np.linalg.inv(JtJ)
        singular = False
    except np.linalg.LinAlgError:
        cov_scaled = np.linalg.pinv(JtJ)
        singular = True
    cov = cov_scaled * np.outer(scale, scale)
    se = np.sqrt(np.clip(np.diag(cov), 0, None))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(se, se)
    corr = np.nan_to_num(corr)
    est = dict(zip(parameters, map(float, estimate)))
    std = dict(zip(parameters, map(float, se)))
    interval = {p: (est[p] - Z95 * std[p], est[p] + Z95 * std[p]) for p in parameters}
    for p in parameters:
        if est[p] == 0 or Z95 * std[p] > 0.1 * abs(est[p]):
            share = Z95 * std[p] / abs(est[p]) * 100 if est[p] else math.inf
            warnings.append(f"{p} is not determined by these records: its 95 % interval is +-{share:.3g} % of the "
                            f"estimate; {advice(p)} would determine it")
    n = len(parameters)
    for i in range(n):
        for j in range(i + 1, n):
            if abs(corr[i, j]) > 0.95:
                warnings.append(f"{parameters[i]} and {parameters[j]} cannot be separated by these records "
                                f"(correlation {corr[i, j]:+.3f}); {advice(parameters[i])} would")
    # Near-singular directions of the scaled normal matrix: a combination of parameters the
    # records barely see (relative to the best-seen one).
    w, v = np.linalg.eigh(JtJ)
    for k in range(n):
        if singular or w[k] < 1e-8 * w[-1]:
            terms = [f"{v[i, k]:+.2f} {parameters[i]}/{starts[parameters[i]]:.4g}" for i in range(n) if abs(v[i, k]) > 0.2]
            warnings.append("near-singular direction: the combination " + " ".join(terms) + " is barely "
                            "determined by these records")
    if not converged:
        warnings.append(f"the fit did not converge ({message}); the best point found is returned")
    rms = {}
    for k, j, c, idx in problem.columns():
        e = problem.experiments[k]
        key = c if len(problem.experiments) == 1 else f"{e.name}:{c}"
        rms[key] = float(np.sqrt(np.mean((r[idx] * problem.sigma[k][j]) ** 2)))
    units = {p: variables[p].unit or "1" for p in parameters}
    return Result(parameters, {p: starts[p] for p in parameters}, est, std, interval, corr, units, rms, warnings, runs,
                  seconds, cluster_seconds, bool(converged), message, fitted, [s.copy() for s in problem.sigma])


def plot(result, experiments, path):
    """Measured against fitted signals (top) and the residuals (bottom), a column per signal."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = [(k, j, c) for k, e in enumerate(experiments) for j, c in enumerate(e.columns)]
    fig, axes = plt.subplots(2, len(cols), figsize=(4 * len(cols), 5.5), squeeze=False, sharex="col")
    for n, (k, j, c) in enumerate(cols):
        e = experiments[k]
        t = e.data["time"].to_numpy(float)
        measured = e.data[c].to_numpy(float)
        model = result.fitted[k][:, j]
        axes[0, n].plot(t, measured, ".", ms=1.5, color="0.6", label="measured")
        axes[0, n].plot(t, model, lw=0.8, color="C0", label="fitted")
        axes[0, n].set_title(f"{e.name}: {c}", fontsize=9)
        axes[1, n].plot(t, measured - model, ".", ms=1.5, color="C3")
        axes[1, n].set_xlabel("time, s")
    axes[0, 0].legend(fontsize=8)
    axes[1, 0].set_ylabel("residual")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    import argparse

    from .paths import TABLE_FMU

    ap = argparse.ArgumentParser(prog="python -m vibtable.calibrate",
                                 description="Fit Real parameters of the vibration-table FMU to a measured record.")
    ap.add_argument("measured", help="CSV: a time column (switch-on at 0) and columns named by FMU outputs")
    ap.add_argument("--parameters", required=True, help="comma-separated names of Real parameters, e.g. cy,muy,eps")
    ap.add_argument("--conditions", help="JSON: conditions, schedule, sigma, steady, settle")
    ap.add_argument("--fmu", default=str(TABLE_FMU), help="the FMU (default: %(default)s)")
    ap.add_argument("--scheduler", help="a Dask scheduler address (default: an embedded local cluster)")
    ap.add_argument("--json", help="write the result as JSON here")
    ap.add_argument("--plot", help="write measured against fitted signals and the residuals here (PNG)")
    args = ap.parse_args(argv)
    try:
        spec = conditions_from_json(args.conditions) if args.conditions else {}
        experiment = Experiment.from_csv(args.measured, **spec)
        parameters = [p.strip() for p in args.parameters.split(",") if p.strip()]
        result = fit(args.fmu, [experiment], parameters, client=args.scheduler, progress=True)
    except (CalibrationError, OSError, json.JSONDecodeError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(result.report())
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(result.to_json(), indent=2))
    if args.plot:
        plot(result, [experiment], args.plot)
    return 0 if result.converged else 1


if __name__ == "__main__":
    sys.exit(main())
