"""Parameter sweeps of the FMU on Dask: one start-up per point, figures of its steady end.

    table = vibtable.sweep("out/VibrationTable.fmu",
                           {"omega0": [250.0, 314.0], "eps": [1e-3, 2e-3]},
                           ["shaft_speed", "y1_amplitude", "overload", "M"])

Workers get everything from the client: the FMU as bytes (scattered once to every worker) and,
unless `upload=False`, this package as a zip where a worker lacks its code (`Client.upload_file`,
which also reaches workers that join later), so a worker started from any environment with fmpy, numpy and dask runs the
sweep. Lost workers are Dask's business: it reschedules their tasks; a point that still fails is
reported by name (`SweepError`), never dropped.
"""

import hashlib
import io
import itertools
import os
import pathlib
import sys
import tempfile
import time
import zipfile

import numpy as np

from . import analysis

# FMUs extracted in this process (a worker's), by content hash: once per worker, not per task.
_EXTRACTED = {}


class SweepError(RuntimeError):
    """Points of a sweep that gave no result: `missing` lists (index, point, error)."""

    def __init__(self, missing, total):
        self.missing = missing
        shown = "; ".join(f"#{i} {point}: {error}" for i, point, error in missing[:10])
        more = f" (and {len(missing) - 10} more)" if len(missing) > 10 else ""
        super().__init__(f"{len(missing)} of {total} sweep points gave no result: {shown}{more}")


def points_of(parameters):
    """The sweep's points as a list of {name: value}: from a mapping of names to sequences (every
    combination, the first name varying slowest), a sequence of mappings, or a DataFrame (its
    rows)."""
    if hasattr(parameters, "to_dict") and hasattr(parameters, "columns"):
        return [dict(row) for row in parameters.to_dict("records")]
    if isinstance(parameters, dict):
        names = list(parameters)
        # A single value stands for a list of one.
        lists = [v if isinstance(v, (list, tuple, range, np.ndarray)) else [v] for v in parameters.values()]
        return [dict(zip(names, values)) for values in itertools.product(*lists)]
    return [dict(p) for p in parameters]


def check_names(fmu_path, points, plan):
    """Every start value and output must name a variable of the FMU that can take or give it;
    said at once, on the client, instead of by every run on the workers."""
    from fmpy import read_model_description

    variables = {v.name: v for v in read_model_description(str(fmu_path)).modelVariables}
    settable = {n for n, v in variables.items() if v.causality in ("parameter", "input")
                or (v.initial == "exact" and v.variability == "continuous")}
    wanted = sorted({n for p in points for n in p})
    unknown = [n for n in wanted if n not in variables]
    fixed = [n for n in wanted if n in variables and n not in settable]
    missing_outputs = [n for n in plan["finals"] + plan["series"] if n not in variables]
    problems = []
    if unknown:
        problems.append(f"no such variable: {', '.join(unknown)}")
    if fixed:
        problems.append(f"not settable (no parameter, input or state start value): {', '.join(fixed)}")
    if missing_outputs:
        figures = "shaft_speed, <variable>_amplitude, overload"
        problems.append(f"unknown outputs: {', '.join(missing_outputs)} (neither a variable nor a figure: {figures})")
    if problems:
        raise ValueError(f"sweep of {pathlib.Path(fmu_path).name}: " + "; ".join(problems))


def _plan(outputs, window, stop_time, sample_step):
    """What a run records: the series for the steady figures, the variables read at the end."""
    series, finals = ["phi2_dot"], []
    for name in outputs:
        need = analysis.needed_series(name)
        if need is None:
            finals.append(name)
        else:
            series += [s for s in need if s not in series]
    return {"outputs": list(outputs), "series": series, "finals": finals, "window": window,
            "stop_time": stop_time, "sample_step": sample_step}


def _prepare(fmu_path, parameters, outputs, stop_time, window, sample_step):
    """The points, the plan of a run (names checked against the FMU) and the FMU's bytes."""
    points = points_of(parameters)
    plan = _plan(outputs, window, stop_time, sample_step)
    check_names(fmu_path, points, plan)
    return points, plan, pathlib.Path(fmu_path).read_bytes()


def _scratch_dir():
    try:
        from dask.distributed import get_worker
        return get_worker().local_directory
    except (ImportError, ValueError):  # not on a worker: a bare loop or a test
        return tempfile.gettempdir()


def _extract(fmu_bytes):
    """The FMU unpacked in this process: (directory, model description, variables by name)."""
    key = hashlib.sha1(fmu_bytes).hexdigest()
    if key not in _EXTRACTED:
        from fmpy import read_model_description
        d = tempfile.mkdtemp(prefix="vibtable-", dir=_scratch_dir())
        path = os.path.join(d, "model.fmu")
        with open(path, "wb") as f:
            f.write(fmu_bytes)
        zipfile.ZipFile(path).extractall(d)
        md = read_model_description(path)
        _EXTRACTED[key] = (d, md, {v.name: v for v in md.modelVariables})
    return _EXTRACTED[key]


def run_point(fmu_bytes, point, plan):
    """One run: set the point's start values, simulate to the stop time with samples over the
    steady window, return {output: value}. The names were checked on the client (`check_names`)."""
    from .cosim import FmpySlave

    d, md, variables = _extract(fmu_bytes)
    # FMI 2.0 or FMI 3.0, by the archive's modelDescription.xml.
    s = FmpySlave(md, variables, d, "sweep")
    try:
        for name, value in point.items():
            s.set(name, value)
        if "interpolate_communication_points" in variables and "interpolate_communication_points" not in point:
            # The sampling steps are far shorter than the integrator's: let it step past them.
            s.set("interpolate_communication_points", True)
        stop, window, dt = plan["stop_time"], plan["window"], plan["sample_step"]
        s.initialize(stop_time=stop)
        t_from = stop - window
        n = int(round(window / dt))
        times = t_from + dt * np.arange(n + 1)
        times[-1] = stop
        vrs = [variables[name].valueReference for name in plan["series"]]
        samples = np.empty((n + 1, len(vrs)))
        s.do_step(0.0, t_from)
        samples[0] = s.get_reals(vrs)
        for k in range(n):
            s.do_step(times[k], times[k + 1] - times[k])
            samples[k + 1] = s.get_reals(vrs)
        figures = analysis.steady_figures(times, dict(zip(plan["series"], samples.T)), window)
        finals = dict(zip(plan["finals"], s.get_reals([variables[n].valueReference for n in plan["finals"]])))
        s.terminate()
    finally:
        s.free()
    return {name: float(figures[name] if name in figures else finals[name]) for name in plan["outputs"]}


def run_batch(fmu_bytes, points, plan):
    """Several runs in one task (Dask's cost per task is a few ms, a run's about 10 ms): a list
    of (True, outputs) or (False, the error) per point, so one bad point fails alone."""
    results = []
    for point in points:
        try:
            results.append((True, run_point(fmu_bytes, point, plan)))
        except Exception as e:  # reported by the client with the point, never dropped
            # As text: not every exception survives pickling (fmpy's FMICallException does not).
            results.append((False, f"{type(e).__name__}: {e}"))
    return results


def package_zip(directory):
    """This package's sources as a zip (importable from sys.path) in `directory`; its name
    carries the content hash."""
    root = pathlib.Path(__file__).resolve().parent
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as z:
        for src in sorted(root.glob("*.py")):
            z.writestr(f"vibtable/{src.name}", src.read_bytes())
    data = buffer.getvalue()
    path = pathlib.Path(directory) / f"vibtable-{hashlib.sha1(data).hexdigest()[:12]}.zip"
    path.write_bytes(data)
    return path


def _package_hash_probe():
    """A function giving the hash of the sources of the `vibtable` its process would import
    (None if it has none): the same on the client and a worker exactly when their code is. It
    is made inside this function and imports what it needs itself, so cloudpickle sends it by
    value and it runs on workers that lack the package."""

    def package_hash():
        import hashlib
        import importlib.util
        from importlib import resources

        if importlib.util.find_spec("vibtable") is None:
            return None
        digest = hashlib.sha1()
        files = sorted((f for f in resources.files("vibtable").iterdir() if f.name.endswith(".py")), key=lambda f: f.name)
        for f in files:
            digest.update(f.name.encode())
            digest.update(f.read_bytes())
        return digest.hexdigest()

    return package_hash


class _Progress:
    """A one-line progress bar on a terminal, a line per tenth otherwise; or a callable
    `progress(done, total)`."""

    def __init__(self, total, progress):
        self.total, self.done, self.t0 = total, 0, time.perf_counter()
        self.callback = progress if callable(progress) else None
        self.show = progress if isinstance(progress, bool) else total >= 20
        self.tty = sys.stdout.isatty()

    def step(self):
        self.done += 1
        if self.callback:
            self.callback(self.done, self.total)
        if not self.show:
            return
        rate = self.done / max(time.perf_counter() - self.t0, 1e-9)
        if self.tty:
            bar = "#" * (30 * self.done // self.total)
            print(f"\r  [{bar:<30}] {self.done}/{self.total} runs, {rate:.1f} runs/s", end="", flush=True)
            if self.done == self.total:
                print()
        elif self.done % max(1, self.total // 10) == 0 or self.done == self.total:
            print(f"  {self.done}/{self.total} runs done ({100 * self.done / self.total:.0f} %), {rate:.1f} runs/s",
                  flush=True)


def local_cluster():
    """An embedded local cluster, one single-threaded worker process per core: (cluster, client)."""
    from dask.distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=os.cpu_count(), threads_per_worker=1, processes=True, dashboard_address=None)
    return cluster, Client(cluster)


def prepare_workers(client, fmu_bytes, upload=True):
    """Give every worker what its runs need: this package where a worker lacks its code (unless
    `upload` is False), the FMU as bytes, unpacked once per worker. Returns the scattered FMU."""
    package_hash = _package_hash_probe() if upload else None
    if upload and any(h != package_hash() for h in client.run(package_hash).values()):
        # Only where a worker lacks this package's code: each upload registers a plugin
        # that stays on the scheduler (for workers that join later).
        with tempfile.TemporaryDirectory() as d:
            client.upload_file(str(package_zip(d)))
    data = client.scatter(fmu_bytes, broadcast=True)
    # Every worker imports fmpy and unpacks the FMU once, outside the timing.
    client.run(_extract, fmu_bytes)
    return data


def sweep(fmu_path, parameters, outputs, client=None, *, stop_time=2.0, window=analysis.STEADY_WINDOW,
          sample_step=5e-4, upload=True, progress=None, batch=None):
    """Run the FMU once per point of `parameters` and return a pandas DataFrame, one row per point
    in the order given: the point's values, then `outputs`.

    parameters: start values by variable name (see `points_of`); outputs: steady figures
    (`shaft_speed`, `<variable>_amplitude`, `overload`: `vibtable.analysis.steady_figures` over
    the last `window` seconds, sampled every `sample_step`) or variable names (their value at
    `stop_time`). client: a `dask.distributed.Client`; None starts an embedded local cluster with
    one single-threaded worker process per core. upload: send this package to the workers (not
    needed where they import `vibtable` themselves). progress: True / False for the progress
    bar (default: on from 20 points), or a callable `progress(done, total)`. batch: runs per
    Dask task (default: about 8 tasks per worker, at most 8 runs per task, which keeps Dask's
    cost per task small against the runs and still balances the load).

    The FMU's own stepper integrates each run: Rodas5P unless `parameters` sets `solver_method`.
    For sweeps over the paper's design space, where the table is not stiff, `solver_method=3`
    (auto: DOP853, switching to Rodas5P only where a point turns out stiff) gives the same figures
    to the tolerance in a third to a half of the time; keep the default where points are stiff (very
    small rotor time constants, heavy damping), where auto ends up running Rodas5P anyway.

    The DataFrame's `attrs` hold `wall_time` (s), `throughput` (runs/s) and `workers`. Raises
    `SweepError` naming the points that failed; nothing is dropped silently. Names that are not
    the FMU's raise ValueError before anything runs.
    """
    import pandas as pd
    from dask.distributed import as_completed

    points, plan, fmu_bytes = _prepare(fmu_path, parameters, outputs, stop_time, window, sample_step)
    cluster = None
    if client is None:
        cluster, client = local_cluster()
    try:
        data = prepare_workers(client, fmu_bytes, upload)
        workers = len(client.scheduler_info()["workers"])
        bar = _Progress(len(points), progress)
        t0 = time.perf_counter()
        if batch is None:
            batch = max(1, min(8, len(points) // (8 * max(workers, 1))))
        chunks = [range(k, min(k + batch, len(points))) for k in range(0, len(points), batch)]
        futures = [client.submit(run_batch, data, [points[i] for i in chunk], plan, pure=False) for chunk in chunks]
        chunk_of = {f.key: chunk for f, chunk in zip(futures, chunks)}
        results, missing = [None] * len(points), []
        for future in as_completed(futures):
            chunk = chunk_of[future.key]
            try:
                # Waits if the result was lost with a worker after the task finished: the
                # scheduler computes it again.
                outcomes = future.result()
            except Exception as e:  # the task itself failed (every point of its batch)
                outcomes = [(False, f"{type(e).__name__}: {e}")] * len(chunk)
            for i, (ok, value) in zip(chunk, outcomes):
                if ok:
                    results[i] = value
                else:
                    missing.append((i, points[i], value))
                bar.step()
        wall = time.perf_counter() - t0
    finally:
        if cluster is not None:
            client.close()
            cluster.close()
    if missing:
        raise SweepError(sorted(missing, key=lambda m: m[0]), len(points))
    table = pd.DataFrame([{**p, **r} for p, r in zip(points, results)])
    table.attrs.update(wall_time=wall, throughput=len(points) / wall, workers=workers)
    return table


def run_locally(fmu_path, parameters, outputs, *, stop_time=2.0, window=analysis.STEADY_WINDOW, sample_step=5e-4):
    """The same runs as `sweep` in a bare loop in this process (no Dask): the peer for the
    per-task overhead. Returns (DataFrame, wall time in s)."""
    import pandas as pd

    points, plan, fmu_bytes = _prepare(fmu_path, parameters, outputs, stop_time, window, sample_step)
    _extract(fmu_bytes)
    t0 = time.perf_counter()
    rows = [{**p, **run_point(fmu_bytes, p, plan)} for p in points]
    return pd.DataFrame(rows), time.perf_counter() - t0
