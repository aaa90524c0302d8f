"""Pictures of the start-up: the transient like the paper's Figure 4 (the five coordinates and the
shaft speed over 2 s) and the steady orbit of the table (x1 against y1 over the last 0.1 s).
Writes docs/book/src/img/startup.png and orbit.png (the book's pictures, also on the README).

    .venv/bin/python python/examples/pictures.py
"""

import pathlib

import numpy as np
from fmpy import simulate_fmu

import vibtable as vt
from vibtable.plotting import plt

IMG = vt.ROOT / "docs" / "book" / "src" / "img"


def main(outdir=IMG):
    outdir = pathlib.Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    r = simulate_fmu(str(vt.TABLE_FMU), stop_time=2.0, output_interval=2e-4,
                     output=["x1", "y1", "phi1", "phi2", "phi3", "phi2_dot"])
    t = r["time"]
    panels = [("x1", 1e3, "x1 [mm]"), ("y1", 1e3, "y1 [mm]"), ("phi1", 1e4, "phi1 [1e-4 rad]"),
              ("phi2", 1.0, "phi2 [rad]"), ("phi3", 1e3, "phi3 [1e-3 rad]"), ("phi2_dot", 1.0, "phi2' [rad/s]")]
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 11), sharex=True)
    for ax, (name, scale, label) in zip(axes, panels):
        ax.plot(t, r[name] * scale, lw=0.6)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("Start-up from rest, default parameters (cf. the paper's Figure 4)")
    fig.tight_layout()
    fig.savefig(outdir / "startup.png", dpi=100)
    sel = t >= 1.9
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot(r["x1"][sel] * 1e3, r["y1"][sel] * 1e3, lw=0.8)
    ax.set_xlabel("x1 [mm]"); ax.set_ylabel("y1 [mm]"); ax.set_aspect("equal"); ax.grid(alpha=0.3)
    ax.set_title("Steady orbit of the table (last 0.1 s)")
    fig.tight_layout()
    fig.savefig(outdir / "orbit.png", dpi=100)
    x_amp = (np.max(r["x1"][sel]) - np.min(r["x1"][sel])) / 2
    y_amp = (np.max(r["y1"][sel]) - np.min(r["y1"][sel])) / 2
    print(f"wrote {outdir / 'startup.png'} and {outdir / 'orbit.png'}; orbit half-widths x1 {x_amp * 1e3:.4f} mm, "
          f"y1 {y_amp * 1e3:.4f} mm")
    return x_amp, y_amp


if __name__ == "__main__":
    main()
