"""Frequency control of the vibration: the FrequencyConverter FMU (a V/f converter with a PI speed
controller, ramp limit and anti-windup) feeds the InductionMotorDrive FMU, which drives the table
in `external_torque` mode (the drive package's plant, out/VibrationTablePlant-drive.ssp).

- `main`: speed control. The setpoint is the shaft speed that gives the table a vertical
  acceleration amplitude of 2.5 g (above resonance the amplitude of y1 hardly changes with
  speed, so the acceleration grows as Omega^2: 2.96 g at 300.19 rad/s, model-notes section 5).
  At 4 s a load of 150 kg is put on the table (m_load is tunable): the converter holds the
  speed, and the heavier table vibrates less.
- `amplitude`: the AmplitudeController FMU closes the outer loop on the table's acceleration
  and sets the converter's setpoint: it reaches the 2.5 g and restores them after the load by
  running the shaft faster.

Writes out/examples/frequency_control_<master>.csv and .png, amplitude_control_<master>.csv.

    .venv/bin/python python/examples/frequency_control.py
"""

import numpy as np

import vibtable as vt
from vibtable import scenarios
from vibtable.plotting import EXAMPLES_OUT as OUT, plt

TARGET = 24.5  # m/s2, 2.5 g
# Omega^2 scaling from the paper's machine (model-notes 5): 2.96 g at 300.19 rad/s.
SETPOINT = 300.19 * np.sqrt(TARGET / (2.962 * 9.81))
LOAD_TIME, LOAD, STOP = 4.0, 150.0, 8.0


def figures_at(result, t_end, window=0.2):
    """Acceleration amplitude (first harmonic) over the window before t_end, with the mean shaft
    speed, supply frequency and voltage there."""
    t = result["time"]
    sel = (t > t_end - window - 1e-9) & (t <= t_end + 1e-9)
    f = vt.steady_figures(t[sel], {"phi2_dot": result["table.phi2_dot"][sel], "y1_ddot": result["table.y1_ddot"][sel]},
                          window=window)
    mean = lambda name: vt.analysis.time_mean(t[sel], result[name][sel])  # noqa: E731
    return f["y1_ddot_amplitude"], mean("table.phi2_dot"), mean("converter.omega0"), mean("converter.u_supply")


def before_and_after(system, step, master):
    """Run `system` on `master`: the run and its figures before the load and at the end."""
    runner = {"fmpy": vt.run_fmpy, "libcosim": vt.run_cosim}[master]
    r = runner(system, step, STOP)
    names = ("before", "speed_before", "omega_before", "u_before"), ("after", "speed_after", "omega_after", "u_after")
    figures = {}
    for keys, t_end in zip(names, (LOAD_TIME, STOP)):
        figures.update(zip(keys, figures_at(r, t_end)))
    return r, figures


def report(master, what, f):
    print(f"{master}: {what}; before the load (t = {LOAD_TIME} s): {f['before']:.3f} m/s2 at {f['speed_before']:.2f} "
          f"rad/s (omega0 {f['omega_before']:.2f}, u_supply {f['u_before']:.3f}); with {LOAD} kg (t = {STOP} s): "
          f"{f['after']:.3f} m/s2 at {f['speed_after']:.2f} rad/s (omega0 {f['omega_after']:.2f}, "
          f"u_supply {f['u_after']:.3f})")


def main(outdir=OUT, step=1e-3, master="fmpy"):
    r, f = before_and_after(scenarios.frequency_control(setpoint=SETPOINT, load_time=LOAD_TIME, load=LOAD), step,
                            master)
    report(master, f"setpoint {SETPOINT:.2f} rad/s for {TARGET} m/s2", f)
    outdir.mkdir(parents=True, exist_ok=True)
    vt.write_csv(outdir / f"frequency_control_{master}.csv", r)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax1.plot(r["time"], r["table.y1_ddot"], lw=0.4, color="0.6", label="y1_ddot")
    ax1.axhline(TARGET, color="k", ls=":", label="2.5 g")
    ax1.axvline(LOAD_TIME, color="r", ls="--", lw=0.8)
    ax1.set_ylabel("vertical acceleration [m/s2]"); ax1.legend(loc="lower right"); ax1.grid(alpha=0.3)
    ax2.plot(r["time"], r["converter.omega0"], label="omega0 (converter)")
    ax2.plot(r["time"], r["table.phi2_dot"], label="shaft speed")
    ax2.axhline(SETPOINT, color="k", ls=":", lw=0.8, label="setpoint")
    ax2.axvline(LOAD_TIME, color="r", ls="--", lw=0.8, label=f"{LOAD:g} kg load")
    ax2.set_xlabel("t [s]"); ax2.set_ylabel("[rad/s]"); ax2.legend(loc="lower left"); ax2.grid(alpha=0.3)
    ax3 = ax2.twinx()
    ax3.plot(r["time"], r["converter.u_supply"], color="tab:green", lw=0.8, label="u_supply (V/f)")
    ax3.set_ylabel("u_supply"); ax3.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(outdir / f"frequency_control_{master}.png", dpi=110)
    return f


def amplitude(outdir=OUT, step=1e-3, master="fmpy"):
    """The amplitude loop: the acceleration amplitude before the load and at the end, with the
    mean shaft speed, supply frequency and voltage there."""
    r, f = before_and_after(scenarios.amplitude_control(target=TARGET, load_time=LOAD_TIME, load=LOAD), step, master)
    report(master, f"amplitude loop, target {TARGET} m/s2", f)
    outdir.mkdir(parents=True, exist_ok=True)
    vt.write_csv(outdir / f"amplitude_control_{master}.csv", r)
    return f


if __name__ == "__main__":
    from vibtable.book import book_output
    with book_output("frequency_control"):
        for m in ("fmpy", "libcosim"):
            main(master=m)
            amplitude(master=m)
