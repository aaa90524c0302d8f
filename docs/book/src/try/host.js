// The FMU's WebAssembly component in a JavaScript host (issue 40): the same module for node
// (scripts/node/run.mjs, the tests and the benchmark) and for the book's page (try.md). The
// component is transpiled by jco at build time (`jco transpile --instantiation async`), so
// `instantiate(getCoreModule, imports)` is its only entry; the host grants it the FMI logger and
// nothing else.

/** Load the transpiled component; `onLog(name, status, category, message)` gets its messages. */
export async function load(instantiate, getCoreModule, onLog) {
  const callbacks = {
    logMessage: (name, status, category, message) => onLog(name, status, category, message),
    clockUpdate: () => {},
    lockPreemption: () => {},
    unlockPreemption: () => {},
  };
  // jco 1.42 looks the imports up without their version.
  return instantiate(getCoreModule, { "fmi:fmi3/callbacks": callbacks, "fmi:fmi3/types": {} });
}

/** A status other than ok is an error here, with the status and the call in its message. */
function ok(status, what) {
  if (status !== "ok") {
    throw new Error(`${what} returned ${status}`);
  }
}

/**
 * One Co-Simulation run from rest, as the main job runs it (build_fmu/main_job.rs): start values
 * (Float64 `startValues`, Int32 `startIntegers`, as [value reference, value]) set in Instantiated, Initialization Mode with stop time `stop`, then `stop / step`
 * communication steps, `record` (value references) read at every `every`-th point and `atEnd`
 * (value references) once, after the last step.
 * `state` (bytes) is set after initialization, the run then starting at `start`; the run's final
 * FMU state comes back as `finalState`. Returns { t, values (Float64Array per point), end (the
 * values of `atEnd`), finalState }.
 */
export function run(component, token, options) {
  const { startValues = [], startIntegers = [], stop, step, record = [], atEnd = [], every = 1, state = null, start = 0 } =
    options;
  const Instance = component.coSimulation.CoSimulationInstance;
  const fmu = Instance.instantiateCoSimulation("run", token, "", false, false, false, false, new Uint32Array());
  if (fmu === undefined) {
    throw new Error("instantiate-co-simulation returned none (the logger says why)");
  }
  try {
    if (startValues.length > 0) {
      const vrs = new Uint32Array(startValues.map(([vr]) => vr));
      ok(fmu.setFloat64(vrs, new Float64Array(startValues.map(([, v]) => v))), "set-float64");
    }
    if (startIntegers.length > 0) {
      const vrs = new Uint32Array(startIntegers.map(([vr]) => vr));
      ok(fmu.setInt32(vrs, new Int32Array(startIntegers.map(([, v]) => v))), "set-int32");
    }
    ok(fmu.enterInitializationMode(undefined, 0, stop), "enter-initialization-mode");
    ok(fmu.exitInitializationMode(), "exit-initialization-mode");
    if (state !== null) {
      ok(fmu.setFmuState(state), "set-fmu-state");
    }
    const refs = new Uint32Array(record);
    const t = [];
    const values = [];
    const first = Math.round(start / step);
    const steps = Math.round(stop / step);
    for (let k = first; k <= steps; k++) {
      if (k > first) {
        fmu.doStep((k - 1) * step, step, false);
      }
      if (refs.length > 0 && ((k - first) % every === 0 || k === steps)) {
        t.push(k * step);
        values.push(fmu.getFloat64(refs));
      }
    }
    const end = fmu.getFloat64(new Uint32Array(atEnd));
    const finalState = fmu.getFmuState();
    ok(fmu.terminate(), "terminate");
    return { t, values, end, finalState };
  } finally {
    fmu[Symbol.dispose]();
  }
}
