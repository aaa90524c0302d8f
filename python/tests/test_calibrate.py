"""vibtable.calibrate (issue 32): parameters fitted to synthetic records of known parameter sets.

The records are simulated here by fmpy's own `simulate_fmu` (not by the calibration's runner),
with 2 % Gaussian noise of stated seed; the expected answers are the parameter sets the records
were made with, and the standard errors are checked against the Gauss-Newton covariance at the
truth, computed in this file from central differences of `simulate_fmu` runs.
"""

import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from vibtable import calibrate
from vibtable.calibrate import CalibrationError, Experiment

COLUMNS = ["y1_ddot", "x1_ddot", "phi1_ddot", "phi2_dot"]
TRUTH = {"cy": 24000.0, "muy": 14000.0, "eps": 1.1e-3}
NOISE = 0.02  # of each column's RMS


def simulate_fmpy(fmu_path, values, stop=2.0, off=None):
    """The outputs every 1 ms from 1 ms to `stop` by fmpy's simulate_fmu (Co-Simulation, the FMU's
    auto stepper at 1e-10), the supply switched off at `off` by an input table."""
    import fmpy

    start = {"tolerance": 1e-10, "solver_method": 3, "interpolate_communication_points": True, **values}
    signals = None
    if off is not None:
        # A step: the value before and after at the same time (fmpy's Input takes the later one
        # from that time on).
        signals = np.array([(0.0, 1.0), (off, 1.0), (off, 0.0), (stop + 1, 0.0)],
                           dtype=[("time", float), ("u_supply", float)])
    res = fmpy.simulate_fmu(fmu_path, fmi_type="CoSimulation", start_values=start, stop_time=stop, step_size=1e-3,
                            output_interval=1e-3, output=COLUMNS, input=signals)
    return res["time"][1:], np.column_stack([res[c][1:] for c in COLUMNS])


def noisy(times, clean, seed, start=None):
    """A measured record: clean + 2 % noise, from `start` (s) on; and the sigmas."""
    sigma = NOISE * np.sqrt(np.mean(clean ** 2, axis=0))
    data = clean + np.random.default_rng(seed).normal(size=clean.shape) * sigma
    keep = times >= (start or 0.0) - 1e-12
    frame = pd.DataFrame(data[keep], columns=COLUMNS)
    frame.insert(0, "time", times[keep])
    return frame, dict(zip(COLUMNS, sigma))


@pytest.fixture(scope="module")
def client():
    from dask.distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def runup(fmu_path):
    times, clean = simulate_fmpy(fmu_path, TRUTH)
    return times, clean


def test_the_runner_simulates_what_fmpy_does(fmu_path, runup):
    """The calibration's own runs (the FMU stepped sample by sample) against simulate_fmu's."""
    times, clean = runup
    plan = {"times": times, "columns": COLUMNS, "conditions": {}, "schedule": [], "steady": False}
    ours = calibrate.simulate(open(fmu_path, "rb").read(), plan, TRUTH)
    # Both land on every 1 ms point with the same stepper: equal to far below the noise.
    assert np.max(np.abs(ours - clean) / np.max(np.abs(clean), axis=0)) < 1e-8


def test_the_fmi3_archive_gives_the_same_runs(fmu_path, fmu3_path, runup):
    times, _ = runup
    plan = {"times": times[:500], "columns": COLUMNS, "conditions": {}, "schedule": [(0.2, {"u_supply": 0.5})],
            "steady": False}
    two = calibrate.simulate(open(fmu_path, "rb").read(), plan, TRUTH)
    three = calibrate.simulate(open(fmu3_path, "rb").read(), plan, TRUTH)
    assert np.array_equal(two, three)


def gauss_newton_std_errors(fmu_path, names, sigma, h=1e-4):
    """Standard errors at the truth: (J^T W J)^-1 with J from central differences of simulate_fmu
    runs (relative step h), W from the known sigmas."""
    columns = []
    for name in names:
        runs = []
        for sign in (1, -1):
            values = dict(TRUTH)
            values[name] = TRUTH[name] * (1 + sign * h)
            runs.append(simulate_fmpy(fmu_path, values)[1])
        columns.append(((runs[0] - runs[1]) / (2 * h * TRUTH[name]) / np.array([sigma[c] for c in COLUMNS])).ravel())
    J = np.column_stack(columns)
    return np.sqrt(np.diag(np.linalg.inv(J.T @ J)))


def test_a_runup_determines_damping_and_unbalance_and_flags_the_stiffness(fmu_path, runup, client):
    times, clean = runup
    record, sigma = noisy(times, clean, seed=1)
    result = calibrate.fit(fmu_path, [Experiment(record, sigma=sigma, name="runup")], ["cy", "muy", "eps"],
                           client=client)
    assert result.converged, result.message
    for p in TRUTH:
        assert abs(result.estimate[p] - TRUTH[p]) < 3 * result.std_error[p], (p, result.estimate[p])
    # The physics: muy and eps within 0.2 %, well determined; cy about 15 % and flagged.
    assert abs(result.estimate["muy"] / TRUTH["muy"] - 1) < 2e-3
    assert abs(result.estimate["eps"] / TRUTH["eps"] - 1) < 2e-3
    assert result.std_error["cy"] / TRUTH["cy"] > 0.05
    assert any(w.startswith("cy is not determined") and "coast-down" in w for w in result.warnings), result.warnings
    assert not any(w.startswith(("muy", "eps")) for w in result.warnings), result.warnings
    # The standard errors are the Gauss-Newton ones at the truth, computed independently.
    expected = gauss_newton_std_errors(fmu_path, list(TRUTH), sigma)
    for p, se in zip(TRUTH, expected):
        assert result.std_error[p] == pytest.approx(se, rel=0.25), p
    assert result.runs > 0 and result.seconds > 0
    assert set(result.residual_rms) == set(COLUMNS)


def test_a_loaded_table_of_other_parameters(fmu_path, client):
    """A second parameter set: 50 kg on the table (a condition), other stiffness, damping and
    unbalance. The horizontal stiffness is flagged, the rest lies within 3 standard errors."""
    truth = {"cx": 16000.0, "muy": 16500.0, "eps": 0.95e-3}
    times, clean = simulate_fmpy(fmu_path, {**truth, "m_load": 50.0})
    record, sigma = noisy(times, clean, seed=21)
    result = calibrate.fit(fmu_path, [Experiment(record, sigma=sigma, conditions={"m_load": 50.0})], list(truth),
                           client=client)
    for p in truth:
        assert abs(result.estimate[p] - truth[p]) < 3 * result.std_error[p], (p, result.estimate[p])
    assert any(w.startswith("cx is not determined") for w in result.warnings), result.warnings
    assert result.std_error["muy"] / truth["muy"] < 2e-3 and result.std_error["eps"] / truth["eps"] < 2e-3


def test_estimated_noise_gives_the_same_intervals(fmu_path, runup, client):
    """Without sigmas the fit weighs each column by its residuals' RMS, which is the noise."""
    times, clean = runup
    record, sigma = noisy(times, clean, seed=2)
    result = calibrate.fit(fmu_path, [Experiment(record, name="runup")], list(TRUTH), client=client)
    for c in COLUMNS:
        assert result.residual_rms[c] == pytest.approx(sigma[c], rel=0.1), c
    for p in ("muy", "eps"):
        assert abs(result.estimate[p] - TRUTH[p]) < 3 * result.std_error[p]


def test_a_coast_down_with_the_runup_determines_the_stiffness(fmu_path, runup, client):
    """Fitted together, a run-up and a coast-down after switch-off (which sweeps down through the
    resonances' neighbourhood slowly) pin cy where the run-up alone cannot."""
    times, clean = runup
    first, s1 = noisy(times, clean, seed=3)
    t2, coast = simulate_fmpy(fmu_path, TRUTH, stop=6.0, off=2.0)
    second, s2 = noisy(t2, coast, seed=4, start=2.001)
    experiments = [Experiment(first, sigma=s1, name="runup"),
                   Experiment(second, sigma=s2, schedule=[(2.0, {"u_supply": 0.0})], name="coast-down")]
    result = calibrate.fit(fmu_path, experiments, ["cy", "muy", "eps"], client=client)
    assert abs(result.estimate["cy"] - TRUTH["cy"]) < 3 * result.std_error["cy"]
    assert result.std_error["cy"] / TRUTH["cy"] < 0.05
    assert not any(w.startswith("cy") for w in result.warnings), result.warnings


def test_a_steady_segment_is_compared_by_speed_and_amplitudes(fmu_path, runup, client):
    """A segment whose time origin is not the switch-on (here 1.5-2 s of the run-up, its clock
    starting at 0): its mean speed and first-harmonic amplitudes determine eps."""
    times, clean = runup
    record, sigma = noisy(times, clean, seed=5, start=1.5)
    record["time"] -= record["time"].iloc[0]
    # The other parameters held at their true values, as conditions of the experiment.
    held = {"cy": TRUTH["cy"], "muy": TRUTH["muy"]}
    segment = Experiment(record, sigma=sigma, steady=True, settle=1.5, conditions=held, name="steady")
    result = calibrate.fit(fmu_path, [segment], ["eps"], client=client)
    assert abs(result.estimate["eps"] - TRUTH["eps"]) < 3 * result.std_error["eps"]
    assert result.std_error["eps"] / TRUTH["eps"] < 0.01


def test_a_pair_the_record_cannot_separate_is_flagged(fmu_path, runup, client):
    """The unbalance acts as m3 times eps in the forcing: from the run-up the two correlate."""
    times, clean = runup
    record, sigma = noisy(times, clean, seed=6)
    result = calibrate.fit(fmu_path, [Experiment(record, sigma=sigma)], ["eps", "m3"], client=client)
    corr = result.correlation[0, 1]
    flagged = [w for w in result.warnings if "cannot be separated" in w or "near-singular" in w]
    assert abs(corr) > 0.95 and flagged, (corr, result.warnings)


@pytest.fixture(scope="module")
def short_record(runup):
    times, clean = runup
    return noisy(times[:300], clean[:300], seed=7)[0]


@pytest.mark.parametrize("change, message", [
    (lambda d: d.drop(columns="time"), "no 'time' column"),
    (lambda d: d.rename(columns={"y1_ddot": "y1_ddt"}), "'y1_ddt' is not an output of the FMU (did you mean y1_ddot?)"),
    (lambda d: d.assign(time=d["time"].where(d.index != 10, d["time"][9])), "duplicated at row 10"),
    (lambda d: d.assign(time=d["time"][::-1].to_numpy()), "decreasing at row 1"),
    (lambda d: d.assign(x1_ddot=d["x1_ddot"].where(d.index != 5, np.nan)), "NaN or infinite (first: column 'x1_ddot', row 5)"),
    (lambda d: d.assign(y1_ddot=d["y1_ddot"].where(d.index != 7, np.inf)), "NaN or infinite"),
    (lambda d: d.iloc[:10], "less than one shaft revolution"),
])
def test_bad_records_are_refused_with_the_reason(fmu_path, short_record, change, message):
    with pytest.raises(CalibrationError) as err:
        calibrate.fit(fmu_path, [Experiment(change(short_record.copy()))], ["eps"], client="tcp://0.0.0.0:1")
    assert message in str(err.value)


@pytest.mark.parametrize("parameters, kwargs, message", [
    (["cyy"], {}, "cyy is not a Real parameter of the FMU (did you mean cy?)"),
    (["solver_method"], {}, "solver_method is not a Real parameter"),
    (["omega0"], {}, "omega0 is not a Real parameter"),
    (["cy"], {"bounds": {"cy": (30000.0, 40000.0)}}, "the start value of cy, 22500.0, lies outside its bounds"),
    (["cy"], {"bounds": {"cy": (3.0, 1.0)}}, "bounds of cy: 3.0 is not below 1.0"),
    (["cy"], {"start": {"cy": -5.0}}, "the start value of cy, -5.0, lies outside its bounds [0.0, inf]"),
    (["cy"], {"start": {"eps": 1e-3}}, "start values given for eps, which is not fitted"),
])
def test_bad_parameters_are_refused_with_the_reason(fmu_path, short_record, parameters, kwargs, message):
    with pytest.raises(CalibrationError) as err:
        calibrate.fit(fmu_path, [Experiment(short_record)], parameters, client="tcp://0.0.0.0:1", **kwargs)
    assert message in str(err.value)


def test_a_start_inside_bounds_that_exclude_the_fmus_start_is_taken(fmu_path, short_record):
    """The bounds are checked against the start the fit begins from, not the FMU's own."""
    _, starts, bounds = calibrate._check(fmu_path, [Experiment(short_record)], ["cy"], {"cy": (30000.0, 40000.0)},
                                         {"cy": 35000.0})
    assert starts == {"cy": 35000.0} and bounds == {"cy": (30000.0, 40000.0)}


def test_bad_conditions_are_refused(fmu_path, short_record):
    for e, message in [
        (Experiment(short_record, conditions={"omega_0": 300.0}), "condition omega_0 is not a parameter or input"),
        (Experiment(short_record, conditions={"eps": 2e-3}), "eps is fitted and cannot also be a condition"),
        (Experiment(short_record, sigma={"y1_ddot": 0.0}), "sigma of y1_ddot must be positive"),
        (Experiment(short_record.drop(columns="phi2_dot"), steady=True), "needs the shaft speed phi2_dot"),
    ]:
        with pytest.raises(CalibrationError) as err:
            calibrate.fit(fmu_path, [e], ["eps"], client="tcp://0.0.0.0:1")
        assert message in str(err.value)


def test_intervals_hold_the_truth_over_a_few_seeds(fmu_path, client):
    """The benchmark (python/benchmarks/calibration.py) counts over 20 seeds; here three, each by
    vibtable's own synthetic records: at most one miss per parameter (for honest 95 % intervals
    two misses in three have a probability of 0.7 %)."""
    misses = dict.fromkeys(TRUTH, 0)
    for seed in (11, 12, 13):
        record, sigma = calibrate.synthetic_record(fmu_path, TRUTH, COLUMNS, seed=seed)
        result = calibrate.fit(fmu_path, [Experiment(record, sigma=sigma)], list(TRUTH), client=client)
        for p in TRUTH:
            lo, hi = result.interval[p]
            misses[p] += not lo <= TRUTH[p] <= hi
    assert max(misses.values()) <= 1, misses


def test_a_scheduler_address_is_used(fmu_path, short_record):
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        result = calibrate.fit(fmu_path, [Experiment(short_record)], ["eps"], client=cluster.scheduler_address,
                               max_runs=12)
    assert result.runs > 0


def test_a_run_the_fmu_refuses_is_an_error_and_leaves_nothing_running(fmu_path, short_record):
    import multiprocessing

    before = set(multiprocessing.active_children())
    with pytest.raises(CalibrationError) as err:
        calibrate.fit(fmu_path, [Experiment(short_record, conditions={"m1": -5.0})], ["eps"])
    assert "an FMU run failed" in str(err.value) and "m1" in str(err.value), err.value
    assert set(multiprocessing.active_children()) <= before


def test_a_fit_out_of_budget_says_so_and_returns_the_best_point(fmu_path, runup, client):
    times, clean = runup
    record, sigma = noisy(times, clean, seed=8)
    result = calibrate.fit(fmu_path, [Experiment(record, sigma=sigma)], ["cy", "muy", "eps"], start={"eps": 2e-3},
                           client=client, max_runs=8)
    assert not result.converged
    assert "max_runs = 8" in result.message
    assert any("did not converge" in w for w in result.warnings)
    assert result.estimate["eps"] != 2e-3  # the best point found, not the start


def test_the_command_line_prints_the_table_and_writes_json_and_plot(fmu_path, runup, tmp_path):
    times, clean = runup
    record, sigma = noisy(times, clean, seed=9)
    record.to_csv(tmp_path / "measured.csv", index=False)
    (tmp_path / "conditions.json").write_text(json.dumps({"sigma": sigma}))
    out = subprocess.run([sys.executable, "-m", "vibtable.calibrate", str(tmp_path / "measured.csv"),
                          "--parameters", "cy,muy,eps", "--conditions", str(tmp_path / "conditions.json"), "--fmu",
                          fmu_path, "--json", str(tmp_path / "fit.json"), "--plot", str(tmp_path / "fit.png")],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert "parameter" in out.stdout and "95 % interval" in out.stdout and "N.s/m" in out.stdout
    fit = json.loads((tmp_path / "fit.json").read_text())
    assert set(fit) >= {"parameters", "correlation", "warnings", "residual_rms", "runs", "seconds"}
    assert set(fit["parameters"]["eps"]) >= {"estimate", "std_error", "unit"}
    assert abs(fit["parameters"]["eps"]["estimate"] - TRUTH["eps"]) < 3 * fit["parameters"]["eps"]["std_error"]
    assert (tmp_path / "fit.png").stat().st_size > 10_000
    bad = subprocess.run([sys.executable, "-m", "vibtable.calibrate", str(tmp_path / "measured.csv"), "--parameters",
                          "cyy", "--fmu", fmu_path], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "cyy is not a Real parameter" in bad.stderr


def test_the_command_line_help_runs_without_a_warning():
    """Issue 41: `python -m vibtable.calibrate` warned (RuntimeWarning: the package's __init__
    had imported the module before runpy ran it)."""
    import subprocess
    import sys
    done = subprocess.run([sys.executable, "-W", "error::RuntimeWarning", "-m", "vibtable.calibrate", "--help"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "Warning" not in done.stderr, done.stderr
    assert "usage" in done.stdout.lower()
