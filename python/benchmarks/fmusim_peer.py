"""The FMU against CVODE in a host nobody here wrote: the Reference FMUs' fmusim (v0.0.39, CVODE
7.3), built from source by ../shared/tools/build_fmusim.sh (issue 21).

100 s of operation, output every 0.01 s. Error of a run = largest deviation of y1 over the output
grid from a reference run (the FMU's Rodas5P at tolerance 1e-11), relative to y1's amplitude.
CPU time = user + system time of the fmusim process (best of REPEATS). Peers:
- our Co-Simulation (the FMU's own stepper: solver_method 0 = Rodas5P, 3 = auto; auto also with
  interpolate_communication_points = true, natural steps and answers from the dense output) at
  tolerances 1e-5 ... 1e-8;
- fmusim's CVODE on our Model Exchange interface at tolerances 1e-5 ... 1e-12.
At equal error, CVODE's CPU time is interpolated (log-log, between the two CVODE runs whose
errors bracket ours) and the ratio CVODE time / our time printed. Beside it, the fixed cost of a
run (fmusim's start, unpacking the archive, instantiation, initialization and a 0.01 s run), which
every run pays alike: no ratio can exceed CVODE's time over it. The default run (100 s) writes
its output to benchmarks/fmusim_peer.txt and its work-precision diagram (error against CPU time)
to docs/book/src/img/fmusim_work_precision.png, both of which the manual shows.

    FMUSIM=~/.cache/fmitools/bin/fmusim .venv/bin/python python/benchmarks/fmusim_peer.py [STOP]
"""

import math
import os
import pathlib
import resource
import subprocess
import sys
import tempfile

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU = ROOT / "out" / "VibrationTable.fmu"
FMUSIM = os.environ.get("FMUSIM", str(pathlib.Path.home() / ".cache" / "fmitools" / "bin" / "fmusim"))
REPEATS = 5


def run(interface, tolerance, stop, method=None, solver="cvode", interpolate=False):
    """(time, y1) on the output grid, best CPU seconds."""
    best = math.inf
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "out.csv"
        args = [FMUSIM, "--interface-type", interface, "--tolerance", f"{tolerance:g}", "--stop-time", str(stop),
                "--output-interval", "0.01", "--output-variable", "y1", "--output-file", str(out)]
        if interface == "me":
            args += ["--solver", solver]
        if method is not None:
            args += ["--start-value", "solver_method", str(method)]
        if interpolate:
            args += ["--start-value", "interpolate_communication_points", "true"]
        for _ in range(REPEATS):
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            subprocess.run(args + [str(FMU)], check=True, capture_output=True)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            best = min(best, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime))
        data = np.genfromtxt(out, delimiter=",", names=True)
    return data["time"], data["y1"], best


def main():
    stop = float(sys.argv[1]) if len(sys.argv) > 1 else 100.0
    if not pathlib.Path(FMUSIM).exists():
        sys.exit(f"fmusim not found at {FMUSIM}: build it with ../shared/tools/build_fmusim.sh (see its header)")
    lines = []

    def say(text):
        print(text)
        lines.append(text)

    t_ref, y_ref, _ = run("cs", 1e-11, stop, method=0)
    amplitude = np.abs(y_ref).max()

    def error(t, y):
        assert len(t) == len(t_ref) and np.allclose(t, t_ref), "output grids differ"
        return np.abs(y - y_ref).max() / amplitude

    cvode = []
    for tol in (1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12):
        t, y, cpu = run("me", tol, stop)
        cvode.append((error(t, y), cpu, tol))
    # (run, tolerance, error, CPU s) of every run, for the diagram.
    points = [("CVODE (fmusim) on our ME", tol, e, cpu) for e, cpu, tol in cvode]
    fixed = min(run("cs", 1e-6, 0.01, method=m)[2] for m in (0, 3))
    say(f"fmusim {stop:g} s, output 0.01 s; error = max |y1 - y1_ref| / max |y1_ref| (ref: Rodas5P at 1e-11)")
    say(f"{'run':34} {'tolerance':>9} {'error':>9} {'CPU s':>8} {'CVODE s at equal error':>24} {'ratio':>7} {'ceiling':>8}")
    for e, cpu, tol in cvode:
        say(f"{'CVODE (fmusim) on our ME':34} {tol:9.0e} {e:9.2e} {cpu:8.3f}")

    # CVODE's work-precision front: the runs that no other run beats in both error and time (below
    # about 4e-7 a tighter tolerance makes CVODE slower, not more accurate here, so the tightest
    # runs are off the front). At an error between two runs of the front, CVODE's time is
    # interpolated; below the front's smallest error no CVODE run reaches it.
    front = [r for r in cvode if not any(o[0] <= r[0] and o[1] < r[1] for o in cvode)]
    best = min(front)

    def cvode_cpu_at(e):
        pts = sorted(front)
        for (e0, c0, _), (e1, c1, _) in zip(pts, pts[1:]):
            if e0 <= e <= e1 and e0 > 0:
                w = (math.log(e) - math.log(e0)) / (math.log(e1) - math.log(e0))
                return math.exp(math.log(c0) + w * (math.log(c1) - math.log(c0)))
        return None

    for method, interpolate, name in ((0, False, "our CS, Rodas5P (default)"), (3, False, "our CS, auto (DOP853/Rodas5P)"),
                                      (3, True, "our CS, auto, interpolating")):
        for tol in (1e-5, 1e-6, 1e-7, 1e-8):
            t, y, cpu = run("cs", tol, stop, method=method, interpolate=interpolate)
            e = error(t, y)
            points.append((name, tol, e, cpu))
            peer = cvode_cpu_at(e)
            ratio = f"{peer / cpu:7.2f}" if peer else "      -"
            ceiling = f"{peer / fixed:8.1f}" if peer else "       -"
            if peer:
                peer_text = f"{peer:24.3f}"
            elif e < best[0]:
                peer_text = f"{'none: below every run':>24}"
            else:
                peer_text = f"{'outside CVODE runs':>24}"
            say(f"{name:34} {tol:9.0e} {e:9.2e} {cpu:8.3f} {peer_text} {ratio} {ceiling}")
    tighter = [r for r in cvode if r[2] < best[2]]
    say(f"CVODE's smallest error at any tolerance: {best[0]:.2e} (at {best[2]:.0e})"
        + (f"; tighter tolerances, to {min(r[2] for r in tighter):.0e}, err {min(r[0] for r in tighter):.2e}"
           f"-{max(r[0] for r in tighter):.2e} in {min(r[1] for r in tighter):.3f}-{max(r[1] for r in tighter):.3f} s"
           if tighter else ""))
    say(f"fixed cost of a run (fmusim's start, the {FMU.stat().st_size / 1e6:.1f} MB archive unpacked, instantiation, "
        f"0.01 s simulated): {fixed:.3f} s CPU;")
    say("  every run above pays it, so no ratio can reach its ceiling: CVODE's time at equal error / the fixed cost")
    say(f"(fmusim with CVODE built by ../shared/tools/build_fmusim.sh; {os.cpu_count()} cores; best of {REPEATS} per run)")
    if len(sys.argv) == 1:
        out = ROOT / "benchmarks" / "fmusim_peer.txt"
        out.write_text("\n".join(lines) + "\n")
        print(f"wrote {out}")
        plot(points, stop, fixed, ROOT / "docs" / "book" / "src" / "img" / "fmusim_work_precision.png")


def plot(points, stop, fixed, out):
    """Error against CPU time of every run, one line per solver, each point labelled by its
    tolerance; the fixed cost of a run as a vertical line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    styles = {"CVODE (fmusim) on our ME": "s--", "our CS, Rodas5P (default)": "o-",
              "our CS, auto (DOP853/Rodas5P)": "^-", "our CS, auto, interpolating": "v:"}
    for name, style in styles.items():
        pts = [(cpu, e, tol) for n, tol, e, cpu in points if n == name]
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], style, label=name)
        for cpu, e, tol in pts:
            ax.annotate(f"{tol:.0e}", (cpu, e), fontsize=6, alpha=0.6, xytext=(3, 3), textcoords="offset points")
    ax.axvline(fixed, color="k", lw=0.6, ls=":", label=f"fixed cost of a run ({fixed:.3f} s)")
    ax.set_xlabel("CPU time of the fmusim run [s] (best of 5)")
    ax.set_ylabel("largest error of y1 on the 0.01 s grid / amplitude")
    ax.set_title(f"fmusim, {stop:g} s of operation: lower left is better")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
