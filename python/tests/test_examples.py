"""The examples run: the five-line quick start, the pictures, and the design chart's sweep on an
embedded Dask cluster (the same code runs on a real cluster with --scheduler)."""

import pathlib
import runpy
import subprocess
import sys
from types import SimpleNamespace

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "python" / "examples"
# The example scripts' functions, loaded from their files (they import the vibtable package).
design_chart = SimpleNamespace(**runpy.run_path(str(EXAMPLES / "design_chart.py")))
pictures = SimpleNamespace(**runpy.run_path(str(EXAMPLES / "pictures.py")))


def test_quickstart_runs(fmu_path):
    script = ROOT / "python" / "examples" / "quickstart.py"
    assert len([line for line in script.read_text().splitlines() if line and not line.startswith(('"', "#"))]) <= 6
    run = subprocess.run([sys.executable, str(script)], cwd=ROOT, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "shaft speed at 2 s: 300." in run.stdout


def test_pictures_show_the_start_up_and_the_orbit(tmp_path, fmu_path):
    x_amp, y_amp = pictures.main(tmp_path)
    assert (tmp_path / "startup.png").stat().st_size > 20_000
    assert (tmp_path / "orbit.png").stat().st_size > 10_000
    assert abs(y_amp / 0.3225e-3 - 1) < 0.01 and abs(x_amp / 0.0949e-3 - 1) < 0.03


def test_design_chart_sweep_runs_on_a_local_dask_cluster(tmp_path, fmu_path, capsys):
    result = design_chart.main(outdir=tmp_path)
    out = capsys.readouterr().out
    assert "throughput:" in out and "100 %" in out
    with capsys.disabled():  # show the sweep's throughput in the CI log
        print("\n" + next(line for line in out.splitlines() if line.startswith("throughput:")))
    rows = result["rows"]
    assert len(rows) >= 300 and result["workers"] >= 1
    default = next(r for r in rows if r[0] == 314.0 and abs(r[1] - 1e-3) < 1e-12)
    # The default point is the paper's machine: model-notes section 5 figures within 1 %.
    assert abs(default[3] / 0.3225e-3 - 1) < 0.01 and abs(default[4] / 2.96 - 1) < 0.01, default
    # Above resonance the amplitude grows with the eccentricity at every frequency.
    for omega0 in {r[0] for r in rows}:
        amps = [r[3] for r in sorted(rows) if r[0] == omega0]
        assert np.all(np.diff(amps) > 0), omega0
    assert (tmp_path / "design_chart.png").exists() and (tmp_path / "design_chart.csv").exists()
