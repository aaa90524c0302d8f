"""The table on a soft floor: the vibration-table FMU coupled both ways with a foundation FMU
(the native Foundation FMU, out/Foundation.fmu: a 2000 kg block on soil springs and dampers in x, y and
rocking; the plant of out/VibrationTablePlant-foundation.ssp).
The table's isolator loads (F_found_x, F_found_y, M_found) drive the block; the block's motion
and rates (x, y, phi and their rates) drive the table's base-motion inputs (x_found ...
phi_found_dot). Start-up, operation, supply off at 3 s and run-down through the isolators'
resonance, with the floor's motion beside the table's: out/examples/foundation.csv and .png.

With --study: the co-simulation against a monolithic reference (the independent equations of
vibtable.reference with the block's degrees of freedom, DOP853 at rtol 1e-11) at communication
steps 1e-3, 1e-4, 1e-5 s and its order, the largest communication step at which the coupled run
stays stable, and the power balance, for a soft (k_soil = 1e6 N/m) and a stiff (1e8 N/m) soil.

    .venv/bin/python python/examples/foundation.py [--study] [--outdir DIR]
"""

import argparse
import pathlib

import numpy as np
from scipy.integrate import solve_ivp

import vibtable as vt
from vibtable import scenarios
from vibtable.plotting import EXAMPLES_OUT as OUT, plt
from vibtable.reference import rhs_on_foundation

SOILS = {"soft": 1.0e6, "stiff": 1.0e8}
STUDY_TIME = 0.5  # s of start-up for the convergence study (the run-up's transient)
# Compared signals: (name in the co-simulation result, index in the monolithic state).
SIGNALS = {"table.y1": 1, "table.x1": 0, "table.phi2_dot": 8, "foundation.y": 13, "foundation.x": 12}
RUNNERS = {"fmpy": vt.run_fmpy, "libcosim": vt.run_cosim}


def reference(k_soil, stop, rtol=1e-11):
    """The coupled system as one ODE (table + block), from rest."""
    sol = solve_ivp(rhs_on_foundation({"k_soil": k_soil}), (0.0, stop), np.zeros(18), method="DOP853",
                    rtol=rtol, atol=1e-15, dense_output=True)
    assert sol.success, sol.message
    return sol


def errors(result, ref):
    """Largest error over the run of each signal, relative to the signal's largest magnitude."""
    t = result["time"]
    z = ref.sol(t)
    return {name: float(np.max(np.abs(result[name] - z[i])) / np.max(np.abs(z[i]))) for name, i in SIGNALS.items()}


def power_balance(result):
    """Motor energy against dissipation (table, isolators, soil) plus the change of the stored
    energy of table and block, over the run: (residual relative to the motor's energy, terms)."""
    t = result["time"]
    supplied = np.trapezoid(result["table.P_motor"], t)
    dissipated = np.trapezoid(result["table.P_dissipated"] + result["foundation.P_soil"], t)
    stored = sum(result[k][-1] - result[k][0] for k in ("table.E_mech", "foundation.E"))
    return (supplied - dissipated - stored) / supplied, (supplied, dissipated, stored)


def convergence(k_soil, steps=(1e-3, 1e-4, 1e-5), stop=STUDY_TIME, master="fmpy"):
    """Errors against the monolithic reference at each communication step, and the observed
    order between neighbouring steps (of the largest error over the signals)."""
    ref = reference(k_soil, stop)
    rows = []
    for h in steps:
        result = RUNNERS[master](scenarios.on_foundation(k_soil=k_soil), h, stop)
        rows.append({"step": h, "errors": errors(result, ref), "balance": power_balance(result)[0]})
    for a, b in zip(rows, rows[1:]):
        worst = lambda r: max(r["errors"].values())
        b["order"] = float(np.log(worst(a) / worst(b)) / np.log(a["step"] / b["step"]))
    return rows


def stays_stable(result, ref, window=1.0):
    """The coupled run stays stable: over the last `window` seconds the table's and the block's
    vertical amplitudes stay within a factor 2 of the reference's (a run that diverges, or
    whose sampled forcing excites the block's resonance, leaves that band)."""
    t = result["time"]
    late = t > t[-1] - window
    z = ref.sol(t[late])
    ratios = [np.max(np.abs(result[name][late])) / np.max(np.abs(z[i]))
              for name, i in (("table.y1", 1), ("foundation.y", 13))]
    return bool(all(np.isfinite(r) and 0.5 <= r <= 2.0 for r in ratios)), ratios


def stability_limit(k_soil, steps=(2e-3, 5e-3, 6e-3, 7e-3, 8.5e-3, 1e-2, 1.2e-2, 1.6e-2, 2e-2), stop=3.0):
    """The largest communication step of `steps` up to which every coupled start-up (3 s, to
    steady operation) stays stable, with each step's verdict."""
    ref = reference(k_soil, stop, rtol=1e-9)
    verdicts = []
    for h in steps:
        try:
            ok, ratios = stays_stable(vt.run_fmpy(scenarios.on_foundation(k_soil=k_soil), h, stop), ref)
        except Exception as e:  # a run that fails (the FMU refuses a non-finite state) is unstable
            ok, ratios = False, [str(e)]
        verdicts.append((h, ok, ratios))
    largest = 0.0
    for h, ok, _ in verdicts:
        if not ok:
            break
        largest = h
    return largest, verdicts


def free_response_stable(k_soil, steps=(0.05, 0.2, 1.0), stop=6.0):
    """The coupling alone, no forcing (supply off) from a displaced table: at each step the
    motion over the last 1.5 s stays below the initial displacement (1 mm)."""
    out = []
    for h in steps:
        system = scenarios.on_foundation(k_soil=k_soil)
        system.start["table"] = {"u_supply": 0.0, "x1": 1e-3, "y1": 1e-3, "phi1": 1e-3}
        r = vt.run_fmpy(system, h, stop)
        late = r["time"] > stop - 1.5
        amp = max(np.max(np.abs(r[n][late])) for n in ("table.x1", "table.y1", "foundation.x", "foundation.y"))
        out.append((h, bool(np.isfinite(amp) and amp < 1e-3), float(amp)))
    return out


def study():
    report = {}
    for soil, k in SOILS.items():
        rows = convergence(k)
        limit, verdicts = stability_limit(k)
        report[soil] = {"k_soil": k, "convergence": rows, "stability_limit": limit, "verdicts": verdicts,
                        "free": free_response_stable(k)}
        print(f"{soil} soil (k_soil = {k:.0e} N/m, M_f = 2000 kg), {STUDY_TIME} s start-up against the monolithic reference:")
        print(f"  {'step [s]':>9} " + " ".join(f"{n:>16}" for n in SIGNALS) + f" {'order':>6} {'balance':>10}")
        for r in rows:
            order = f"{r['order']:.2f}" if "order" in r else "-"
            print(f"  {r['step']:>9.0e} " + " ".join(f"{r['errors'][n]:>16.3e}" for n in SIGNALS)
                  + f" {order:>6} {r['balance']:>10.2e}")
        print(f"  largest stable communication step (3 s start-up, amplitudes within 2x of the reference): {limit:g} s")
        print("   " + "; ".join(f"{h:g} s {'stable' if ok else 'unstable'}" for h, ok, _ in verdicts))
        print("  free response (supply off, displaced table): "
              + "; ".join(f"{h:g} s {'decays' if ok else 'grows'} ({a:.2e} m)" for h, ok, a in report[soil]["free"]))
    return report


def main(outdir=OUT, step=1e-3, off_time=3.0, stop=20.0, k_soil=SOILS["soft"]):
    r = vt.run_fmpy(scenarios.on_foundation(k_soil=k_soil, off_time=off_time), step, stop)
    t = r["time"]
    on = t <= off_time
    steady = vt.steady_figures(t[on], {"phi2_dot": r["table.phi2_dot"][on], "y1": r["table.y1"][on],
                                       "foundation_y": r["foundation.y"][on]})
    down = t > off_time
    peak_table = float(np.max(np.abs(r["table.y1"][down])))
    peak_floor = float(np.max(np.abs(r["foundation.y"][down])))
    balance, _ = power_balance(r)
    out = {"steady_y1": steady["y1_amplitude"], "steady_floor_y": steady["foundation_y_amplitude"],
           "shaft_speed": steady["shaft_speed"], "peak_rundown_y1": peak_table, "peak_rundown_floor_y": peak_floor,
           "balance": balance}
    print(f"table on a soft floor (k_soil = {k_soil:.0e} N/m), communication step {step:g} s: shaft "
          f"{steady['shaft_speed']:.2f} rad/s, y1 amplitude {steady['y1_amplitude'] * 1e3:.4f} mm, floor "
          f"{steady['foundation_y_amplitude'] * 1e6:.3f} um; run-down peaks: table {peak_table * 1e3:.4f} mm, floor "
          f"{peak_floor * 1e6:.3f} um; power balance residual {balance:.1e}")
    outdir.mkdir(parents=True, exist_ok=True)
    vt.write_csv(outdir / "foundation.csv", r)
    fig, (ax1, ax2, ax3) = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    ax1.plot(t, r["table.y1"] * 1e3, lw=0.4)
    ax1.set_ylabel("table y1 [mm]")
    ax2.plot(t, r["foundation.y"] * 1e6, lw=0.4, color="C1")
    ax2.set_ylabel("floor y [um]")
    ax3.plot(t, r["table.phi2_dot"], color="C2")
    ax3.set_ylabel("shaft speed [rad/s]")
    ax3.set_xlabel("t [s]")
    for ax in (ax1, ax2, ax3):
        ax.axvline(off_time, color="r", ls="--", lw=0.8)
        ax.grid(alpha=0.3)
    fig.suptitle(f"Vibration table on a soft floor (block 2000 kg on soil 1e6 N/m), supply off at {off_time:g} s")
    fig.tight_layout()
    fig.savefig(outdir / "foundation.png", dpi=110)
    return out


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--study", action="store_true", help="convergence, stability limits and power balance")
    p.add_argument("--outdir", default=str(OUT))
    args = p.parse_args()
    from vibtable.book import book_output
    with book_output("foundation"):
        main(pathlib.Path(args.outdir))
    if args.study:
        with book_output("foundation_study"):
            study()
