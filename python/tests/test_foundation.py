"""Two-way coupling with a foundation FMU (issue: base-motion inputs, model-notes 3b), against
the packaged FMU: the table and python/fmus/Foundation.py (a 2000 kg block on soil springs and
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
