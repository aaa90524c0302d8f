import os
import pathlib
import shutil

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def fmu_path():
    """The packaged FMU; scripts/test.sh builds it before pytest runs."""
    path = pathlib.Path(os.environ.get("VIBTABLE_FMU", ROOT / "out" / "VibrationTable.fmu"))
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo run --release --bin build_fmu -- --skip-main-job` first")
    return str(path)


@pytest.fixture(scope="session")
def fmu3_path(fmu_path):
    """The FMI 3.0 archive build_fmu writes beside the FMI 2.0 one."""
    path = pathlib.Path(fmu_path).with_name(pathlib.Path(fmu_path).stem + "-fmi3.fmu")
    if not path.exists():
        pytest.fail(f"{path} is missing: build_fmu writes it beside {fmu_path}")
    return str(path)


@pytest.fixture
def chromium(tmp_path):
    """Headless Chromium's command line before the page: the browser, flags that keep it off the
    network and a fresh profile (test_documentation.py, test_book.py)."""
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        pytest.fail("chromium is not installed: run scripts/setup_system.sh")
    return [exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync",
            f"--user-data-dir={tmp_path / 'chromium-profile'}"]
