"""vibtable.sweep on a real Dask cluster on this machine: `dask scheduler` and two `dask worker`
processes on 127.0.0.1, started as a user would from the command line, in an environment that
has fmpy, numpy and dask but not the vibtable package (the sweep uploads it). The result must
equal the embedded local cluster's; then one worker is killed in the middle of a sweep, which
must still complete with the same results and every point present."""

import os
import pathlib
import signal
import socket
import subprocess
import sys
import sysconfig
import time

import numpy as np
import pytest

import vibtable as vt

OUTPUTS = ["shaft_speed", "y1_amplitude", "overload", "M"]
# A few dozen points: 6 supply frequencies (V/f) x 5 eccentricities.
POINTS = [{"omega0": o, "u_supply": min(1.0, o / 314.0), "eps": e}
          for o in [220.0, 250.0, 280.0, 300.0, 314.0, 330.0] for e in [0.6e-3, 0.8e-3, 1.0e-3, 1.3e-3, 1.6e-3]]
TIMEOUT = 60  # s, for every start-up and shutdown of a cluster process


def _bare_environment(tmp):
    """A virtual environment that sees the project's installed packages (fmpy, dask, numpy) but
    not the editable vibtable: its site directory lists .venv's site-packages in a .pth file, and
    Python does not run the .pth files (the editable finder) of a directory added that way."""
    env_dir = tmp / "bare-env"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(env_dir)], check=True)
    python = env_dir / "bin" / "python"
    site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          check=True, capture_output=True, text=True).stdout.strip()
    pathlib.Path(site, "project-packages.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    check = subprocess.run([str(python), "-c", "import dask.distributed, fmpy, numpy\n"
                            "import importlib.util, sys; sys.exit(importlib.util.find_spec('vibtable') is not None)"],
                           env=env, cwd=tmp, capture_output=True, text=True)
    assert check.returncode == 0, f"the bare environment is not what the test needs: {check.stderr}"
    return python, env


def _port_is_free(port):
    """Nothing listens on the port any more: a connection is refused, and a server could bind it
    (SO_REUSEADDR, as servers do, so closed connections waiting out TIME_WAIT do not count)."""
    with socket.socket() as s:
        if s.connect_ex(("127.0.0.1", port)) == 0:
            return False
    with socket.socket() as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind(("127.0.0.1", port))
            return True
        except OSError:
            return False


class Cluster:
    """A scheduler and worker processes started by their command-line programs, each in its own
    process group (a worker's nanny and worker process are killed together)."""

    def __init__(self, python, env, tmp, workers=2):
        self.python, self.env, self.tmp = python, env, tmp
        self.scheduler_file = tmp / "scheduler.json"
        cli = "from distributed.cli.{0} import main; main()"
        self.scheduler = self._start(["-c", cli.format("dask_scheduler"), "--host", "127.0.0.1", "--port", "0",
                                      "--no-dashboard", "--scheduler-file", str(self.scheduler_file)], "scheduler")
        deadline = time.monotonic() + TIMEOUT
        while not self.scheduler_file.exists():
            assert time.monotonic() < deadline and self.scheduler.poll() is None, "the scheduler did not start"
            time.sleep(0.1)
        self.workers = [self._start(["-c", cli.format("dask_worker"), "--scheduler-file", str(self.scheduler_file),
                                     "--nworkers", "1", "--nthreads", "1", "--no-dashboard",
                                     "--death-timeout", str(TIMEOUT), "--local-directory", str(tmp / f"w{k}")],
                                    f"worker{k}") for k in range(workers)]

    def _start(self, args, name):
        log = open(self.tmp / f"{name}.log", "w")
        return subprocess.Popen([str(self.python), *args], env=self.env, cwd=self.tmp, stdout=log,
                                stderr=subprocess.STDOUT, start_new_session=True)

    def kill(self, process):
        os.killpg(process.pid, signal.SIGKILL)
        process.wait(TIMEOUT)

    def stop(self):
        for p in self.workers + [self.scheduler]:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in self.workers + [self.scheduler]:
            try:
                p.wait(TIMEOUT)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(TIMEOUT)


@pytest.fixture(scope="module")
def local_table(fmu_path):
    """The reference: the same sweep on an embedded local cluster."""
    return vt.sweep(fmu_path, POINTS, OUTPUTS, progress=False)


@pytest.fixture
def cluster(tmp_path):
    from dask.distributed import Client

    python, env = _bare_environment(tmp_path)
    c = Cluster(python, env, tmp_path)
    client = None
    try:
        client = Client(scheduler_file=str(c.scheduler_file), timeout=TIMEOUT)
        client.wait_for_workers(2, timeout=TIMEOUT)
        address = client.scheduler.address
        yield c, client
    finally:
        if client is not None:
            client.close()
        c.stop()
    port = int(address.rsplit(":", 1)[1])
    assert _port_is_free(port), f"the scheduler's port {port} is still taken"


def _same(table, reference):
    assert list(table.columns) == list(reference.columns)
    assert len(table) == len(reference) == len(POINTS)
    np.testing.assert_allclose(table[OUTPUTS].to_numpy(), reference[OUTPUTS].to_numpy(), rtol=1e-12, atol=0)


def test_a_cluster_started_by_hand_runs_the_sweep_like_the_local_one(cluster, local_table, fmu_path):
    c, client = cluster
    # The workers cannot import the package until the sweep uploads it.
    assert not any(client.run(lambda: __import__("importlib.util").util.find_spec("vibtable") is not None).values())
    table = vt.sweep(fmu_path, POINTS, OUTPUTS, client=client, progress=False)
    _same(table, local_table)
    assert table.attrs["workers"] == 2
    # A second sweep finds the package on the workers and uploads nothing (an upload leaves a
    # plugin on the scheduler for workers that join later; they must not pile up).
    plugins = lambda: client.run_on_scheduler(lambda dask_scheduler: len(dask_scheduler.worker_plugins))
    before = plugins()
    _same(vt.sweep(fmu_path, POINTS[:4] + POINTS[4:], OUTPUTS, client=client, progress=False), local_table)
    assert plugins() == before >= 1
    # Both workers took part (the scheduler spreads 30 tasks over 2 single-threaded workers).
    print(f"\ncluster of 2 workers: {table.attrs['throughput']:.1f} runs/s; local cluster "
          f"{local_table.attrs['throughput']:.1f} runs/s ({len(POINTS)} start-ups)")


def test_a_worker_killed_in_the_middle_of_a_sweep_loses_no_point(cluster, local_table, fmu_path):
    c, client = cluster
    killed = []

    def kill_one_worker(done, total):
        if done == total // 3 and not killed:
            c.kill(c.workers[0])
            killed.append(done)

    table = vt.sweep(fmu_path, POINTS, OUTPUTS, client=client, progress=kill_one_worker)
    assert killed, "the worker was not killed during the sweep"
    assert c.workers[0].poll() is not None
    _same(table, local_table)
    deadline = time.monotonic() + TIMEOUT
    while len(client.scheduler_info()["workers"]) != 1:
        assert time.monotonic() < deadline, "the scheduler did not notice the lost worker"
        time.sleep(0.1)


def test_a_point_that_fails_is_named_not_dropped(fmu_path):
    # m_load below its admissible range: the FMU refuses it, so that run raises.
    bad = POINTS[:3] + [{"omega0": 300.0, "m_load": -5.0}]
    with pytest.raises(vt.SweepError) as info:
        vt.sweep(fmu_path, bad, OUTPUTS, progress=False)
    assert len(info.value.missing) == 1 and info.value.missing[0][0] == 3
    assert "m_load" in str(info.value)


def test_names_that_are_not_the_fmus_are_refused_before_anything_runs(fmu_path):
    with pytest.raises(ValueError, match="no such variable: omega_0"):
        vt.sweep(fmu_path, {"omega_0": [300.0]}, OUTPUTS, progress=False)
    with pytest.raises(ValueError, match="unknown outputs: y9"):
        vt.sweep(fmu_path, {"omega0": 300.0}, ["y9_amplitude"], progress=False)
    with pytest.raises(ValueError, match="not settable.*P_motor"):
        vt.sweep(fmu_path, {"P_motor": 1.0}, OUTPUTS, progress=False)
    # A single value is a list of one.
    assert vt.sweeps.points_of({"omega0": 300.0, "eps": [1e-3, 2e-3]}) == [
        {"omega0": 300.0, "eps": 1e-3}, {"omega0": 300.0, "eps": 2e-3}]
