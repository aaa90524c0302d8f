"""The documentation inside the FMU renders in a real browser (headless Chromium): a screenshot
is taken and the rendered DOM is checked for the page's headings and pictures. The reference
results in extra/ follow the cross-check layout and agree with a fresh run."""

import io
import pathlib
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
HEADINGS = ["The machine", "Equations", "Corrections to the paper", "Motor, supply and external drives", "Solver",
            "Start-up from rest", "FMI 2.0 and FMI 3.0", "Variables", "Reference results"]


@pytest.fixture(scope="module")
def page(tmp_path_factory, fmu_path):
    d = tmp_path_factory.mktemp("doc")
    zipfile.ZipFile(fmu_path).extract("documentation/index.html", d)
    return d / "documentation" / "index.html"



def test_documentation_renders_in_headless_chromium(page, chromium):
    shot = ROOT / "out" / "documentation.png"
    shot.parent.mkdir(exist_ok=True)
    subprocess.run([*chromium, "--window-size=1100,3200", f"--screenshot={shot}", page.as_uri()],
                   check=True, capture_output=True, timeout=120)
    assert shot.stat().st_size > 50_000, "the screenshot is (nearly) empty"
    png = shot.read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    dom = subprocess.run([*chromium, "--dump-dom", page.as_uri()], check=True, capture_output=True,
                         text=True, timeout=120).stdout
    assert "<h1>VibrationTable: eccentric-pendulum vibration table</h1>" in dom
    for heading in HEADINGS:
        assert f">{heading}</h" in dom, heading
    assert dom.count("<svg") == 2, "the sketch and the start-up plot"
    assert "<code>omega0</code>" in dom and "<code>M_ext</code>" in dom


def test_reference_results_are_in_the_fmu_and_agree_with_a_fresh_run(fmu_path):
    z = zipfile.ZipFile(fmu_path)
    base = "extra/org.fmi-standard.fmi-ls-ref/"
    names = set(z.namelist())
    for f in ["fmi-ls-manifest.xml", "VibrationTable_ref.csv", "VibrationTable_ref.opt", "README.md"]:
        assert base + f in names, f
    opt = z.read(base + "VibrationTable_ref.opt").decode()
    assert "StopTime,     2.0" in opt and "StepSize,     0.001" in opt
    ref = np.genfromtxt(io.BytesIO(z.read(base + "VibrationTable_ref.csv")), delimiter=",", names=True)
    run = simulate_fmu(fmu_path, stop_time=2.0, output_interval=1e-3, output=["y1", "phi2"])
    assert len(ref) == len(run) == 2001
    # A run at the default tolerance 1e-6 agrees with the 1e-10 reference to 1e-4 of the
    # amplitude (y1) and 1e-4 rad (shaft angle).
    assert np.max(np.abs(run["y1"] - ref["y1"])) < 1e-4 * 0.3225e-3
    assert np.max(np.abs(run["phi2"] - ref["phi2"])) < 1e-4
    cross = ROOT / "out" / "crosscheck" / "2.0" / "cs" / "linux64" / "vibtable-fmu"
    assert any(cross.glob("*/VibrationTable/VibrationTable_ref.csv")), "cross-check folder"


def test_another_model_identifier_gives_a_valid_fmu(tmp_path, fmu_path):
    from fmpy import read_model_description
    from fmpy.validation import validate_fmu
    out = tmp_path / "VibTable2.fmu"
    subprocess.run(["cargo", "run", "--release", "-q", "--bin", "build_fmu", "--", "--model-identifier", "VibTable2",
                    "--out", str(out), "--skip-main-job"], cwd=ROOT, check=True, capture_output=True, timeout=600)
    assert "binaries/linux64/VibTable2.so" in zipfile.ZipFile(out).namelist()
    md = read_model_description(str(out))
    assert md.coSimulation.modelIdentifier == "VibTable2" and md.modelExchange.modelIdentifier == "VibTable2"
    assert md.generationDateAndTime and md.generationTool.startswith("vibtable-fmu")
    assert validate_fmu(str(out)) == []
    r = simulate_fmu(str(out), stop_time=0.5, output=["phi2_dot"])
    assert r["phi2_dot"][-1] > 100
