// Runs the FMU's transpiled WebAssembly component in node (issue 40), for the tests and the
// benchmark: `node run.mjs JOB.json`. The job names the jco output folder (`component`, holding
// vibtable.js), the instantiation token and the run (see host.js: startValues, stop, step,
// record, every, start); `stateIn` is a file of FMU-state bytes to set after initialization,
// `values` and `stateOut` are files to write the recorded values (float64, little endian, row by
// row) and the final state to. Prints one JSON line: points, seconds (the run's wall time), the
// logged messages.
import { readFile, writeFile } from "node:fs/promises";
import { pathToFileURL } from "node:url";
import { join } from "node:path";
import { load, run } from "../../docs/book/src/try/host.js";

const job = JSON.parse(await readFile(process.argv[2], "utf8"));
const { instantiate } = await import(pathToFileURL(join(job.component, "vibtable.js")).href);
const getCoreModule = async (name) => WebAssembly.compile(await readFile(join(job.component, name)));
const messages = [];
const component = await load(instantiate, getCoreModule, (...m) => messages.push(m));
const state = job.stateIn ? new Uint8Array(await readFile(job.stateIn)) : null;
const started = process.hrtime.bigint();
const result = run(component, job.token, { ...job, state });
const seconds = Number(process.hrtime.bigint() - started) / 1e9;
if (job.values) {
  const rows = new Float64Array(result.values.length * job.record.length);
  result.values.forEach((row, i) => rows.set(row, i * job.record.length));
  await writeFile(job.values, new Uint8Array(rows.buffer));
}
if (job.stateOut) {
  await writeFile(job.stateOut, result.finalState);
}
// The host's cost of one call: `callCost` get-float64 calls of one value on a fresh instance.
let callSeconds = null;
if (job.callCost) {
  const fmu = component.coSimulation.CoSimulationInstance.instantiateCoSimulation(
    "calls", job.token, "", false, false, false, false, new Uint32Array());
  const one = new Uint32Array([job.record[0]]);
  const t0 = process.hrtime.bigint();
  for (let i = 0; i < job.callCost; i++) {
    fmu.getFloat64(one);
  }
  callSeconds = Number(process.hrtime.bigint() - t0) / 1e9 / job.callCost;
  fmu[Symbol.dispose]();
}
console.log(JSON.stringify({ points: result.t.length, seconds, callSeconds, messages }));
