"""Calibration benchmark (issue 32): vibtable.calibrate against estim8 0.1.6 on the same FMU, the
same synthetic experiments and the same parameters.

    .venv/bin/python python/benchmarks/calibration.py [--seeds 20] [--no-estim8]

The problem: cy, muy and eps of the table from a 2 s run-up from rest sampled at 1 kHz (y1_ddot,
x1_ddot, phi1_ddot, phi2_dot) with 2 % Gaussian noise of each column's RMS; the truth cy =
24,000 N/m, muy = 14,000 N.s/m, eps = 1.1 mm; the start at the FMU's values (22,500, 15,000,
1 mm); bounds 0.5 to 1.5 times the start for both tools. vibtable.calibrate fits `--seeds`
records (noise seeds 0, 1, ...) on an embedded local cluster of one worker per core (its start
timed apart): the wall time and FMU runs of each fit, the largest error of each estimate, how
often its 95 % interval holds the truth, how often cy is flagged. estim8 (in .venv-estim8, made
by scripts/setup_estim8.sh; python/benchmarks/estim8_peer.py is its adapter) fits the record of
seed 0 by its global method (differential evolution, 2 jobs) and its default local one
(L-BFGS-B): wall time, runs, errors; then its 95 % intervals by its profile likelihood. Then the run-up with a 4 s coast-down after switch-off,
fitted together (`--together` pairs of records): what determines cy. Writes benchmarks/calibration.txt and
docs/book/src/img/calibration.png.
"""

import argparse
import json
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))

from vibtable import calibrate  # noqa: E402
from vibtable.calibrate import Experiment  # noqa: E402

FMU = ROOT / "out" / "VibrationTable.fmu"
TRUTH = {"cy": 24000.0, "muy": 14000.0, "eps": 1.1e-3}
START = {"cy": 22500.0, "muy": 15000.0, "eps": 1.0e-3}
BOUNDS = {p: (0.5 * v, 1.5 * v) for p, v in START.items()}
COLUMNS = ["y1_ddot", "x1_ddot", "phi1_ddot", "phi2_dot"]
OUT = ROOT / "benchmarks" / "calibration.txt"
PICTURE = ROOT / "docs" / "book" / "src" / "img" / "calibration.png"


def ours(seeds, client):
    rows = []
    for seed in range(seeds):
        record, sigma = calibrate.synthetic_record(FMU, TRUTH, COLUMNS, seed=seed)
        r = calibrate.fit(FMU, [Experiment(record, sigma=sigma, name=f"seed {seed}")], list(TRUTH), bounds=BOUNDS,
                          client=client)
        rows.append(r)
    return rows


def estim8(method, max_iter, jobs, d, profile=False):
    record, sigma = calibrate.synthetic_record(FMU, TRUTH, COLUMNS, seed=0)
    record.to_csv(d / "record.csv", index=False)
    (d / "sigma.json").write_text(json.dumps(sigma))
    python = ROOT / ".venv-estim8" / "bin" / "python"
    out = d / f"{method}.json"
    subprocess.run([str(python), str(ROOT / "python" / "benchmarks" / "estim8_peer.py"), str(d / "record.csv"),
                    str(d / "sigma.json"), str(out), "--fmu", str(FMU), "--method", method, "--max-iter",
                    str(max_iter), "--jobs", str(jobs), "--bounds", "0.5,1.5"] + (["--profile"] if profile else []),
                   check=True, cwd=ROOT,
                   env={"ESTIM8_PEER_COUNTER": str(d / f"{method}.runs"), "PATH": "/usr/bin:/bin"},
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return json.loads(out.read_text())


def difference_check(result):
    """Forward differences (the fit's, relative step FD_STEP) against central ones (twice the runs)
    at the fit's optimum: how far apart the standard errors they give are."""
    record, sigma = calibrate.synthetic_record(FMU, TRUTH, COLUMNS, seed=0)
    experiment = Experiment(record, sigma=sigma)
    plan, problem = calibrate._plan(experiment), calibrate._Problem([experiment])
    fmu = FMU.read_bytes()
    names = list(TRUTH)

    def residuals(values):
        return problem.residuals([calibrate.simulate(fmu, plan, values)])

    base = dict(result.estimate)
    r0 = residuals(base)
    forward, central = [], []
    for p in names:
        h = calibrate.FD_STEP * base[p]
        up, down = residuals({**base, p: base[p] + h}), residuals({**base, p: base[p] - h})
        forward.append((up - r0) / h)
        central.append((up - down) / (2 * h))
    se = [np.sqrt(np.diag(np.linalg.inv(np.column_stack(J).T @ np.column_stack(J)))) for J in (forward, central)]
    return max(abs(se[0] / se[1] - 1))


def relative_errors(estimates):
    return {p: estimates[p] / TRUTH[p] - 1 for p in TRUTH}


def picture(results, together):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(11, 3.3))
    for ax, p in zip(axes, TRUTH):
        est = np.array([r.estimate[p] for r in results]) / TRUTH[p]
        half = np.array([calibrate.Z95 * r.std_error[p] for r in results]) / TRUTH[p]
        seeds = np.arange(len(results))
        ax.errorbar(seeds, est, yerr=half, fmt="o", ms=3, color="C0", lw=0.8, label="run-up: estimate, 95 %")
        x = len(results) + 1 + np.arange(len(together))
        ax.errorbar(x, [r.estimate[p] / TRUTH[p] for r in together],
                    yerr=[calibrate.Z95 * r.std_error[p] / TRUTH[p] for r in together], fmt="s", ms=3, color="C2",
                    lw=0.8, label="run-up + coast-down")
        ax.axhline(1.0, color="0.3", lw=0.8)
        ax.set_title(p, fontsize=10)
        ax.set_xlabel("fit (noise seed)")
    axes[0].set_ylabel("estimate / truth")
    axes[0].legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    fig.savefig(PICTURE, dpi=100)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--together", type=int, default=5, help="run-up + coast-down fits (seeds 100, 101, ...)")
    ap.add_argument("--no-estim8", action="store_true")
    args = ap.parse_args()
    from dask.distributed import Client, LocalCluster

    t0 = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cluster)
    cluster_start = time.perf_counter() - t0
    try:
        results = ours(args.seeds, client)
        together = []
        for k in range(args.together):
            schedule = [(2.0, {"u_supply": 0.0})]
            record, s1 = calibrate.synthetic_record(FMU, TRUTH, COLUMNS, seed=100 + 2 * k)
            coast, s2 = calibrate.synthetic_record(FMU, TRUTH, COLUMNS, stop=6.0, start=2.001, seed=101 + 2 * k,
                                                   schedule=schedule)
            experiments = [Experiment(record, sigma=s1, name="run-up"),
                           Experiment(coast, sigma=s2, schedule=schedule, name="coast-down")]
            together.append(calibrate.fit(FMU, experiments, list(TRUTH), bounds=BOUNDS, client=client))
    finally:
        client.close()
        cluster.close()
    peers = []
    if not args.no_estim8:
        with tempfile.TemporaryDirectory() as d:
            peers = [estim8("de", 30, 2, pathlib.Path(d), profile=True), estim8("local", 100, 1, pathlib.Path(d))]

    lines = [f"vibtable.calibrate against estim8 0.1.6: cy, muy, eps from a 2 s run-up at 1 kHz, 2 % noise "
             f"({time.strftime('%Y-%m-%d')}, 2 cores)", ""]
    times = np.array([r.seconds for r in results])
    runs = np.array([r.runs for r in results])
    lines.append(f"vibtable.calibrate, {len(results)} noise seeds (local cluster of 2 workers, its start "
                 f"{cluster_start:.1f} s apart):")
    lines.append(f"  wall time per fit   median {np.median(times):.2f} s, largest {times.max():.2f} s")
    lines.append(f"  FMU runs per fit    median {np.median(runs):.0f}, largest {runs.max()}")
    for p in TRUTH:
        err = np.array([abs(relative_errors(r.estimate)[p]) for r in results])
        se = np.array([r.std_error[p] / TRUTH[p] for r in results])
        inside = sum(r.interval[p][0] <= TRUTH[p] <= r.interval[p][1] for r in results)
        flagged = sum(any(w.startswith(f"{p} is not determined") for w in r.warnings) for r in results)
        lines.append(f"  {p:<4} error median {100 * np.median(err):.3f} %, largest {100 * err.max():.3f} %; "
                     f"std error {100 * np.median(se):.3f} %; 95 % interval holds the truth in {inside}/{len(results)}; "
                     f"flagged as undetermined in {flagged}/{len(results)}")
    lines.append(f"  sensitivities: forward differences ({len(TRUTH)} runs per Jacobian) give standard errors within "
                 f"{100 * difference_check(results[0]):.2f} % of central ones ({2 * len(TRUTH)} runs)")
    lines.append("")
    lines.append("the record of seed 0, both tools (bounds 0.5-1.5 x start for both):")
    lines.append(f"  {'tool':<36} {'wall s':>7} {'runs':>6} {'cy err %':>9} {'muy err %':>10} {'eps err %':>10}  interval")
    r0 = results[0]
    e0 = relative_errors(r0.estimate)
    lines.append(f"  {'vibtable.calibrate (trf, Dask x 2)':<36} {r0.seconds:>7.2f} {r0.runs:>6} {100 * e0['cy']:>9.3f} "
                 f"{100 * e0['muy']:>10.4f} {100 * e0['eps']:>10.4f}  from J at the optimum (no extra runs)")
    for peer in peers:
        e = relative_errors(peer["estimates"])
        name = {"de": "estim8 differential evolution, 2 jobs", "local": "estim8 local (L-BFGS-B)"}[peer["method"]]
        lines.append(f"  {name:<36} {peer['seconds']:>7.2f} {peer['runs']:>6} {100 * e['cy']:>9.3f} "
                     f"{100 * e['muy']:>10.4f} {100 * e['eps']:>10.4f}  none (profile likelihood or MC: more runs)")
    for peer in peers:
        if "intervals" in peer:
            shown = "; ".join(f"{p} {'[%.6g, %.6g] %s' % (*v, 'holds the truth' if v[0] <= TRUTH[p] <= v[1] else 'misses the truth') if isinstance(v, list) else 'none (its interval routine: ' + v + ')'}"
                              for p, v in peer["intervals"].items())
            lines.append(f"  estim8's 95 % intervals, its profile likelihood from the DE estimate (its defaults: steps of 2 %, "
                         f"local re-optimization): {peer['profile_runs']} more runs, {peer['profile_seconds']:.1f} s; {shown}")
    for peer in peers:
        if peer["method"] == "de":
            lines.append(f"  speed-up against estim8's global method: {peer['seconds'] / r0.seconds:.1f} x wall time, "
                         f"{peer['runs'] / r0.runs:.1f} x runs")
    lines.append("")
    lines.append(f"run-up and a 4 s coast-down after switch-off, fitted together ({len(together)} pairs of records, "
                 "seeds 100, 101, ...):")
    for p in TRUTH:
        err = np.array([abs(relative_errors(r.estimate)[p]) for r in together])
        se = np.array([r.std_error[p] / TRUTH[p] for r in together])
        inside = sum(r.interval[p][0] <= TRUTH[p] <= r.interval[p][1] for r in together)
        lines.append(f"  {p:<4} error median {100 * np.median(err):.3f} %, largest {100 * err.max():.3f} %; std error "
                     f"{100 * np.median(se):.3f} %; 95 % interval holds the truth in {inside}/{len(together)}")
    flagged = sum(any(w.startswith("cy is not determined") for w in r.warnings) for r in together)
    lines.append(f"  median {np.median([r.runs for r in together]):.0f} runs and "
                 f"{np.median([r.seconds for r in together]):.2f} s per fit; cy flagged in {flagged}/{len(together)}")
    text = "\n".join(lines) + "\n"
    OUT.write_text(text)
    print(text)
    picture(results, together)
    print(f"wrote {OUT} and {PICTURE}")


if __name__ == "__main__":
    main()
