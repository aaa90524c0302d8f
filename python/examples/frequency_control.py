"""Frequency control: a PI controller FMU (python/fmus/FrequencyController.py) sets the supply's
synchronous speed omega0, with the V/f voltage u_supply = min(1, omega0/314) a frequency converter
applies, so that the table's vertical acceleration amplitude reaches a target,
and holds it when a load is put on the table during the run (m_load is tunable). Writes
out/examples/frequency_control.csv and frequency_control.png.

    .venv/bin/python python/examples/frequency_control.py
"""

import numpy as np

import vibtable as vt
from vibtable import scenarios
from vibtable.plotting import EXAMPLES_OUT as OUT, plt

TARGET = 24.5  # m/s2, 2.5 g
LOAD_TIME, LOAD, STOP = 4.0, 150.0, 8.0


def amplitude_at(result, t_end, window=0.2):
    """Acceleration amplitude (first harmonic) over the window before t_end, with the mean supply
    frequency and voltage there."""
    t = result["time"]
    sel = (t > t_end - window - 1e-9) & (t <= t_end + 1e-9)
    f = vt.steady_figures(t[sel], {"phi2_dot": result["table.phi2_dot"][sel], "y1_ddot": result["table.y1_ddot"][sel]},
                          window=window)
    return (f["y1_ddot_amplitude"], vt.analysis.time_mean(t[sel], result["table.omega0"][sel]),
            vt.analysis.time_mean(t[sel], result["table.u_supply"][sel]))


def main(outdir=OUT, step=1e-3, master="fmpy"):
    runner = {"fmpy": vt.run_fmpy, "libcosim": vt.run_cosim}[master]
    r = runner(scenarios.frequency_control(target=TARGET, load_time=LOAD_TIME, load=LOAD), step, STOP)
    before, omega_before, u_before = amplitude_at(r, LOAD_TIME)
    after, omega_after, u_after = amplitude_at(r, STOP)
    print(f"{master}: target {TARGET} m/s2; before the load (t = {LOAD_TIME} s): {before:.3f} m/s2 at omega0 "
          f"{omega_before:.2f} rad/s, u_supply {u_before:.3f}; with {LOAD} kg (t = {STOP} s): {after:.3f} m/s2 at "
          f"omega0 {omega_after:.2f} rad/s, u_supply {u_after:.3f}")
    outdir.mkdir(parents=True, exist_ok=True)
    vt.write_csv(outdir / f"frequency_control_{master}.csv", r)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax1.plot(r["time"], r["table.y1_ddot"], lw=0.4, color="0.6", label="y1_ddot")
    ax1.plot(r["time"], r["controller.amplitude"], label="estimated amplitude")
    ax1.axhline(TARGET, color="k", ls=":", label="target")
    ax1.axvline(LOAD_TIME, color="r", ls="--", lw=0.8)
    ax1.set_ylabel("vertical acceleration [m/s2]"); ax1.legend(loc="lower right"); ax1.grid(alpha=0.3)
    ax2.plot(r["time"], r["table.omega0"], label="omega0 (controller)")
    ax2.plot(r["time"], r["table.phi2_dot"], label="shaft speed")
    ax2.axvline(LOAD_TIME, color="r", ls="--", lw=0.8, label=f"{LOAD:g} kg load")
    ax2.set_xlabel("t [s]"); ax2.set_ylabel("[rad/s]"); ax2.legend(loc="lower left"); ax2.grid(alpha=0.3)
    ax3 = ax2.twinx()
    ax3.plot(r["time"], r["table.u_supply"], color="tab:green", lw=0.8, label="u_supply (V/f)")
    ax3.set_ylabel("u_supply"); ax3.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(outdir / f"frequency_control_{master}.png", dpi=110)
    return {"before": before, "after": after, "omega_before": omega_before, "omega_after": omega_after,
            "u_before": u_before, "u_after": u_after}


if __name__ == "__main__":
    for m in ("fmpy", "libcosim"):
        main(master=m)
