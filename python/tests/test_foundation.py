"""Two-way coupling with a foundation FMU (issue: base-motion inputs, model-notes 3b), against
the packaged FMU: the table and the native Foundation FMU (a 2000 kg block on soil springs and
dampers) coupled both ways in both masters, against a monolithic reference of the same system
(vibtable.reference: the notes' equations with the block's degrees of freedom, DOP853 at rtol
1e-11): convergence as the communication step shrinks (the order of the masters' Jacobi coupling
is one), the largest stable communication step for a soft and a stiff soil, and the coupled
system's power balance. The figures are printed in the test output."""

import pathlib
import runpy
from types import SimpleNamespace

import numpy as np
import pytest

import vibtable as vt
from vibtable import scenarios

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"
foundation = SimpleNamespace(**runpy.run_path(str(EXAMPLES / "foundation.py")))


@pytest.mark.parametrize("soil", ["soft", "stiff"])
def test_co_simulation_converges_to_the_monolithic_reference_at_first_order(fmu_path, soil, capsys):
    rows = foundation.convergence(foundation.SOILS[soil])
    with capsys.disabled():
        print(f"\n{soil} soil, 0.5 s start-up, largest error over the run / signal's largest value:")
        for r in rows:
            print(f"  step {r['step']:.0e} s: " + ", ".join(f"{k} {v:.2e}" for k, v in r["errors"].items())
                  + (f"; order {r['order']:.2f}" if "order" in r else "") + f"; power balance {r['balance']:.1e}")
    # Jacobi coupling with signals held over a step is first order: each tenfold smaller step
    # divides the error by ten (order 1 +- 0.15), down to 1e-5 s, where the reference's own error
    # (rtol 1e-11) is still far below.
    for r in rows[1:]:
        assert 0.85 < r["order"] < 1.15, rows
    finest = rows[-1]["errors"]
    assert finest["table.y1"] < 1e-3 and finest["foundation.y"] < 1e-3 and finest["table.phi2_dot"] < 1e-5, finest
    # The power balance of the coupled system (motor = dissipation in table, isolators and soil +
    # rate of stored energy) closes within the coupling error, and closes better as it shrinks.
    balances = [abs(r["balance"]) for r in rows]
    assert balances[0] < 1e-5 and balances[-1] < 1e-7 and balances[-1] < balances[0] / 10, balances


def test_libcosim_couples_the_same_system_as_the_fmpy_loop(fmu_path):
    ref = foundation.reference(foundation.SOILS["soft"], foundation.STUDY_TIME)
    system = scenarios.on_foundation(k_soil=foundation.SOILS["soft"])
    errs = {master: foundation.errors(run(system, 1e-4, foundation.STUDY_TIME), ref)
            for master, run in foundation.RUNNERS.items()}
    # Both are Jacobi masters at 1e-4 s: the same coupling error, within 10 % of each other
    # (libcosim samples its outputs after each step, fmpy's loop before it).
    for name in foundation.SIGNALS:
        assert errs["libcosim"][name] < 1.1 * errs["fmpy"][name] + 1e-9, (name, errs)
        assert errs["libcosim"][name] < 5e-3, (name, errs)


@pytest.mark.parametrize("soil", ["soft", "stiff"])
def test_largest_stable_communication_step(fmu_path, soil, capsys):
    limit, verdicts = foundation.stability_limit(foundation.SOILS[soil])
    free = foundation.free_response_stable(foundation.SOILS[soil])
    with capsys.disabled():
        print(f"\n{soil} soil: largest stable communication step {limit:g} s ("
              + "; ".join(f"{h:g} {'ok' if ok else 'no'}" for h, ok, _ in verdicts) + "); free response: "
              + "; ".join(f"{h:g} s {'decays' if ok else 'grows'}" for h, ok, _ in free))
    # Measured: 8.5e-3 s on both soils. The 300 rad/s forcing must be sampled about 3 times per
    # period or better; 1e-3 s and 2e-3 s are well inside.
    assert limit >= 5e-3, verdicts
    # The coupling itself, without the forcing, is stable at every step tried (up to 1 s): the
    # block weighs 4.3 times the table and the isolators are overdamped.
    assert all(ok for _, ok, _ in free), free


def test_soft_floor_example_writes_its_csv_and_picture(tmp_path, fmu_path, capsys):
    out = foundation.main(outdir=tmp_path)
    with capsys.disabled():
        print("\n" + ", ".join(f"{k} {v:.4g}" for k, v in out.items()))
    assert (tmp_path / "foundation.csv").exists() and (tmp_path / "foundation.png").stat().st_size > 20_000
    # The running table on the soft floor keeps its operating amplitude within 2 % of the rigid
    # floor's (model-notes 5: 0.3225 mm); the floor moves, but far less than the table.
    assert abs(out["steady_y1"] / 0.3225e-3 - 1) < 0.02, out
    assert 0 < out["steady_floor_y"] < 0.1 * out["steady_y1"], out
    assert abs(out["balance"]) < 1e-3, out


def _model_description(fmu_path):
    from fmpy import read_model_description
    md = read_model_description(fmu_path)
    return md, {v.name: v for v in md.modelVariables}


def test_model_exchange_sees_the_base_motion_as_continuous_inputs(fmu_path, tmp_path):
    """Through the ME interface, at random states and base motions, the derivatives equal the
    independent equations of notes 3 and 3b (vibtable.reference) to round-off."""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Model
    from vibtable.reference import _table_factory

    md, by_name = _model_description(fmu_path)
    model = FMU2Model(guid=md.guid, unzipDirectory=extract(fmu_path, str(tmp_path)),
                      modelIdentifier=md.modelExchange.modelIdentifier, instanceName="me")
    model.instantiate()
    model.setupExperiment(startTime=0.0)
    model.enterInitializationMode()
    model.exitInitializationMode()
    model.enterContinuousTimeMode()
    order = [by_name[n].valueReference for n in ("x_found", "y_found", "phi_found",
                                                 "x_found_dot", "y_found_dot", "phi_found_dot")]
    reference = _table_factory()
    rng = np.random.default_rng(3)
    state_scale = np.array([1e-4, 3e-4, 2e-4, 10.0, 3e-3, 3e-2, 1e-1, 7e-2, 300.0, 0.7, 0.7, 0.5])
    base_scale = np.array([1e-4, 1e-4, 1e-4, 1e-2, 1e-2, 1e-2])
    # The FMU's state order (fmi2GetContinuousStates) is its ModelStructure's Derivatives list.
    names = [u.variable.derivative.name for u in md.derivatives]
    layout = ["x1", "y1", "phi1", "phi2", "phi3", "x1_dot", "y1_dot", "phi1_dot", "phi2_dot", "phi3_dot",
              "flux_X", "flux_Y"]
    perm = [layout.index(n) for n in names]
    for _ in range(10):
        y = rng.normal(size=12) * state_scale
        base = rng.normal(size=6) * base_scale
        model.setContinuousStates(np.ctypeslib.as_ctypes(y[perm].copy()), 12)
        model.setReal(order, list(base))
        dx = np.ctypeslib.as_ctypes(np.zeros(12))
        model.getDerivatives(dx, 12)
        got = np.zeros(12)
        got[perm] = np.array(dx[:])
        want = reference(y, base)
        scale = np.abs(want) + 1e-12 * np.max(np.abs(want))
        assert np.max(np.abs(got - want) / scale) < 1e-9, (got, want)
    model.terminate()
    model.freeInstance()


def test_base_motion_input_derivatives_ramp_the_inputs_over_a_step(fmu_path, tmp_path):
    """fmi2SetRealInputDerivatives on y_found: one 0.2 s step with y_found ramped at r (and
    y_found_dot held at r, as a foundation model would give it) against the independent
    equations with y0(t) = r t, y0' = r, integrated by DOP853; the same with the ramp left out
    differs by far more."""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave
    from scipy.integrate import solve_ivp
    from vibtable.reference import _table_factory

    md, by_name = _model_description(fmu_path)
    rate, span = 2e-3, 0.2
    table = _table_factory()
    ref = solve_ivp(lambda t, y: table(y, np.array([0.0, rate * t, 0.0, 0.0, rate, 0.0])), (0.0, span), np.zeros(12),
                    method="DOP853", rtol=1e-11, atol=1e-15)
    vr = lambda n: by_name[n].valueReference

    def run(ramped):
        s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu_path, str(tmp_path / str(ramped))),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="ramp")
        s.instantiate()
        s.setReal([vr("tolerance")], [1e-9])
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
        s.setReal([vr("y_found_dot")], [rate])
        if ramped:
            s.setRealInputDerivatives([vr("y_found")], [1], [rate])
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=span)
        y1 = s.getReal([vr("y1")])[0]
        s.terminate()
        s.freeInstance()
        return y1

    want = ref.y[1, -1]
    err_ramped, err_held = abs(run(True) - want), abs(run(False) - want)
    print(f"\ny1 after a 0.2 s step with y_found ramped: error {err_ramped:.2e} m; held: {err_held:.2e} m (y1 {want:.4e} m)")
    # y1 is about 1.5e-4 m here; the ramp moves it by ~4e-4 m (y0 reaches 4e-4 m).
    assert err_ramped < 1e-7 * abs(want) + 1e-12, (err_ramped, want)
    assert err_held > 1e3 * err_ramped, (err_held, err_ramped)
