"""Work-precision benchmark: the paper's 2 s start-up at tolerances 1e-3 ... 1e-10.

Ours: the FMU's Rosenbrock stepper (Rodas5P, Rodas4, Rodas4P) in one fmi2DoStep over 2 s, and
the Co-Simulation FMU simulated by fmpy with 1 ms communication steps. Peers on the same
equations: fmpy's CVode on our Model Exchange interface, and scipy's solve_ivp (DOP853, Radau,
LSODA) driving our Model Exchange derivatives. The reference at t = 2 s comes from a different
method: scipy's DOP853 at rtol 1e-13 on the independent numpy equations
(python/vibtable/reference.py), checked against our Rodas5P at 1e-12.

Errors at t = 2 s: the shaft angle absolutely (rad) and y1 relative to its amplitude
(0.32245 mm); "error" below is the larger of the two. Comparisons "at equal error" interpolate
each method's cost linearly in log-log at error 1e-6.

    .venv/bin/python python/benchmarks/work_precision.py     (about two minutes)

Writes benchmarks/work_precision.txt and .csv, and the diagram docs/book/src/img/work_precision.png (committed).
"""

import ctypes
import math
import multiprocessing
import os
import pathlib
import shutil
import subprocess
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU = ROOT / "out" / "VibrationTable.fmu"
OUT = ROOT / "benchmarks"
TOLERANCES = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]
Y1_AMPLITUDE = 0.32245e-3
STATES = ["x1", "y1", "phi1", "phi2", "phi3", "x1_dot", "y1_dot", "phi1_dot", "phi2_dot", "phi3_dot", "flux_X",
          "flux_Y"]
COUNTERS = ["solver_steps", "solver_rejected_steps", "solver_rhs_evaluations", "solver_jacobians",
            "solver_lu_decompositions"]


def reference():
    from scipy.integrate import solve_ivp
    from vibtable.reference import rhs_factory
    sol = solve_ivp(rhs_factory(), (0.0, 2.0), np.zeros(12), method="DOP853", rtol=1e-13, atol=1e-16)
    return sol.y[3, -1], sol.y[1, -1]


class Fmu:
    """The extracted FMU and its model description, shared by the runs."""

    def __init__(self, path):
        from fmpy import extract, read_model_description
        self.path = str(path)
        self.md = read_model_description(self.path)
        self.dir = extract(self.path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        m = self.model()
        nominals = (ctypes.c_double * 12)()
        m.getNominalsOfContinuousStates(nominals, 12)
        m.freeInstance()
        # The FMU's own state nominals: every method gets atol = tol * nominal.
        self.nominals = np.array(list(nominals))

    def slave(self):
        from fmpy.fmi2 import FMU2Slave
        s = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir, modelIdentifier="VibrationTable",
                      instanceName="bench")
        s.instantiate()
        return s

    def model(self):
        from fmpy.fmi2 import FMU2Model
        m = FMU2Model(guid=self.md.guid, unzipDirectory=self.dir, modelIdentifier="VibrationTable",
                      instanceName="bench")
        m.instantiate()
        return m


def run_ours(fmu, tol, method):
    """One fmi2DoStep over the whole run: the stepper alone, with its own counters."""
    s = fmu.slave()
    s.setInteger([fmu.vr["solver_method"]], [method])
    s.setupExperiment(tolerance=tol, startTime=0.0, stopTime=2.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    t0 = time.perf_counter()
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=2.0)
    wall = time.perf_counter() - t0
    counts = s.getInteger([fmu.vr[c] for c in COUNTERS])
    phi2, y1 = s.getReal([fmu.vr["phi2"], fmu.vr["y1"]])
    s.terminate()
    s.freeInstance()
    return dict(zip(["steps", "rejected", "rhs", "jac", "lu"], counts), wall=wall, phi2=phi2, y1=y1)


def run_cs_fmpy(tol, step=1e-3, interpolate=False):
    from fmpy import simulate_fmu
    t0 = time.perf_counter()
    r = simulate_fmu(str(FMU), stop_time=2.0, output_interval=step, relative_tolerance=tol, output=["phi2", "y1"],
                     start_values={"interpolate_communication_points": interpolate})
    return dict(wall=time.perf_counter() - t0, phi2=r["phi2"][-1], y1=r["y1"][-1])


def run_cvode(tol, count=False):
    from fmpy import simulate_fmu
    calls = {"n": 0}

    def logger(*args):
        if "fmi2GetDerivatives" in str(args[-1] if args else ""):
            calls["n"] += 1

    t0 = time.perf_counter()
    r = simulate_fmu(str(FMU), fmi_type="ModelExchange", solver="CVode", stop_time=2.0, output_interval=1e-3,
                     relative_tolerance=tol, output=["phi2", "y1"], fmi_call_logger=logger if count else None)
    out = dict(wall=time.perf_counter() - t0, phi2=r["phi2"][-1], y1=r["y1"][-1])
    if count:
        out["rhs"] = calls["n"]
    return out


def run_scipy(fmu, tol, method):
    from scipy.integrate import solve_ivp
    m = fmu.model()
    m.setupExperiment(startTime=0.0)
    m.enterInitializationMode()
    m.exitInitializationMode()
    m.newDiscreteStates()
    m.enterContinuousTimeMode()
    x = np.zeros(12)
    dx = np.zeros(12)
    px = x.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    pdx = dx.ctypes.data_as(ctypes.POINTER(ctypes.c_double))

    def rhs(t, y):
        m.setTime(t)
        x[:] = y
        m.setContinuousStates(px, 12)
        m.getDerivatives(pdx, 12)
        return dx.copy()

    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, 2.0), np.zeros(12), method=method, rtol=tol, atol=tol * fmu.nominals)
    wall = time.perf_counter() - t0
    m.terminate()
    m.freeInstance()
    return dict(steps=len(sol.t) - 1, rhs=sol.nfev, jac=sol.njev, lu=sol.nlu, wall=wall, phi2=sol.y[3, -1],
                y1=sol.y[1, -1])


def errors(row, ref):
    row["err_phi2"] = abs(row["phi2"] - ref[0])
    row["err_y1"] = abs(row["y1"] - ref[1]) / Y1_AMPLITUDE
    row["error"] = max(row["err_phi2"], row["err_y1"])
    return row


def at_error(rows, key, target=1e-6):
    """Cost `key` at `target` error, interpolated in log-log between the bracketing runs. A method
    whose every run is more accurate than the target (CS with 1 ms steps: the steps are limited
    by the communication step) is charged its cheapest run."""
    pts = sorted((r["error"], r[key]) for r in rows if key in r and r["error"] > 0 and r[key] > 0)
    for (e1, c1), (e2, c2) in zip(pts, pts[1:]):
        if e1 <= target <= e2:
            w = (math.log(target) - math.log(e1)) / (math.log(e2) - math.log(e1))
            return math.exp(math.log(c1) + w * (math.log(c2) - math.log(c1)))
    if pts and all(e <= target for e, _ in pts):
        return min(c for _, c in pts)
    return float("nan")


def sweep_job(args):
    fmu_dir, guid, m_load_vr, m_load = args
    from fmpy.fmi2 import FMU2Slave
    s = FMU2Slave(guid=guid, unzipDirectory=fmu_dir, modelIdentifier="VibrationTable", instanceName="sweep")
    s.instantiate()
    s.setReal([m_load_vr], [m_load])
    s.setupExperiment(startTime=0.0, stopTime=2.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    for k in range(20000):
        s.doStep(currentCommunicationPoint=k * 1e-4, communicationStepSize=1e-4)
    s.terminate()
    s.freeInstance()
    return m_load


def parallel_scaling(fmu, runs=32):
    jobs = [(fmu.dir, fmu.md.guid, fmu.vr["m_load"], 10.0 * i) for i in range(runs)]
    t0 = time.perf_counter()
    for j in jobs:
        sweep_job(j)
    serial = time.perf_counter() - t0
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(2) as pool:
        pool.map(sweep_job, jobs[:2])  # start-up of the workers is not part of the sweep
        t0 = time.perf_counter()
        pool.map(sweep_job, jobs, chunksize=1)
        parallel = time.perf_counter() - t0
    return serial, parallel


def comm_step_cost():
    """Cost of a 2 s run at communication steps 1e-2 and 1e-4, through the C API (Rust importer)."""
    out = subprocess.run(["cargo", "run", "--release", "-q", "--example", "comm_step_cost"], cwd=ROOT,
                         capture_output=True, text=True, check=True)
    return out.stdout


def main():
    OUT.mkdir(exist_ok=True)
    fmu = Fmu(FMU)
    ref = reference()
    check = errors(run_ours(fmu, 1e-12, 0), ref)
    lines = [f"reference at t = 2 s (DOP853 rtol 1e-13, numpy equations): phi2 = {ref[0]:.12f} rad, "
             f"y1 = {ref[1]:.12e} m; our Rodas5P at 1e-12 differs by {check['err_phi2']:.1e} rad and "
             f"{check['err_y1']:.1e} (y1 / amplitude)"]
    results = {}
    names = {0: "Rodas5P (ours, one DoStep)", 1: "Rodas4 (ours, one DoStep)", 2: "Rodas4P (ours, one DoStep)"}
    for tol in TOLERANCES:
        for method, name in names.items():
            results.setdefault(name, []).append(errors(dict(run_ours(fmu, tol, method), tol=tol), ref))
        results.setdefault("CS via fmpy, 1 ms steps (ours)", []).append(errors(dict(run_cs_fmpy(tol), tol=tol), ref))
        results.setdefault("CS via fmpy, 1 ms, interpolating", []).append(
            errors(dict(run_cs_fmpy(tol, interpolate=True), tol=tol), ref))
        cv = run_cvode(tol)
        cv["rhs"] = run_cvode(tol, count=True)["rhs"]
        results.setdefault("fmpy CVode on our ME", []).append(errors(dict(cv, tol=tol), ref))
        for method in ("DOP853", "Radau", "LSODA"):
            results.setdefault(f"scipy {method} on our ME", []).append(errors(dict(run_scipy(fmu, tol, method), tol=tol), ref))
    header = (f"{'method':<32} {'tol':>7} {'steps':>7} {'rej':>5} {'f evals':>8} {'jac':>6} {'LU':>6} "
              f"{'wall ms':>9} {'err phi2':>9} {'err y1':>9}")
    lines += ["", header, "-" * len(header)]
    csv = ["method,tol,steps,rejected,rhs,jac,lu,wall_s,err_phi2,err_y1"]

    def fmt(v, spec):
        return format(v, spec) if v is not None else "-"

    for name, rows in results.items():
        for r in rows:
            lines.append(f"{name:<32} {r['tol']:>7.0e} {fmt(r.get('steps'), '>7')} {fmt(r.get('rejected'), '>5')} "
                         f"{fmt(r.get('rhs'), '>8')} {fmt(r.get('jac'), '>6')} {fmt(r.get('lu'), '>6')} "
                         f"{r['wall'] * 1e3:>9.2f} {r['err_phi2']:>9.1e} {r['err_y1']:>9.1e}")
            csv.append(",".join(str(x) for x in [name, r["tol"], r.get("steps", ""), r.get("rejected", ""),
                                                 r.get("rhs", ""), r.get("jac", ""), r.get("lu", ""), r["wall"],
                                                 r["err_phi2"], r["err_y1"]]))
        lines.append("")
    ours = results[names[0]]
    lines.append("At equal error 1e-6 (interpolated):")
    for name, rows in results.items():
        lines.append(f"  {name:<32} f evals {at_error(rows, 'rhs'):>9.0f}   wall {at_error(rows, 'wall') * 1e3:>8.2f} ms")
    ours_rhs = at_error(ours, "rhs")
    cvode_rhs = at_error(results["fmpy CVode on our ME"], "rhs")
    dop_rhs = at_error(results["scipy DOP853 on our ME"], "rhs")
    cs_wall = at_error(results["CS via fmpy, 1 ms steps (ours)"], "wall")
    cvode_wall = at_error(results["fmpy CVode on our ME"], "wall")
    lines += ["", "Targets:",
              f"  f evals, Rodas5P / CVode (BDF):         {ours_rhs / cvode_rhs:6.2f}  (target < 1)",
              f"  f evals, Rodas5P / DOP853:              {ours_rhs / dop_rhs:6.2f}  (target <= 2)",
              f"  wall, fmpy CVode ME / our CS in fmpy:   {cvode_wall / cs_wall:6.2f}  (target >= 5)",
              f"  wall, fmpy CVode ME / our CS in fmpy, interpolating: "
              f"{cvode_wall / at_error(results['CS via fmpy, 1 ms, interpolating'], 'wall'):6.2f}",
              f"  fmpy's own cost of a 2 s CS run with 1 ms steps (its wall minus our stepper's work at the "
              f"same tolerance 1e-3): {(results['CS via fmpy, 1 ms, interpolating'][0]['wall'] - results[names[0]][0]['wall']) * 1e3:.1f} ms"]
    serial, parallel = parallel_scaling(fmu)
    lines.append(f"  parameter sweep, 32 runs of 2 s at 1e-4 s steps: serial {serial:.2f} s, 2 processes {parallel:.2f} s: "
                 f"speed-up {serial / parallel:.2f} (target >= 1.8; {os.cpu_count()} cores)")
    lines += ["", comm_step_cost().rstrip()]
    text = "\n".join(lines)
    print(text)
    (OUT / "work_precision.txt").write_text(text + "\n")
    (OUT / "work_precision.csv").write_text("\n".join(csv) + "\n")
    plot(results, OUT.parent / "docs" / "book" / "src" / "img" / "work_precision.png")
    shutil.rmtree(fmu.dir, ignore_errors=True)


def plot(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 5.5))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (name, rows) in enumerate(results.items()):
        err = [r["error"] for r in rows]
        style = dict(marker="o" if "ours" in name or "CS" in name else "s",
                     ls="-" if "ours" in name or "CS" in name else "--", color=colors[k % len(colors)], label=name)
        if all("rhs" in r for r in rows):
            ax1.loglog([r["rhs"] for r in rows], err, **style)
        ax2.loglog([r["wall"] * 1e3 for r in rows], err, **style)
    for ax, xlabel in ((ax1, "f evaluations"), (ax2, "wall time [ms]")):
        ax.set_xlabel(xlabel)
        ax.set_ylabel("error at t = 2 s: max(|phi2| [rad], |y1| / amplitude)")
        ax.grid(alpha=0.3, which="both")
        ax.axhline(1e-6, color="k", lw=0.6, ls=":")
    ax1.legend(fontsize=7)
    ax2.legend(fontsize=7)
    ax1.set_title("work: right-hand side evaluations")
    ax2.set_title("wall time (Python drives the peers' f calls)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    main()
