"""External drive: the table in `external_torque` mode coupled to an induction-motor FMU (the
same motor equations, the native InductionMotorDrive FMU) gives the same start-up as the built-in
motor. Runs both masters (fmpy loop, libcosim) over communication steps from 1e-4 to 1e-2 s and
reports how the coupling error grows. Writes out/examples/coupled_drive.csv, ..._errors.csv and
coupled_drive.png, and (run as a script) the error table of the manual's Coupling chapter,
docs/book/src/generated/coupled_drive.md.

    .venv/bin/python python/examples/coupled_drive.py
"""

import vibtable as vt
from vibtable import scenarios
from vibtable.plotting import EXAMPLES_OUT as OUT, plt

STEPS = [1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2]


def main(outdir=OUT, steps=STEPS, masters=("fmpy", "libcosim")):
    runners = {"fmpy": vt.run_fmpy, "libcosim": vt.run_cosim}
    reference = vt.run_fmpy(scenarios.builtin_motor(), 1e-4, 2.0)
    ref = vt.analysis.run_figures(reference)
    ref_speed, ref_amp = ref["shaft_speed"], ref["y1_amplitude"]
    rows, runs = [], {}
    for master in masters:
        for step in steps:
            r = runners[master](scenarios.external_drive(), step, 2.0)
            f = vt.analysis.run_figures(r)
            speed, amp = f["shaft_speed"], f["y1_amplitude"]
            rows.append((master, step, speed, amp, 100 * (speed / ref_speed - 1), 100 * (amp / ref_amp - 1)))
            runs[(master, step)] = r
    print(f"built-in motor (reference, step 1e-4): speed {ref_speed:.4f} rad/s, y1 amplitude {ref_amp * 1e3:.5f} mm")
    print(f"{'master':<9} {'step [s]':>9} {'speed':>10} {'y1 amp [mm]':>12} {'speed err':>10} {'amp err':>9}")
    for master, step, speed, amp, es, ea in rows:
        print(f"{master:<9} {step:>9.0e} {speed:>10.4f} {amp * 1e3:>12.5f} {es:>+9.4f}% {ea:>+8.4f}%")
    outdir.mkdir(parents=True, exist_ok=True)
    fine = runs[(masters[0], steps[0])]
    vt.write_csv(outdir / "coupled_drive.csv", fine)
    with open(outdir / "coupled_drive_errors.csv", "w") as f:
        f.write("master,step,speed,y1_amplitude,speed_error_percent,amplitude_error_percent\n")
        for row in rows:
            f.write(",".join(str(x) for x in row) + "\n")
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    ax1.plot(reference["time"], reference["table.phi2_dot"], label="built-in motor")
    for step in (steps[0], steps[-1]):
        r = runs[(masters[0], step)]
        ax1.plot(r["time"], r["table.phi2_dot"], "--", label=f"motor FMU, step {step:g} s")
    ax1.set_xlabel("t [s]"); ax1.set_ylabel("shaft speed [rad/s]"); ax1.legend(); ax1.grid(alpha=0.3)
    for master in masters:
        sel = [r for r in rows if r[0] == master]
        ax2.loglog([r[1] for r in sel], [max(abs(r[4]), 1e-7) for r in sel], "o-", label=f"speed, {master}")
        ax2.loglog([r[1] for r in sel], [max(abs(r[5]), 1e-7) for r in sel], "s--", label=f"y1 amplitude, {master}")
    ax2.set_xlabel("communication step [s]"); ax2.set_ylabel("|error| vs built-in motor [%]")
    ax2.legend(); ax2.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(outdir / "coupled_drive.png", dpi=110)
    return {"reference": (ref_speed, ref_amp), "rows": rows}


def book_table(rows):
    """The errors against the built-in motor as the manual shows them: one column per step, a
    row per quantity and master."""
    steps = sorted({r[1] for r in rows})
    masters = list(dict.fromkeys(r[0] for r in rows))
    lines = ["| master | quantity | " + " | ".join(f"{s:g} s" for s in steps) + " |",
             "|---|---|" + "---|" * len(steps)]
    for master in masters:
        by_step = {r[1]: r for r in rows if r[0] == master}
        for name, col in (("speed error", 4), ("y1 amplitude error", 5)):
            lines.append(f"| {master} | {name} | " + " | ".join(f"{by_step[s][col]:+.4f} %" for s in steps) + " |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    result = main()
    page = vt.ROOT / "docs" / "book" / "src" / "generated" / "coupled_drive.md"
    page.write_text(book_table(result["rows"]))
    print(f"wrote {page}")
