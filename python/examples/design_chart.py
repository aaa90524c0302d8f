"""Design chart: steady vertical amplitude and overload of the table against the supply
frequency (omega0) and the eccentricity (eps), from a parameter sweep of a few hundred 2 s
start-ups on a V/f frequency converter (u_supply = omega0/314 below the rated 50 Hz, 1 above:
field weakening). Runs on Dask: an embedded local cluster with one worker process per core by default,
or a real cluster with --scheduler tcp://host:8786, through `vibtable.sweep` (the FMU travels to
the workers as bytes and the vibtable package as a zip, so they need no shared file system and no
checkout of the project, only fmpy, numpy and dask). Shows progress, prints the throughput, writes
out/examples/design_chart.csv and .png.

    .venv/bin/python python/examples/design_chart.py [--scheduler ADDRESS] [--quick] [--outdir DIR]
"""

import argparse
import contextlib
import os
import pathlib

import numpy as np

import vibtable as vt
from vibtable.plotting import EXAMPLES_OUT as OUT, plt

OMEGA_NOM = 314.0  # the motor's rated synchronous speed (the FMU's omega_nom)
FIGURES = ["shaft_speed", "y1_amplitude", "overload"]


def v_over_f(omega0):
    """The converter's voltage: rated flux up to the rated frequency, its voltage limit above."""
    return min(1.0, omega0 / OMEGA_NOM)


def grid(quick=False):
    omegas = sorted(set(np.round(np.linspace(200.0, 340.0, 6 if quick else 20), 6)) | {314.0})
    epss = np.linspace(0.5e-3, 2.0e-3, 4 if quick else 16)
    return [{"omega0": float(o), "u_supply": v_over_f(o), "eps": float(e)} for o in omegas for e in epss]


def main(scheduler=None, quick=False, outdir=OUT):
    from dask.distributed import Client, LocalCluster
    if scheduler:
        client, cluster = Client(scheduler), None
    else:
        cluster = LocalCluster(n_workers=os.cpu_count(), threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        points = grid(quick)
        workers = len(client.scheduler_info()["workers"])
        print(f"sweep: {len(points)} runs on {workers} Dask workers ({'cluster ' + scheduler if scheduler else 'local cluster'})")
        table = vt.sweep(vt.TABLE_FMU, points, FIGURES, client=client, progress=True)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    wall, throughput = table.attrs["wall_time"], table.attrs["throughput"]
    rows = sorted(tuple(float(r[k]) for k in ["omega0", "eps"] + FIGURES) for _, r in table.iterrows())
    print(f"throughput: {throughput:.1f} runs/s ({wall:.2f} s for {len(rows)} start-ups of 2 s simulated time)")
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
    from vibtable.book import book_output
    # The default run is the manual's.
    default = not (args.quick or args.scheduler)
    with book_output("design_chart") if default else contextlib.nullcontext():
        main(args.scheduler, args.quick, pathlib.Path(args.outdir))
