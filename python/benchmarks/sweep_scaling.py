"""Scaling of vibtable.sweep: runs per second in a bare loop (no Dask, this process), on 1 and on
2 Dask worker processes (a local cluster of single-threaded worker processes, as on a real
cluster), and the overhead per task (1 worker with one run per task against the bare loop, the
same runs), which is why the sweep batches runs into tasks by default. Each configuration best of 3; prints the figures and writes benchmarks/sweep_scaling.txt.

    .venv/bin/python python/benchmarks/sweep_scaling.py [--points N]
"""

import argparse
import os

import numpy as np

import vibtable as vt

OUTPUTS = ["shaft_speed", "y1_amplitude", "overload"]


def points(n):
    omegas = np.linspace(220.0, 340.0, max(1, n // 6))
    return [{"omega0": float(o), "u_supply": min(1.0, o / 314.0), "eps": float(e)}
            for o in omegas for e in np.linspace(0.6e-3, 1.6e-3, 6)][:n]


def main(n=120, repeats=3):
    from dask.distributed import Client, LocalCluster

    pts = points(n)
    bare = min(vt.run_locally(vt.TABLE_FMU, pts, OUTPUTS)[1] for _ in range(repeats))
    walls, reference = {}, vt.run_locally(vt.TABLE_FMU, pts, OUTPUTS)[0]
    for workers, batch in [(1, 1), (1, None), (2, None)]:
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
                Client(cluster) as client:
            runs = [vt.sweep(vt.TABLE_FMU, pts, OUTPUTS, client=client, progress=False, batch=batch)
                    for _ in range(repeats)]
        for table in runs:
            assert np.array_equal(table[OUTPUTS].to_numpy(), reference[OUTPUTS].to_numpy())
        walls[workers, batch] = min(t.attrs["wall_time"] for t in runs)
    one, two, single = walls[1, None], walls[2, None], walls[1, 1]
    lines = [
        f"{len(pts)} start-ups of 2 s (tolerance 1e-6, 400 samples each), best of {repeats}, {os.cpu_count()} cores:",
        f"  bare loop, this process:              {len(pts) / bare:7.1f} runs/s  ({bare:.3f} s)",
        f"  Dask, 1 worker, one run per task:     {len(pts) / single:7.1f} runs/s  ({single:.3f} s)",
        f"  Dask, 1 worker (runs batched):        {len(pts) / one:7.1f} runs/s  ({one:.3f} s)",
        f"  Dask, 2 workers (runs batched):       {len(pts) / two:7.1f} runs/s  ({two:.3f} s)",
        f"  2 workers / 1 worker: {one / two:.2f} x",
        f"  overhead per Dask task (one run per task against the bare loop): {1e3 * (single - bare) / len(pts):.2f} ms "
        f"against {1e3 * bare / len(pts):.2f} ms per run; batched: {1e3 * (one - bare) / len(pts):+.2f} ms per run",
        "  results: equal to the bare loop's, bit for bit",
    ]
    text = "\n".join(lines)
    print(text)
    (vt.ROOT / "benchmarks" / "sweep_scaling.txt").write_text(text + "\n")
    return walls, bare


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--points", type=int, default=120)
    main(p.parse_args().points)
