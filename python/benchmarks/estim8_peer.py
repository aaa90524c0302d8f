"""The calibration benchmark's peer: estim8 0.1.6 on the same FMU and record (run by
python/benchmarks/calibration.py in .venv-estim8, which scripts/setup_estim8.sh makes; estim8 is
AGPL-licensed and no dependency of vibtable).

    .venv-estim8/bin/python python/benchmarks/estim8_peer.py RECORD.csv SIGMA.json OUT.json \
        --method de --max-iter 30 --jobs 2 --parameters cy,muy,eps --bounds 0.5,1.5

The adapter, openly: estim8's FmuModel takes every variable with initial="exact" as a parameter
and converts its start value to float, which fails on this FMU's Boolean parameters and would
fit its states' start values; `TableModel` lists the Real parameters only and every output as an
observable. Its simulate is FmuModel.simulate's with two changes: the runs use the FMU's auto
stepper with interpolation (`solver_method = 3`, `interpolate_communication_points = true`, the
settings vibtable.calibrate runs with; an Integer and a Boolean that FmuModel cannot pass) at
the same tolerance 1e-10, and debug logging off (FmuModel turns it on, and every logged call
would then go through fmpy's logger). Each run appends a byte to a counter file, so that runs in
estim8's worker processes are counted too.
"""

import argparse
import json
import os
import time

import fmpy
import numpy as np
import pandas as pd
from estim8 import Estimator
from estim8.datatypes import Experiment, Simulation
from estim8.models import FmuModel

COUNTER = os.environ.get("ESTIM8_PEER_COUNTER", "/tmp/estim8-peer-runs")


class TableModel(FmuModel):
    def retrieve_variables(self):
        self.parameters, self.observables = {}, []
        for v in self._model_description.modelVariables:
            if v.causality == "parameter" and v.type == "Real" and v.name != "tolerance":
                self.parameters[v.name] = float(v.start)
            elif v.causality == "output":
                self.observables.append(v.name)

    def simulate(self, t0, t_end, stepsize, parameters={}, observe=None, replicate_ID=None, r_tol=None,
                 solver="CVode"):
        self._fmu.reset()
        start = {**self.parameters, **parameters, "solver_method": 3, "interpolate_communication_points": True}
        observe = observe or self.observables
        raw = fmpy.simulate_fmu(filename=self._unzip_dir, start_time=t0, stop_time=t_end, output_interval=stepsize,
                                relative_tolerance=r_tol or self.r_tol, output=observe, start_values=start,
                                fmi_type=self._fmi_type, validate=False, model_description=self._model_description,
                                fmu_instance=self._fmu, terminate=False)
        with open(COUNTER, "ab") as f:
            f.write(b".")
        sim = {"time": raw["time"], **{o: np.array(raw[o]) for o in observe}}
        return Simulation(sim, replicate_ID=replicate_ID) if replicate_ID else Simulation(sim)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("record")
    ap.add_argument("sigma")
    ap.add_argument("out")
    ap.add_argument("--fmu", default="out/VibrationTable.fmu")
    ap.add_argument("--method", default="de")
    ap.add_argument("--max-iter", type=int, default=30)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--parameters", default="cy,muy,eps")
    ap.add_argument("--bounds", default="0.5,1.5", help="bounds as factors of the FMU's start values")
    ap.add_argument("--profile", action="store_true",
                    help="then estim8's 95 %% intervals by its profile likelihood (local re-optimization)")
    args = ap.parse_args()
    record = pd.read_csv(args.record).set_index("time")
    sigma = json.loads(open(args.sigma).read())
    errors = pd.DataFrame({c: np.full(len(record), sigma[c]) for c in record.columns}, index=record.index)
    model = TableModel(args.fmu, fmi_type="CoSimulation", r_tol=1e-10)
    names = args.parameters.split(",")
    lo, hi = map(float, args.bounds.split(","))
    bounds = {p: [lo * model.parameters[p], hi * model.parameters[p]] for p in names}
    estimator = Estimator(model=model, bounds=bounds, data=Experiment(record, errors=errors),
                          t=[0.0, float(record.index[-1]), float(record.index[1] - record.index[0])], metric="WSS")
    open(COUNTER, "wb").close()
    t0 = time.perf_counter()
    kwargs = {"x0": [model.parameters[p] for p in names]} if args.method == "local" else {}
    estimates, info = estimator.estimate(method=args.method, max_iter=args.max_iter, n_jobs=args.jobs,
                                         optimizer_kwargs=kwargs)
    seconds = time.perf_counter() - t0
    runs = os.path.getsize(COUNTER)
    out = {"method": args.method, "max_iter": args.max_iter, "jobs": args.jobs, "seconds": seconds, "runs": runs,
           "estimates": {p: float(estimates[p]) for p in names}}
    if args.profile:
        # estim8's intervals: its profile likelihood from the estimate (each step re-optimizes the
        # other parameters by its local method), the 95 % threshold as it computes it.
        from estim8.profile import approximate_confidence_interval, calculate_negll_thresshold

        p_opt = {p: float(estimates[p]) for p in names}
        t1 = time.perf_counter()
        profiles = estimator.profile_likelihood(p_opt=p_opt, method="local", max_iter=args.max_iter,
                                                n_jobs=args.jobs, p_at_once=args.jobs)
        threshold = calculate_negll_thresshold(alpha=0.05, df=len(p_opt), mle_negll=estimator.objective(list(p_opt.values())))
        intervals = {}
        for p in names:
            samples = np.asarray(profiles[p])
            try:
                intervals[p] = list(map(float, approximate_confidence_interval(samples[:, 0], samples[:, 1], threshold)))
            except ValueError as e:  # estim8's own refusal: a profile too flat or too short
                intervals[p] = str(e)
        out.update(profile_seconds=time.perf_counter() - t1, profile_runs=os.path.getsize(COUNTER) - runs,
                   intervals=intervals)
    json.dump(out, open(args.out, "w"), indent=2)


if __name__ == "__main__":
    main()
