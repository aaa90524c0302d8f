"""Quick start: simulate the packaged FMU in fmpy and plot the vertical displacement."""
from vibtable.plotting import EXAMPLES_OUT as OUT, plt  # headless matplotlib, out/examples
from fmpy import simulate_fmu

result = simulate_fmu("out/VibrationTable.fmu", stop_time=2.0, output_interval=1e-3, output=["y1", "phi2_dot"])
plt.plot(result["time"], result["y1"] * 1e3); plt.xlabel("t [s]"); plt.ylabel("y1 [mm]"); plt.savefig(OUT / "quickstart.png")
print(f"shaft speed at 2 s: {result['phi2_dot'][-1]:.2f} rad/s")
