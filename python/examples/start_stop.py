"""Start / run / stop: the supply is switched on at 0 s (u_supply = 1) and off at 3 s
(u_supply = 0: the torque vanishes at once, the rotor flux decays with T_D); the shaft runs down
on bearing friction and passes the isolators' resonance. Reports the peak vertical amplitude on
run-down against the steady amplitude, and how long the table moves after the supply is cut.
Writes out/examples/start_stop_<master>.csv and .png.

    .venv/bin/python python/examples/start_stop.py
"""

import numpy as np

import vibtable as vt
from vibtable import scenarios
from vibtable.plotting import EXAMPLES_OUT as OUT, plt

OFF, STOP = 3.0, 25.0


def main(outdir=OUT, step=1e-3, master="fmpy"):
    runner = {"fmpy": vt.run_fmpy, "libcosim": vt.run_cosim}[master]
    r = runner(scenarios.start_stop(off_time=OFF), step, STOP)
    t, y1, speed = r["time"], r["table.y1"], r["table.phi2_dot"]
    steady = vt.steady_figures(t[t <= OFF], {"phi2_dot": speed[t <= OFF], "y1": y1[t <= OFF]})["y1_amplitude"]
    down = t > OFF
    peak_index = np.argmax(np.abs(y1) * down)
    peak = float(abs(y1[peak_index]))
    # The run-down transient ends when |y1| stays below 10 % of the steady amplitude.
    above = np.nonzero(down & (np.abs(y1) > 0.1 * steady))[0]
    settled = float(t[above[-1]]) if len(above) else OFF
    # The isolators' vertical natural frequency sqrt(2 cy / m) with the model's defaults.
    natural = float(np.sqrt(2 * 22500.0 / (293.0 + 20.0 + 153.8)))
    crossing = np.nonzero(down & (speed < natural))[0]
    t_res = float(t[crossing[0]]) if len(crossing) else float("nan")
    near = down & (np.abs(t - t_res) < 0.5)
    resonance_amplitude = float(np.max(np.abs(y1[near]))) if near.any() else float("nan")
    out = {
        "natural_frequency": natural,
        "resonance_time": t_res,
        "resonance_amplitude": resonance_amplitude,
        "steady_amplitude": steady,
        "peak_rundown": peak,
        "peak_time": float(t[peak_index]),
        "speed_at_peak": float(speed[peak_index]),
        "settled_time": settled,
        "torque_after_off": float(np.max(np.abs(r["table.M"][t > OFF + 0.05]))),
        "final_speed": float(speed[-1]),
    }
    print(f"{master}: steady y1 amplitude {steady * 1e3:.4f} mm; run-down peak {peak * 1e3:.4f} mm "
          f"({peak / steady:.2f} x steady) at t = {out['peak_time']:.2f} s, shaft speed {out['speed_at_peak']:.1f} rad/s; "
          f"|y1| below 10 % of steady from t = {settled:.2f} s ({settled - OFF:.2f} s after switch-off); "
          f"passing the isolators' resonance ({natural:.2f} rad/s) at t = {t_res:.2f} s: |y1| <= "
          f"{resonance_amplitude * 1e3:.4f} mm ({resonance_amplitude / steady:.3f} x steady)")
    outdir.mkdir(parents=True, exist_ok=True)
    vt.write_csv(outdir / f"start_stop_{master}.csv", r)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    ax1.plot(t, y1 * 1e3, lw=0.5)
    ax1.axvline(OFF, color="r", ls="--", lw=0.8, label="supply off")
    ax1.set_ylabel("y1 [mm]"); ax1.legend(); ax1.grid(alpha=0.3)
    ax2.plot(t, speed, label="shaft speed")
    ax2.axvline(OFF, color="r", ls="--", lw=0.8)
    ax2.set_xlabel("t [s]"); ax2.set_ylabel("phi2_dot [rad/s]"); ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(outdir / f"start_stop_{master}.png", dpi=110)
    return out


if __name__ == "__main__":
    from vibtable.book import book_output
    with book_output("start_stop"):
        for m in ("fmpy", "libcosim"):
            main(master=m)
