"""Steady-state figures of a run, from sampled time series: the one first-harmonic fit and the one
figure set of the Python side. They follow the Rust side's definitions (build_fmu/analysis.rs:
`time_mean`, trapezoidal in time; `first_harmonic_amplitude`, least squares on
1, t, cos, sin), computed here by a different method (numpy's lstsq on the samples, not the
normal equations), and a test checks that both agree on the packaged FMU's main job.
"""

import numpy as np

G = 9.81  # the FMU's default gravity, m/s2 (for the overload)
STEADY_WINDOW = 0.2  # s, model-notes section 5: the last 0.2 s of a 2 s start-up


def time_mean(t, x):
    """Mean of x over the samples, trapezoidal in time."""
    t, x = np.asarray(t, float), np.asarray(x, float)
    return float(np.trapezoid(x, t) / (t[-1] - t[0]))


def harmonic_fit(t, x, omega):
    """Least squares of x(t) on 1, t, cos(omega t), sin(omega t): (coefficients, fitted values).
    The linear term absorbs slow drift (the pendulum's swing)."""
    tau = np.asarray(t, float) - t[0]
    basis = np.column_stack([np.ones_like(tau), tau, np.cos(omega * tau), np.sin(omega * tau)])
    coef, *_ = np.linalg.lstsq(basis, np.asarray(x, float), rcond=None)
    return coef, basis @ coef


def harmonic_amplitude(t, x, omega):
    """First-harmonic amplitude at omega of x(t), mean and linear drift removed (`harmonic_fit`)."""
    coef, _ = harmonic_fit(t, x, omega)
    return float(np.hypot(coef[2], coef[3]))


def steady_window(t, window=STEADY_WINDOW):
    """Mask of the samples in the last `window` seconds."""
    t = np.asarray(t, float)
    return t >= t[-1] - window - 1e-12


def steady_figures(t, series, window=STEADY_WINDOW, g=G):
    """Figures over the last `window` seconds of a run in steady operation.

    `series` maps names to samples at the times `t` and must hold `phi2_dot`. Returns
    `shaft_speed` (its time mean), `<name>_amplitude` (first harmonic at the shaft speed) for
    every other series, and `overload` = y1 amplitude * speed^2 / g when `y1` is given.
    """
    sel = steady_window(t, window)
    tw = np.asarray(t, float)[sel]
    speed = time_mean(tw, np.asarray(series["phi2_dot"], float)[sel])
    figures = {"shaft_speed": speed}
    for name, x in series.items():
        if name != "phi2_dot":
            figures[f"{name}_amplitude"] = harmonic_amplitude(tw, np.asarray(x, float)[sel], speed)
    if "y1" in series:
        figures["overload"] = figures["y1_amplitude"] * speed ** 2 / g
    return figures


# The figures `steady_figures` gives, and the series each needs besides phi2_dot.
def needed_series(figure):
    """The series a figure name needs (None: not a steady-state figure)."""
    if figure == "shaft_speed":
        return []
    if figure == "overload":
        return ["y1"]
    if figure.endswith("_amplitude"):
        return [figure[: -len("_amplitude")]]
    return None


def run_figures(result, instance="table", window=STEADY_WINDOW, g=G):
    """`steady_figures` of a recorded co-simulation run (`vibtable.cosim.run_fmpy` /
    `run_cosim`): shaft speed, y1 amplitude and overload of `instance`."""
    series = {"phi2_dot": result[f"{instance}.phi2_dot"], "y1": result[f"{instance}.y1"]}
    return steady_figures(result["time"], series, window, g)
