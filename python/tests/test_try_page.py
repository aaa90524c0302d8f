"""The book's page that runs the FMU in the reader's browser (issue 40, docs/book/src/try.md), in
headless Chromium driven over the DevTools protocol: served by a static web server on this
machine, it loads nothing from anywhere else; the defaults' run gives the native main job's
figures; a changed parameter changes them as a native run does; bad input in a field gets a
message in the page and no run.

Expected figures come from the native library and from this file's own fit (numpy's least
squares), never from the page."""

import functools
import http.server
import json
import pathlib
import socketserver
import subprocess
import threading
import time
import zipfile
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from vibtable import wasm

ROOT = pathlib.Path(__file__).resolve().parents[2]
BOOK = ROOT / "out" / "book"


@pytest.fixture(scope="module")
def served():
    if not (BOOK / "try.html").is_file() or not (BOOK / "try" / "component" / "vibtable.js").is_file():
        pytest.fail(f"{BOOK}/try.html or its component is missing: build_fmu renders the book "
                    "(scripts/setup_book.sh) with the component transpiled (scripts/setup_wasm.sh)")
    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    handler = functools.partial(Quiet, directory=str(BOOK))
    with socketserver.TCPServer(("127.0.0.1", 0), handler) as server:
        threading.Thread(target=server.serve_forever, daemon=True).start()
        yield f"http://127.0.0.1:{server.server_address[1]}"
        server.shutdown()


class Page:
    """A page in headless Chromium, reached over the DevTools protocol (Runtime.evaluate)."""

    def __init__(self, chromium, url):
        import websocket
        self.process = subprocess.Popen([*chromium, "--remote-debugging-port=0", "--window-size=1000,1400", url],
                                        stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 60
        browser = None
        while time.monotonic() < deadline and browser is None:
            line = self.process.stderr.readline()
            if "DevTools listening on " in line:
                browser = line.split("DevTools listening on ", 1)[1].strip()
        assert browser, "Chromium did not open its DevTools endpoint"
        port = browser.split(":")[2].split("/")[0]
        import urllib.request
        targets = json.loads(urllib.request.urlopen(f"http://127.0.0.1:{port}/json").read())
        target = next(t for t in targets if t["type"] == "page")
        self.socket = websocket.create_connection(target["webSocketDebuggerUrl"], timeout=120)
        self.next_id = 0

    def evaluate(self, expression):
        self.next_id += 1
        self.socket.send(json.dumps({"id": self.next_id, "method": "Runtime.evaluate",
                                     "params": {"expression": expression, "returnByValue": True,
                                                "awaitPromise": True}}))
        while True:
            answer = json.loads(self.socket.recv())
            if answer.get("id") == self.next_id:
                result = answer["result"]
                assert "exceptionDetails" not in result, result
                return result["result"].get("value")

    def wait(self, expression, timeout=180):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            # The page may not have its elements yet: false until it does.
            value = self.evaluate(f"(() => {{ try {{ return {expression}; }} catch (e) {{ return false; }} }})()")
            if value:
                return value
            time.sleep(0.2)
        status = self.evaluate("document.getElementById('try-status').textContent")
        raise AssertionError(f"timed out waiting for {expression}; status: {status}")

    def close(self):
        self.socket.close()
        self.process.kill()
        self.process.wait()


@pytest.fixture
def page(chromium, served):
    p = Page(chromium, f"{served}/try.html")
    yield p, served
    p.close()


def native_run(fmu_path, tmp_path, start_values):
    """The page's run through the native library: y1 and the shaft speed at every 0.1 ms."""
    path = pathlib.Path(fmu_path).with_name("VibrationTable-fmi3.fmu")
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    token = root.get("instantiationToken")
    variables = {v.get("name"): v for v in root.find("ModelVariables")}
    vr = {n: int(v.get("valueReference")) for n, v in variables.items()}
    fmu = wasm.NativeHost.from_fmu(path, tmp_path).instantiate_co_simulation("native", token)
    assert fmu.set_float64([vr[n] for n in start_values], list(start_values.values())) == "ok"
    assert fmu.enter_initialization_mode(None, 0.0, 2.0) == "ok"
    assert fmu.exit_initialization_mode() == "ok"
    t, y1, speed = [0.0], *[[v] for v in fmu.get_float64([vr["y1"], vr["phi2_dot"]])]
    for k in range(20000):
        fmu.do_step(k * 1e-4, 1e-4, False)
        a, b = fmu.get_float64([vr["y1"], vr["phi2_dot"]])
        t.append((k + 1) * 1e-4)
        y1.append(a)
        speed.append(b)
    params = dict(zip(["m1", "m2", "m3", "cy", "k_load", "m_load"],
                      fmu.get_float64([vr[n] for n in ["m1", "m2", "m3", "cy", "k_load", "m_load"]])))
    fmu.free()
    return np.array(t), np.array(y1), np.array(speed), params


def expected_figures(t, y1, speed, p):
    """The figures by this test's own means: numpy's least squares over the last 0.2 s, the
    trapezoidal mean speed there, the first sample at or above the vertical resonance."""
    window = t >= t[-1] - 0.2 - 1e-12
    tw, yw, sw = t[window], y1[window], speed[window]
    mean = np.trapezoid(sw, tw) / (tw[-1] - tw[0])
    tau = tw - tw[0]
    basis = np.column_stack([np.ones_like(tau), tau, np.cos(mean * tau), np.sin(mean * tau)])
    c = np.linalg.lstsq(basis, yw, rcond=None)[0]
    resonance = np.sqrt(2 * p["cy"] / (p["m1"] + p["k_load"] * p["m_load"] + p["m2"] + p["m3"]))
    return {"endSpeed": speed[-1], "amplitude": np.hypot(c[2], c[3]), "passed": t[np.argmax(speed >= resonance)]}


def check(figures, expected):
    assert figures["endSpeed"] == expected["endSpeed"], "the component's bits are the native library's"
    # Two least-squares solutions of the same equations (Gaussian elimination against LAPACK),
    # with JavaScript's and numpy's sin and cos: they agree to rounding, far inside 1e-9.
    assert abs(figures["amplitude"] - expected["amplitude"]) <= 1e-9 * expected["amplitude"]
    assert figures["passed"] == pytest.approx(expected["passed"], abs=1e-12)


STATE = "document.getElementById('vibtable-try').dataset"


def test_the_defaults_run_in_the_page_gives_the_native_figures_and_loads_nothing_from_elsewhere(page, fmu_path,
                                                                                                 tmp_path):
    p, origin = page
    p.wait(f"{STATE}.runs === '1'")
    figures = json.loads(p.evaluate(f"{STATE}.figures"))
    t, y1, speed, params = native_run(fmu_path, tmp_path, {})
    # out/startup.csv, the main job's, ends at 300.08 rad/s (issue 40).
    assert round(figures["endSpeed"], 2) == 300.08
    check(figures, expected_figures(t, y1, speed, params))
    resources = p.evaluate("performance.getEntriesByType('resource').map(e => e.name)")
    assert resources and all(r.startswith(origin + "/") for r in resources), resources
    table = p.evaluate("document.querySelector('#try-figures tbody').innerText")
    assert "300.08" in table


def test_a_changed_parameter_changes_the_figures_as_a_native_run_does(page, fmu_path, tmp_path):
    p, _ = page
    p.wait(f"{STATE}.runs === '1'")
    p.evaluate("document.getElementById('try-m_load').value = '120'; document.getElementById('try-run').click()")
    p.wait(f"{STATE}.runs === '2'")
    figures = json.loads(p.evaluate(f"{STATE}.figures"))
    t, y1, speed, params = native_run(fmu_path, tmp_path, {"m_load": 120.0})
    check(figures, expected_figures(t, y1, speed, params))
    assert figures["endSpeed"] != 300.08
    # The previous run stays beside the new one.
    assert p.evaluate("document.querySelectorAll('#try-figures tbody tr').length") == 2


@pytest.mark.parametrize("text, message", [("", "m_load: enter a number"), ("abc", 'm_load: "abc" is not a number'),
                                           ("-5", "m_load")])
def test_bad_input_gets_a_message_and_no_run(page, text, message):
    p, _ = page
    p.wait(f"{STATE}.runs === '1'")
    p.evaluate(f"document.getElementById('try-m_load').value = {json.dumps(text)}; "
               "document.getElementById('try-run').click()")
    p.wait(f"{STATE}.state === 'refused'")
    status = p.evaluate("document.getElementById('try-status').textContent")
    assert message in status, status
    if text == "-5":
        # The FMU's own refusal, through its logger: the range of m_load (non-negative).
        assert status.startswith("not run: error: ") and "-5" in status, status
    assert p.evaluate(f"{STATE}.runs") == "1"
