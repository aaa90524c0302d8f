"""Design chart: steady vertical amplitude and overload of the table against the supply
frequency (omega0) and the eccentricity (eps), from a parameter sweep of a few hundred 2 s
start-ups on a V/f frequency converter (u_supply = omega0/314 below the rated 50 Hz, 1 above:
field weakening). Runs on Dask: an embedded local cluster with one worker process per core by default,
or a real cluster with --scheduler tcp://host:8786 (the FMU travels to the workers as bytes, so
they need no shared file system, only fmpy). Shows progress, prints the throughput, writes
out/examples/design_chart.csv and .png.

    .venv/bin/python python/examples/design_chart.py [--scheduler ADDRESS] [--quick] [--outdir DIR]
"""

import argparse
import hashlib
import os
import pathlib
import tempfile
import time
import zipfile

import numpy as np

from _common import OUT, plt, vc

G = 9.81
OMEGA_NOM = 314.0  # the motor's rated synchronous speed (the FMU's omega_nom)


def v_over_f(omega0):
    """The converter's voltage: rated flux up to the rated frequency, its voltage limit above."""
    return min(1.0, omega0 / OMEGA_NOM)


def run_point(fmu_bytes, omega0, eps):
    """One start-up on a worker: steady shaft speed, y1 amplitude and overload."""
    from dask.distributed import get_worker
    from fmpy import read_model_description
    from fmpy.fmi2 import FMU2Slave
    # The extracted FMU is cached on the worker object: it outlives the tasks, however the task
    # function travels (by reference from an importable module, or by value from a script).
    try:
        worker = get_worker()
    except ValueError:  # called outside a worker (tests, debugging)
        worker = run_point
    if not hasattr(worker, "vibtable_fmus"):
        worker.vibtable_fmus = {}
    _EXTRACTED = worker.vibtable_fmus
    key = hashlib.sha1(fmu_bytes).hexdigest()
    if key not in _EXTRACTED:  # once per worker process
        d = tempfile.mkdtemp(prefix="vibtable-")
        path = os.path.join(d, "VibrationTable.fmu")
        with open(path, "wb") as f:
            f.write(fmu_bytes)
        zipfile.ZipFile(path).extractall(d)
        md = read_model_description(path)
        _EXTRACTED[key] = (d, md.guid, {v.name: v.valueReference for v in md.modelVariables})
    d, guid, vr = _EXTRACTED[key]
    s = FMU2Slave(guid=guid, unzipDirectory=d, modelIdentifier="VibrationTable", instanceName="sweep")
    s.instantiate()
    s.setReal([vr["omega0"], vr["u_supply"], vr["eps"]], [omega0, v_over_f(omega0), eps])
    s.setBoolean([vr["interpolate_communication_points"]], [True])
    s.setupExperiment(startTime=0.0, stopTime=2.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1.8)
    t, y1, w = [], [], []
    for k in range(400):
        s.doStep(currentCommunicationPoint=1.8 + k * 5e-4, communicationStepSize=5e-4)
        a, b = s.getReal([vr["y1"], vr["phi2_dot"]])
        t.append(1.8 + (k + 1) * 5e-4), y1.append(a), w.append(b)
    s.terminate()
    s.freeInstance()
    speed = float(np.mean(w))
    amp = vc.harmonic_amplitude(np.array(t), np.array(y1), speed)
    return omega0, eps, speed, amp, amp * speed ** 2 / G


def grid(quick=False):
    omegas = sorted(set(np.round(np.linspace(200.0, 340.0, 6 if quick else 20), 6)) | {314.0})
    epss = np.linspace(0.5e-3, 2.0e-3, 4 if quick else 16)
    return [(o, e) for o in omegas for e in epss]


def main(scheduler=None, quick=False, outdir=OUT):
    from dask.distributed import Client, LocalCluster, as_completed
    if scheduler:
        client, cluster = Client(scheduler), None
    else:
        cluster = LocalCluster(n_workers=os.cpu_count(), threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        workers = len(client.scheduler_info()["workers"])
        fmu_bytes = client.scatter(vc.TABLE_FMU.read_bytes(), broadcast=True)
        points = grid(quick)
        print(f"sweep: {len(points)} runs on {workers} Dask workers ({'cluster ' + scheduler if scheduler else 'local cluster'})")
        # Warm-up: every worker imports fmpy and extracts the FMU once, outside the timing.
        client.run(run_point, vc.TABLE_FMU.read_bytes(), 314.0, 1e-3)
        t0 = time.perf_counter()
        futures = [client.submit(run_point, fmu_bytes, o, e, pure=False) for o, e in points]
        rows = []
        for k, fut in enumerate(as_completed(futures), 1):
            rows.append(fut.result())
            if k % max(1, len(points) // 10) == 0 or k == len(points):
                print(f"  {k}/{len(points)} runs done ({100 * k / len(points):.0f} %)", flush=True)
        wall = time.perf_counter() - t0
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    throughput = len(rows) / wall
    print(f"throughput: {throughput:.1f} runs/s ({wall:.2f} s for {len(rows)} start-ups of 2 s simulated time)")
    rows.sort()
    outdir.mkdir(parents=True, exist_ok=True)
    with open(outdir / "design_chart.csv", "w") as f:
        f.write("omega0,eps,shaft_speed,y1_amplitude,overload\n")
        for r in rows:
            f.write(",".join(f"{x:.8g}" for x in r) + "\n")
    omegas = sorted({r[0] for r in rows})
    epss = sorted({r[1] for r in rows})
    amp = np.array([[next(r[3] for r in rows if r[0] == o and r[1] == e) for o in omegas] for e in epss])
    over = np.array([[next(r[4] for r in rows if r[0] == o and r[1] == e) for o in omegas] for e in epss])
    freq = np.array(omegas) / (2 * np.pi)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.8))
    c1 = ax1.contourf(freq, np.array(epss) * 1e3, amp * 1e3, levels=15)
    fig.colorbar(c1, ax=ax1, label="y1 amplitude [mm]")
    c2 = ax2.contourf(freq, np.array(epss) * 1e3, over, levels=15, cmap="magma")
    fig.colorbar(c2, ax=ax2, label="overload y1 Omega^2 / g")
    ax2.contour(freq, np.array(epss) * 1e3, over, levels=[1, 2, 3, 4, 5], colors="w", linewidths=0.8)
    for ax in (ax1, ax2):
        ax.set_xlabel("supply frequency omega0 / 2 pi [Hz]")
        ax.set_ylabel("eccentricity eps [mm]")
        ax.plot(314 / (2 * np.pi), 1.0, "w*", ms=10)
    fig.suptitle(f"Design chart: {len(rows)} start-ups on {workers} Dask workers ({throughput:.1f} runs/s)")
    fig.tight_layout()
    fig.savefig(outdir / "design_chart.png", dpi=100)
    return {"rows": rows, "throughput": throughput, "workers": workers}


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scheduler", help="address of a Dask scheduler (default: an embedded local cluster)")
    p.add_argument("--quick", action="store_true", help="a 28-point grid instead of 336")
    p.add_argument("--outdir", default=str(OUT), help="where to write the CSV and PNG (default out/examples)")
    args = p.parse_args()
    main(args.scheduler, args.quick, pathlib.Path(args.outdir))
