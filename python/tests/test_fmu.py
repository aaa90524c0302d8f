"""The packaged FMU in fmpy: validation, the default start-up against model-notes section 5,
and other parameter sets against an independent reference (numpy equations + scipy DOP853)."""

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu
from scipy.integrate import solve_ivp

import vibtable as vt
from vibtable.reference import rhs_factory, rhs_lagrange

STATES = ["x1", "y1", "phi1", "phi2", "phi3", "x1_dot", "y1_dot", "phi1_dot", "phi2_dot", "phi3_dot"]


@pytest.fixture(scope="module")
def nominal(fmu_path):
    """Typical size of each state: the nominals the FMU declares (amplitudes of the running
    table; test_model_description checks they are what fmi2GetNominalsOfContinuousStates
    answers). Errors are compared relative to these plus the value itself (phi2 absolutely)."""
    by_name = {v.name: v for v in read_model_description(fmu_path).modelVariables}
    return np.array([float(by_name[name].nominal) for name in STATES])


def test_fmpy_validates_the_fmu_with_no_problem(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_model_description_declares_co_simulation_and_the_contract_variables(fmu_path):
    md = read_model_description(fmu_path)
    assert md.coSimulation is not None
    assert md.defaultExperiment.stopTime == "2" or float(md.defaultExperiment.stopTime) == 2.0
    names = {v.name: v for v in md.modelVariables}
    for name in STATES + ["M", "omega0", "cx", "m_load", "k_load", "s_k", "T_D"]:
        assert name in names, name
        if names[name].type == "Real":
            assert names[name].unit, f"{name} has no unit"
    assert names["omega0"].causality == "input" and float(names["omega0"].start) == 314.0


@pytest.fixture(scope="module")
def startup(fmu_path):
    return simulate_fmu(fmu_path, stop_time=2.0, output_interval=2e-4,
                        output=STATES + ["M", "P_motor", "P_dissipated"])


def test_start_up_matches_the_reference_figures(startup):
    r = startup
    t = r["time"]
    f = vt.steady_figures(t, {name: r[name] for name in ["phi2_dot", "y1", "x1", "phi1"]})
    # model-notes section 5: speed within 0.1 %, amplitudes within 1 %.
    assert abs(f["shaft_speed"] / 300.19 - 1) < 1e-3, f
    for name, ref in [("y1", 0.3225e-3), ("x1", 0.0949e-3), ("phi1", 2.166e-4)]:
        assert abs(f[f"{name}_amplitude"] / ref - 1) < 1e-2, (name, f, ref)
    assert abs(f["overload"] / 2.96 - 1) < 1e-2, f
    torque = vt.analysis.time_mean(t[vt.analysis.steady_window(t)], r["M"][vt.analysis.steady_window(t)])
    assert abs(torque / 3.682 - 1) < 2e-3, torque


def test_python_figures_agree_with_the_rust_main_job(fmu_path):
    """The Rust side's figures of the README's main job (build_fmu: out/startup_figures.csv) and
    vibtable.analysis on the same samples (out/startup.csv): the same definitions by two
    implementations (normal equations in Rust, numpy's lstsq here) agree to round-off."""
    out = vt.paths.OUT
    if not (out / "startup_figures.csv").exists():
        pytest.skip("run the main job first: cargo run --release --bin build_fmu")
    lines = (out / "startup_figures.csv").read_text().splitlines()[1:]
    rust = {name: float(value) for name, value in (line.split(",") for line in lines)}
    samples = np.genfromtxt(out / "startup.csv", delimiter=",", names=True)
    ours = vt.steady_figures(samples["time"], {n: samples[n] for n in ["phi2_dot", "y1", "x1", "phi1"]})
    for name in ["shaft_speed", "y1_amplitude", "x1_amplitude", "phi1_amplitude", "overload"]:
        assert abs(ours[name] / rust[name] - 1) < 1e-9, (name, ours[name], rust[name])


def test_power_balance_over_the_steady_window(startup):
    # In steady operation the mean drive power equals the mean dissipation (1105 W); the
    # mechanical energy oscillates but has no trend over whole revolutions.
    t = startup["time"]
    window = t >= 1.8 - 1e-9
    p_in = np.mean(startup["P_motor"][window])
    p_out = np.mean(startup["P_dissipated"][window])
    assert abs(p_in / 1105.0 - 1) < 1e-2
    assert abs(p_in / p_out - 1) < 2e-2, (p_in, p_out)


CASES = {
    # The defaults (s_k = 1/(omega_nom T_D) to the last digit on both sides).
    "default": {},
    # A loaded table with a larger eccentricity and stiffer isolators.
    "loaded": dict(m_load=120.0, k_load=0.5, eps=0.0015, cy=30000.0, H23=0.35),
    # Full voltage at 39.8 Hz (over-fluxed, psi = 1.256) with a stronger motor.
    "slow-supply": dict(omega0=250.0, Mmax=25.0, mu2=0.01, s_k=0.3),
    # Notes 4b: a V/f drive at 31.8 Hz (psi = 1), and field weakening at 57.3 Hz (psi = 0.87).
    "v-over-f-200": dict(omega0=200.0, u_supply=200.0 / 314.0),
    "field-weakening-360": dict(omega0=360.0),
    # A 60 Hz motor (omega_nom = 377 rad/s) on a 50 Hz supply at rated voltage.
    "omega-nom-377": dict(omega_nom=377.0, s_k=1.0 / (377.0 * 0.0072)),
    # The paper's printed gravity (2.20).
    "gravity-as-printed": dict(gravity_as_printed=True),
    # Exact kinematics (2.3), from a pendulum deflected by 0.3 rad and a rocked table, where the
    # un-linearised terms are large (at the default small angles they change 0.03 % only).
    "exact-kinematics": dict(exact_kinematics=True, phi3=0.3, phi1=0.01),
    "exact-and-printed": dict(exact_kinematics=True, gravity_as_printed=True, phi3=0.3),
}
STATE_INDEX = {name: k for k, name in enumerate(STATES)}


def test_the_two_independent_derivations_agree_in_the_small_angle_model():
    """The notes' printed equations and the Lagrange derivation from the positions (2.4) are
    written independently; at random states they must give the same f to round-off."""
    rng = np.random.default_rng(7)
    scale = np.array([1e-4, 3e-4, 2e-4, 10.0, 0.3, 3e-2, 1e-1, 7e-2, 300.0, 0.7, 1.0, 1.0])
    for opts in [{}, dict(gravity_as_printed=True), dict(omega0=200.0, u_supply=0.6, omega_nom=300.0)]:
        a, b = rhs_factory(**opts), rhs_lagrange(**opts)
        for _ in range(20):
            y = rng.normal(size=12) * scale
            fa, fb = a(0.0, y), b(0.0, y)
            assert np.max(np.abs(fa - fb) / (np.abs(fa) + 1e-12)) < 1e-12, opts


@pytest.mark.parametrize("method", [0, 3], ids=["Rodas5P", "auto"])
@pytest.mark.parametrize("name", list(CASES))
def test_every_model_variant_agrees_with_an_independent_reference(fmu_path, nominal, name, method):
    """A 1 s start-up of each model variant (supply laws of notes 4b, printed gravity, exact
    kinematics) against the Lagrange-derived reference solved by DOP853 at rtol 1e-11, with the
    default stepper and with solver_method auto (issue 21)."""
    case = dict(CASES[name], solver_method=method)
    t_end = 1.0
    y0 = np.zeros(12)
    params = {}
    for key, value in case.items():
        if key == "solver_method":
            continue
        if key in STATE_INDEX:
            y0[STATE_INDEX[key]] = value
        else:
            params[key] = value
    ref = solve_ivp(rhs_lagrange(**params), (0.0, t_end), y0, method="DOP853", rtol=1e-11, atol=1e-13)
    assert ref.success
    r = simulate_fmu(fmu_path, stop_time=t_end, output_interval=1e-3, start_values=case,
                     relative_tolerance=1e-8, output=STATES)
    got = np.array([r[name][-1] for name in STATES])
    want = ref.y[:10, -1]
    scale = nominal + np.where(np.arange(10) == 3, 0.0, np.abs(want))
    err = np.abs(got - want) / scale
    # At tolerance 1e-8 the FMU's scaled global error is of order 1e-8 (measured: 1.4e-8 and
    # 6e-8 on the first two cases); 1e-6 leaves margin for the reference's own error and still
    # catches any wrong term: the smallest model differences tested here (the printed gravity:
    # phi1 -0.44 %; s_k rounded to 0.44232: y1 3.5e-5 of its amplitude) are far larger.
    assert err.max() < 1e-6, dict(zip(STATES, err))


def test_model_exchange_with_cvode_agrees_with_co_simulation(fmu_path, nominal):
    """fmpy's CVode on the ME interface against our Co-Simulation at the same tolerance. CVode's
    global error on this oscillatory problem is far above its tolerance (~1e-3 of the amplitudes
    at rtol 1e-6: benchmarks/work_precision.txt), ours ~3 x the tolerance, so the difference is
    CVode's error: it must shrink with the tolerance and be small at rtol 1e-8."""
    def difference(tol):
        me = simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="CVode", stop_time=1.0, output_interval=1e-3,
                          relative_tolerance=tol, output=STATES)
        cs = simulate_fmu(fmu_path, fmi_type="CoSimulation", stop_time=1.0, output_interval=1e-3,
                          relative_tolerance=tol, output=STATES)
        got_me = np.array([me[n][-1] for n in STATES])
        got_cs = np.array([cs[n][-1] for n in STATES])
        scale = nominal + np.where(np.arange(10) == 3, 0.0, np.abs(got_cs))
        return np.max(np.abs(got_me - got_cs) / scale)
    coarse, fine = difference(1e-6), difference(1e-8)
    # Measured: 7.1e-4 and 6.0e-6 (scaled), phi3_dot and phi2 leading.
    assert fine < 1e-5, fine
    assert fine < coarse / 30, (coarse, fine)


def test_a_tolerance_start_value_is_honoured_in_fmpy(fmu_path):
    """Issue 31, item 4: fmpy passes the DefaultExperiment's tolerance to fmi2SetupExperiment when
    its user gives none; a `tolerance` start value then wins, so the run is bit for bit the one with
    fmpy's own relative_tolerance set to it, and not the default's. A relative_tolerance of fmpy's
    own wins over the start value, and the FMU logs a warning that says so."""
    def y1(**options):
        return simulate_fmu(fmu_path, stop_time=0.2, output_interval=1e-2, output=["y1"], **options)["y1"]

    by_parameter = y1(start_values={"tolerance": 1e-11})
    by_master = y1(relative_tolerance=1e-11)
    default = y1()
    assert np.array_equal(by_parameter, by_master)
    assert not np.array_equal(by_parameter, default)

    messages = []

    def logger(*args):
        messages.append(args)

    overridden = simulate_fmu(fmu_path, stop_time=0.2, output_interval=1e-2, output=["y1"],
                              start_values={"tolerance": 1e-11}, relative_tolerance=1e-7,
                              logger=logger)["y1"]
    assert np.array_equal(overridden, y1(relative_tolerance=1e-7))
    text = " ".join(str(m) for m in messages)
    assert "is not used" in text and "relative_tolerance" in text, text
