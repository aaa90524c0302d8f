"""The WebAssembly component against the native library on the same runs (issue 40).

    .venv/bin/python python/benchmarks/wasm_vs_native.py [--write]

Each run is 100 s of the paper's table from rest, y1 read after every communication step, at
the default stepper (Rodas5P) and at `auto` (solver_method 3), with communication steps of 100 s
(one step: the stepper's own cost, which the target of issue 40 is about), 1 s and 0.01 s
(10,000 steps: a master's grid, where the host's cost of a call shows). The native library runs
through its FMI 3.0 C functions (ctypes), the component in wasmtime-py 51 and, transpiled by
jco, in node 20 (V8); one process measures the native library and wasmtime side by side, node
is timed by itself (its own clock around the same run). The trajectories are compared bit for
bit before any time is taken: the error is the same over the whole trajectory because the
trajectory is the same. Times are the best of 5, taken interleaved; the ratio is the host's time
over native's. The host's per-call cost is one get-float64 of one value, on its own. With
`--write` the table goes to benchmarks/wasm.txt.
"""

import argparse
import json
import os
import pathlib
import platform
import struct
import subprocess
import sys
import tempfile
import time
import zipfile
import xml.etree.ElementTree as ET

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
from vibtable import wasm  # noqa: E402

FMU = ROOT / "out" / "VibrationTable-fmi3.fmu"
STOP, STEPS, REPEAT, CALLS = 100.0, (100.0, 1.0, 0.01), 5, 20000
METHODS = [("Rodas5P (default)", None), ("auto", 3)]


def description():
    with zipfile.ZipFile(FMU) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    return root.get("instantiationToken"), {v.get("name"): int(v.get("valueReference")) for v in root.find("ModelVariables")}


def run_in(host, token, vrs, method, step):
    fmu = host.instantiate_co_simulation("bench", token)
    if method is not None:
        assert fmu.set_int32([vrs["solver_method"]], [method]) == "ok"
    assert fmu.enter_initialization_mode(None, 0.0, STOP) == "ok"
    assert fmu.exit_initialization_mode() == "ok"
    y1 = [vrs["y1"]]
    out = []
    started = time.perf_counter()
    for k in range(round(STOP / step)):
        fmu.do_step(k * step, step, False)
        out.append(fmu.get_float64(y1)[0])
    seconds = time.perf_counter() - started
    fmu.free()
    return seconds, out


def run_in_node(tmp, token, vrs, method, step, call_cost=0):
    component = ROOT / "docs" / "book" / "src" / "try" / "component"
    values = tmp / "y1.f64"
    job = {"component": str(component), "token": token, "stop": STOP, "step": step, "record": [vrs["y1"]],
           "values": str(values), "callCost": call_cost,
           "startIntegers": [] if method is None else [[vrs["solver_method"], method]]}
    (tmp / "job.json").write_text(json.dumps(job))
    done = subprocess.run(["node", ROOT / "scripts" / "node" / "run.mjs", tmp / "job.json"], capture_output=True,
                          text=True, check=True)
    summary = json.loads(done.stdout)
    data = values.read_bytes()
    return summary, list(struct.unpack(f"<{len(data) // 8}d", data))[1:]


def call_cost(host, token, vrs):
    fmu = host.instantiate_co_simulation("calls", token)
    one = [vrs["y1"]]
    started = time.perf_counter()
    for _ in range(CALLS):
        fmu.get_float64(one)
    seconds = (time.perf_counter() - started) / CALLS
    fmu.free()
    return seconds


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--write", action="store_true", help="write the table to benchmarks/wasm.txt")
    args = parser.parse_args()
    token, vrs = description()
    component = wasm.component_of(FMU)
    hosts = (("native", "native (C ABI, ctypes)"), ("wasmtime", "wasmtime-py 51"), ("node", "node 20 (jco 1.42, V8)"))
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        native = wasm.NativeHost.from_fmu(FMU, tmp)
        component_host = wasm.Host(component)
        node_summary, _ = run_in_node(tmp, token, vrs, None, STOP, call_cost=CALLS)
        per_call = {"native": call_cost(native, token, vrs), "wasmtime": call_cost(component_host, token, vrs),
                    "node": node_summary["callSeconds"]}
        lines = [f"wasm_vs_native.py: 100 s from rest, y1 read after every communication step; best of {REPEAT}, "
                 "interleaved; every host's trajectory equal to native's bit for bit",
                 f"component {len(component)} bytes ({len(zipfile_deflated(component))} deflated in the archive); "
                 f"{os.cpu_count()} cores, {platform.processor() or platform.machine()}",
                 "host's cost of one get-float64 of one value (without stepping): " +
                 ", ".join(f"{name} {per_call[host] * 1e6:.1f} us" for host, name in hosts),
                 f"{'stepper':<18} {'step s':>6} {'host':<24} {'run s':>8} {'ratio':>6}"]
        for label, method in METHODS:
            for step in STEPS:
                best = {host: float("inf") for host, _ in hosts}
                reference = None
                for _ in range(REPEAT):
                    seconds, y1 = run_in(native, token, vrs, method, step)
                    best["native"] = min(best["native"], seconds)
                    reference = reference or y1
                    seconds, y1 = run_in(component_host, token, vrs, method, step)
                    assert y1 == reference, "wasmtime's trajectory differs from native's"
                    best["wasmtime"] = min(best["wasmtime"], seconds)
                    summary, y1 = run_in_node(tmp, token, vrs, method, step)
                    assert y1 == reference, "node's trajectory differs from native's"
                    best["node"] = min(best["node"], summary["seconds"])
                for host, name in hosts:
                    lines.append(f"{label:<18} {step:>6} {name:<24} {best[host]:8.3f} "
                                 f"{best[host] / best['native']:6.2f}")
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if args.write:
        (ROOT / "benchmarks" / "wasm.txt").write_text(text)


def zipfile_deflated(data: bytes) -> bytes:
    import zlib
    c = zlib.compressobj(6, zlib.DEFLATED, -15)
    return c.compress(data) + c.flush()


if __name__ == "__main__":
    main()
