"""The FMU as a WebAssembly component (issue 40; the draft layered standard fmi-ls-wasm,
modelica/fmi-ls-wasm at commit c1aac17) in wasmtime: every FMI 3.0 archive carries it and its
manifest, it imports nothing but the FMI callbacks, it type-checks against the draft's worlds,
and it computes the native library's bits: the paper's start-up (out/startup.csv, written by the
main job through the native FMI 2.0 functions), the companions' runs, FMU states moved native ->
wasm -> native, and every refusal, with the same status and logged reason.

Expected answers come from the native library (a different binding, a different compiler back
end and instruction set), never from the component itself."""

import functools
import json
import pathlib
import struct
import re
import subprocess
import zipfile
import xml.etree.ElementTree as ET

import pytest

from vibtable import wasm

ROOT = pathlib.Path(__file__).resolve().parents[2]
WIT = ROOT / "src" / "wasm" / "wit"
WASM_TOOLS = ROOT / ".venv" / "bin" / "wasm-tools"
MODELS = ["VibrationTable", "InductionMotorDrive", "FrequencyConverter", "Foundation", "AmplitudeController"]


def archive(fmu_path, model):
    path = pathlib.Path(fmu_path).with_name(f"{model}-fmi3.fmu")
    if not path.exists():
        pytest.fail(f"{path} is missing: build_fmu writes it")
    return path


def description(path):
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    token = root.get("instantiationToken")
    vrs = {v.get("name"): int(v.get("valueReference")) for v in root.find("ModelVariables")}
    types = {v.get("name"): v.tag for v in root.find("ModelVariables")}
    causality = {v.get("name"): v.get("causality", "local") for v in root.find("ModelVariables")}
    return token, vrs, types, causality


@pytest.mark.parametrize("model", MODELS)
def test_every_fmi3_archive_carries_the_component_and_its_manifest(fmu_path, model):
    path = archive(fmu_path, model)
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
        # fmi-ls-wasm, section "FMU Archive Format": binaries/wasm32-wasip2/<modelIdentifier>.wasm
        # and extra/org.modelica.fmi-ls-wasm/manifest.xml; fmi-ls-manifest.xml is FMI 3.0's name.
        assert f"binaries/wasm32-wasip2/{model}.wasm" in names
        for manifest in ("manifest.xml", "fmi-ls-manifest.xml"):
            root = ET.fromstring(z.read(f"extra/org.modelica.fmi-ls-wasm/{manifest}"))
            ns = "{http://fmi-standard.org/fmi-ls-manifest}"
            assert root.tag == "fmiLayeredStandardManifest"
            assert root.get(ns + "fmi-ls-name") == "org.modelica.fmi-ls-wasm"
            assert root.get(ns + "fmi-ls-description") == "FMI Layered Standard for WebAssembly"
            assert re.fullmatch(r"\d+\.\d+\.\d+", root.get(ns + "fmi-ls-version"))
        # The FMI 2.0 archive has no component (fmi-ls-wasm maps the FMI 3.0 API only).
    with zipfile.ZipFile(pathlib.Path(fmu_path).with_name(f"{model}.fmu")) as z:
        assert not any("wasm" in n for n in z.namelist())


def test_the_component_imports_the_callbacks_and_nothing_else(fmu_path, tmp_path):
    component = tmp_path / "c.wasm"
    component.write_bytes(wasm.component_of(archive(fmu_path, "VibrationTable")))
    wit = subprocess.run([WASM_TOOLS, "component", "wit", component], capture_output=True, text=True, check=True).stdout
    world = wit.split("world root {", 1)[1].split("}", 1)[0]
    imports = sorted(re.findall(r"import ([^;]+);", world))
    exports = sorted(re.findall(r"export ([^;]+);", world))
    # types is a types-only instance (no functions); callbacks the logger. No wasi:*.
    assert imports == ["fmi:fmi3/callbacks@3.0.0", "fmi:fmi3/types@3.0.0"], world
    assert exports == ["fmi:fmi3/co-simulation@3.0.0", "fmi:fmi3/common@3.0.0", "fmi:fmi3/model-exchange@3.0.0"]
    callbacks = re.split(r"\n\s*(interface|world) ", wit.split("interface callbacks {", 1)[1])[0]
    assert re.findall(r"(\S+): func", callbacks) == ["log-message"], callbacks
    # The core module exports none of the C functions (the wasm build compiles them unexported).
    core = subprocess.run([WASM_TOOLS, "print", component], capture_output=True, text=True, check=True).stdout
    assert not re.search(r'\(export "fmi[23][A-Z]', core)


@pytest.mark.parametrize("world", ["co-simulation-fmu", "model-exchange-fmu"])
def test_the_component_targets_the_drafts_worlds(fmu_path, tmp_path, world):
    component = tmp_path / "c.wasm"
    component.write_bytes(wasm.component_of(archive(fmu_path, "VibrationTable")))
    # `wasm-tools component targets`: the component's imports are among the world's and its
    # exports include the world's, with the same types.
    result = subprocess.run([WASM_TOOLS, "component", "targets", WIT / "deps" / "fmi3", component, "--world", world],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def _startup_csv():
    path = ROOT / "out" / "startup.csv"
    if not path.exists():
        pytest.fail(f"{path} is missing: the main job (cargo run --release --bin build_fmu) writes it")
    lines = path.read_text().splitlines()
    names = lines[0].split(",")[1:]
    # Rust's `{:e}` is the shortest text that reads back as the same double: float() restores it.
    rows = [[float(x) for x in line.split(",")] for line in lines[1:]]
    return names, rows


def run_startup(fmu, vrs, names, step=1e-4, stop=2.0):
    """The main job's sequence (build_fmu/main_job.rs), through FMI 3.0's functions."""
    assert fmu.enter_initialization_mode(None, 0.0, stop) == "ok"
    assert fmu.exit_initialization_mode() == "ok"
    refs = [vrs[n] for n in names]
    steps = round(stop / step)
    rows = []
    for k in range(steps + 1):
        if k > 0:
            fmu.do_step((k - 1) * step, step, False)
        rows.append([k * step] + list(fmu.get_float64(refs)))
    assert fmu.terminate() == "ok"
    return rows


def test_the_startup_in_wasmtime_gives_the_native_main_jobs_bits(fmu_path):
    names, expected = _startup_csv()
    path = archive(fmu_path, "VibrationTable")
    token, vrs, _, _ = description(path)
    host = wasm.Host.from_fmu(path)
    fmu = host.instantiate_co_simulation("startup", token)
    rows = run_startup(fmu, vrs, names)
    fmu.free()
    assert len(rows) == len(expected) == 20001
    for got, want in zip(rows, expected):
        assert got[1:] == want[1:], f"t = {want[0]}"


def _float64_names(path, causalities=("output", "local", "input", "parameter")):
    _, vrs, types, causality = description(path)
    return [n for n in vrs if types[n] == "Float64" and causality[n] in causalities and n != "time"]


@pytest.mark.parametrize("model", MODELS[1:])
def test_each_companions_component_gives_its_native_librarys_bits(fmu_path, tmp_path, model):
    from test_companions import INPUTS
    path = archive(fmu_path, model)
    token, vrs, _, _ = description(path)
    names = _float64_names(path)
    runs = []
    for host in (wasm.NativeHost.from_fmu(path, tmp_path), wasm.Host.from_fmu(path)):
        fmu = host.instantiate_co_simulation(model, token)
        inputs = INPUTS[model]
        assert fmu.set_float64([vrs[n] for n in inputs], list(inputs.values())) == "ok"
        assert fmu.enter_initialization_mode(None, 0.0, 1.0) == "ok"
        assert fmu.exit_initialization_mode() == "ok"
        rows = []
        for k in range(200):
            fmu.do_step(k * 5e-3, 5e-3, False)
            rows.append(list(fmu.get_float64([vrs[n] for n in names])))
        runs.append(rows)
        fmu.free()
    assert runs[0] == runs[1]


def _started(host, token):
    """A Co-Simulation instance of `host`, initialized at t = 0 with no stop time."""
    fmu = host.instantiate_co_simulation("states", token)
    assert fmu.enter_initialization_mode(None, 0.0, None) == "ok"
    assert fmu.exit_initialization_mode() == "ok"
    return fmu


def _advance(fmu, t0, t1, h=1e-3, refs=()):
    """Steps from t0 to t1 at the communication points k h, as every host here computes them
    (run.mjs too); the values of `refs` at t1."""
    for k in range(round(t0 / h), round(t1 / h)):
        fmu.do_step(k * h, h, False)
    return list(fmu.get_float64(refs))


def test_fmu_states_move_native_to_wasm_to_native_with_the_same_bits(fmu_path, tmp_path):
    path = archive(fmu_path, "VibrationTable")
    token, vrs, _, _ = description(path)
    names = _float64_names(path)
    refs = [vrs[n] for n in names]
    native, component = wasm.NativeHost.from_fmu(path, tmp_path), wasm.Host.from_fmu(path)
    started = functools.partial(_started, token=token)
    advance = functools.partial(_advance, refs=refs)

    # The reference: one native instance straight through to 0.6 s.
    straight = started(native)
    advance(straight, 0.0, 0.2)
    at_02 = straight.get_fmu_state()
    values_04 = advance(straight, 0.2, 0.4)
    at_04 = straight.get_fmu_state()
    expected = advance(straight, 0.4, 0.6)
    # Native to 0.2 s; its bytes into the component, which goes on to 0.4 s and hands its bytes
    # back to a new native instance, which goes on to 0.6 s.
    inside = started(component)
    assert inside.set_fmu_state(at_02) == "ok"
    assert advance(inside, 0.2, 0.4) == values_04
    from_wasm = inside.get_fmu_state()
    assert bytes(from_wasm) == bytes(at_04), "the component's state bytes are the native library's"
    back = started(native)
    assert back.set_fmu_state(bytes(from_wasm)) == "ok"
    assert advance(back, 0.4, 0.6) == expected


# ---- node: the component transpiled by jco (build_fmu), run by scripts/node/run.mjs ----------

NODE_RUN = ROOT / "scripts" / "node" / "run.mjs"
JS_COMPONENT = ROOT / "docs" / "book" / "src" / "try" / "component"


def node_run(tmp_path, job):
    """Run `job` (see run.mjs) in node; returns its summary, with `values` as rows of floats."""
    if not (JS_COMPONENT / "vibtable.js").is_file():
        pytest.fail(f"{JS_COMPONENT} is missing: build_fmu transpiles the component there once "
                    "`bash scripts/setup_wasm.sh` has installed jco")
    values = tmp_path / "values.f64"
    job = {"component": str(JS_COMPONENT), "values": str(values), **job}
    path = tmp_path / "job.json"
    path.write_text(json.dumps(job))
    done = subprocess.run(["node", NODE_RUN, path], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    flat = struct.unpack(f"<{values.stat().st_size // 8}d", values.read_bytes())
    n = len(job["record"])
    summary["values"] = [list(flat[i:i + n]) for i in range(0, len(flat), n)]
    return summary


def test_the_startup_in_node_gives_the_native_main_jobs_bits(fmu_path, tmp_path):
    names, expected = _startup_csv()
    token, vrs, _, _ = description(archive(fmu_path, "VibrationTable"))
    summary = node_run(tmp_path, {"token": token, "stop": 2.0, "step": 1e-4, "record": [vrs[n] for n in names]})
    assert summary["points"] == len(expected) == 20001
    for got, want in zip(summary["values"], expected):
        assert got == want[1:], f"t = {want[0]}"


def test_fmu_states_move_native_to_node_to_native_with_the_same_bits(fmu_path, tmp_path):
    path = archive(fmu_path, "VibrationTable")
    token, vrs, _, _ = description(path)
    refs = [vrs[n] for n in _float64_names(path)]
    native = wasm.NativeHost.from_fmu(path, tmp_path)
    started = functools.partial(_started, native, token=token)
    advance = functools.partial(_advance, refs=refs)

    straight = started()
    advance(straight, 0.0, 0.2)
    (tmp_path / "at_02").write_bytes(straight.get_fmu_state())
    values_04 = advance(straight, 0.2, 0.4)
    at_04 = straight.get_fmu_state()
    expected = advance(straight, 0.4, 0.6)
    summary = node_run(tmp_path, {"token": token, "stop": 0.4, "step": 1e-3, "start": 0.2, "record": refs,
                                  "every": 200, "stateIn": str(tmp_path / "at_02"),
                                  "stateOut": str(tmp_path / "at_04")})
    assert summary["values"][-1] == values_04
    from_node = (tmp_path / "at_04").read_bytes()
    assert from_node == at_04, "node's state bytes are the native library's"
    back = started()
    assert back.set_fmu_state(from_node) == "ok"
    assert advance(back, 0.4, 0.6) == expected


# ---- refusals: the C-ABI suite's bad input that WIT can express, through both bindings -------

def _outcome(call):
    """What a call answered: its status (a StatusError's too), or the instance it made."""
    try:
        result = call()
    except wasm.StatusError as e:
        return ("status", e.status)
    if result is None or isinstance(result, (wasm.Instance, wasm.NativeInstance)):
        return ("instance", result is not None)
    return ("status", result) if isinstance(result, str) else ("value", result)


def _prepared(host, token, stage):
    fmu = host.instantiate_co_simulation("bad", token)
    if stage != "instantiated":
        assert fmu.enter_initialization_mode(None, 0.0, 10.0) == "ok"
        assert fmu.exit_initialization_mode() == "ok"
        fmu.do_step(0.0, 0.01, False)
    if stage == "terminated":
        assert fmu.terminate() == "ok"
    return fmu


def _bad_cases(vrs, state_bytes):
    """(name, stage, call on the instance or the host) for the refusals of tests/bad_input.rs,
    tests/fmi3.rs and tests/call_sequence.rs that a WIT call can make (WIT has no null pointers
    and no separate counts, so those cases have no counterpart)."""
    m1, power = vrs["m1"], vrs["P_motor"]
    return [
        ("unknown token", "host", lambda h, tok: h.instantiate_co_simulation("bad", "{not-a-token}")),
        ("empty instance name", "host", lambda h, tok: h.instantiate_co_simulation("", tok)),
        ("blank instance name", "host", lambda h, tok: h.instantiate_co_simulation("   ", tok)),
        ("event mode asked for", "host", lambda h, tok: h.instantiate_co_simulation("bad", tok, event_mode_used=True)),
        ("intermediate variables asked for", "host",
         lambda h, tok: h.instantiate_co_simulation("bad", tok, required_intermediate_variables=[m1])),
        ("unknown value reference", "instantiated", lambda f: f.get_float64([987654])),
        ("more values than references", "instantiated", lambda f: f.set_float64([m1], [300.0, 1.0])),
        ("parameter below its range", "instantiated", lambda f: f.set_float64([m1], [-5.0])),
        ("parameter NaN", "instantiated", lambda f: f.set_float64([m1], [float("nan")])),
        ("calculated output set", "instantiated", lambda f: f.set_float64([power], [1.0])),
        ("parameter set after initialization", "initialized", lambda f: f.set_float64([m1], [300.0])),
        ("Boolean of an unknown reference", "instantiated", lambda f: f.set_boolean([987654], [True])),
        ("UInt64 of a Float64", "initialized", lambda f: f.get_uint64([m1])),
        ("negative tolerance", "instantiated", lambda f: f.enter_initialization_mode(-1.0, 0.0, None)),
        ("stop before start", "instantiated", lambda f: f.enter_initialization_mode(None, 1.0, 0.5)),
        ("exit before enter", "instantiated", lambda f: f.exit_initialization_mode()),
        ("step before initialization", "instantiated", lambda f: f.do_step(0.0, 0.01, False)),
        ("negative step", "initialized", lambda f: f.do_step(0.01, -0.01, False)),
        ("step from another time", "initialized", lambda f: f.do_step(5.0, 0.01, False)),
        ("step after terminate", "terminated", lambda f: f.do_step(0.01, 0.01, False)),
        ("initialization twice", "initialized", lambda f: f.enter_initialization_mode(None, 0.0, None)),
        ("state of garbage bytes", "initialized", lambda f: f.set_fmu_state(b"not an FMU state")),
        ("state cut short", "initialized", lambda f: f.set_fmu_state(state_bytes[:-7])),
        ("state with a flipped byte", "initialized",
         lambda f: f.set_fmu_state(state_bytes[:40] + bytes([state_bytes[40] ^ 0xFF]) + state_bytes[41:])),
        ("empty state", "initialized", lambda f: f.set_fmu_state(b"")),
    ]


def test_every_refusal_comes_back_through_wit_with_the_native_status_and_reason(fmu_path, tmp_path):
    path = archive(fmu_path, "VibrationTable")
    token, vrs, _, _ = description(path)
    native, component = wasm.NativeHost.from_fmu(path, tmp_path), wasm.Host.from_fmu(path)
    state = _prepared(native, token, "initialized").get_fmu_state()
    refused = 0
    for name, stage, call in _bad_cases(vrs, state):
        seen = []
        for host in (native, component):
            before = len(host.messages)
            if stage == "host":
                outcome = _outcome(lambda: call(host, token))
            else:
                fmu = _prepared(host, token, stage)
                before = len(host.messages)
                outcome = _outcome(lambda: call(fmu))
                # The instance goes on: a refused call changes nothing.
                usable = fmu.get_float64([vrs["phi2_dot"]])
                fmu.free()
                outcome = (*outcome, usable)
            seen.append((outcome, host.messages[before:]))
        (native_outcome, native_log), (wasm_outcome, wasm_log) = seen
        assert wasm_outcome == native_outcome, name
        assert wasm_log == native_log, name
        # Every case is refused, with a reason.
        assert native_outcome[:2] in (("status", "error"), ("status", "discard"), ("instance", False)), name
        assert native_log and native_log[-1][1] in ("error", "discard"), (name, native_log)
        refused += 1
    assert refused == 25


def test_random_calls_through_wit_never_trap_the_component(fmu_path):
    """The wasm build's own path under random input: 3,000 calls of random methods with random
    value references, lengths, values and state bytes on three instances (either kind). A panic
    would trap (wasmtime raises its Trap, the host's Fatal); every answer must be a status."""
    import random
    path = archive(fmu_path, "VibrationTable")
    token, vrs, _, _ = description(path)
    host = wasm.Host.from_fmu(path)
    rng = random.Random(40)
    known = list(vrs.values())
    values = [0.0, -1.0, 1e300, -1e-300, float("nan"), float("inf"), 300.0, 1e-4]

    def refs():
        return [rng.choice(known + [rng.randrange(2**32)]) for _ in range(rng.randrange(4))]

    def floats(n):
        return [rng.choice(values) for _ in range(n)]

    instances = []
    state = b""
    calls = [
        lambda f: f.set_float64(r := refs(), floats(len(r) + rng.choice([0, 0, 1]))),
        lambda f: f.get_float64(refs()),
        lambda f: f.set_int32(refs(), [rng.randrange(-5, 5) for _ in range(rng.randrange(3))]),
        lambda f: f.get_uint64(refs()),
        lambda f: f.set_boolean(refs(), [rng.random() < 0.5 for _ in range(rng.randrange(3))]),
        lambda f: f.enter_initialization_mode(rng.choice([None, 1e-6, -1.0]), rng.choice(values), rng.choice([None, 2.0])),
        lambda f: f.exit_initialization_mode(),
        lambda f: f.do_step(rng.choice([0.0, 0.01, rng.random()]), rng.choice(values), rng.random() < 0.5)
        if f.interface == "co-simulation" else f.set_time(rng.choice(values)),
        lambda f: f.get_fmu_state(),
        lambda f: f.set_fmu_state(bytes(rng.randrange(256) for _ in range(rng.randrange(64))) if rng.random() < 0.5
                                  else state[:rng.randrange(len(state) + 1)]),
        lambda f: f.get_directional_derivative(refs(), refs(), floats(rng.randrange(4))),
        lambda f: f.get_adjoint_derivative(refs(), refs(), floats(rng.randrange(4))),
        lambda f: f.get_output_derivatives([(rng.choice(known), rng.randrange(4)) for _ in range(rng.randrange(3))])
        if f.interface == "co-simulation" else f.get_continuous_state_derivatives(),
        lambda f: f.set_debug_logging(rng.random() < 0.5, rng.choice([[], ["logAll"], ["nonsense", "\x00x"]])),
        lambda f: f.terminate(),
        lambda f: f.reset(),
        lambda f: f.get_clock(refs()),
        lambda f: f.set_string(refs(), ["a\x00b"] * rng.randrange(2)),
        lambda f: f.set_binary(refs(), [b"\x00\x01"] * rng.randrange(2)),
    ]
    answers = 0
    for _ in range(3000):
        if len(instances) < 3 or rng.random() < 0.01:
            if len(instances) == 3:
                instances.pop(rng.randrange(3)).free()
            kind = rng.choice(["co-simulation", "model-exchange"])
            make = host.instantiate_co_simulation if kind == "co-simulation" else host.instantiate_model_exchange
            instances.append(make(f"random{len(instances)}", token))
            continue
        fmu = rng.choice(instances)
        try:
            result = rng.choice(calls)(fmu)
        except wasm.StatusError as e:
            result = e.status
        if isinstance(result, (bytes, list)) and result and isinstance(result[0], int) and len(result) > 100:
            state = bytes(result)
        answers += 1
    for fmu in instances:
        fmu.free()
    assert answers > 2900
    # The component is alive after it all: a fresh instance runs a step.
    fmu = host.instantiate_co_simulation("after", token)
    assert fmu.enter_initialization_mode(None, 0.0, None) == "ok" and fmu.exit_initialization_mode() == "ok"
    assert getattr(fmu.do_step(0.0, 0.01, False), "last-successful-time") == 0.01
