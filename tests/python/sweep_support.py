"""Shared by the sweep, tune and Slurm tests: where the mpcue package and executable are, and a
real Dask scheduler with two workers on loopback."""
import json
import os
import subprocess
import sys
import time

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def python_dir():
    """<build>/python when the package is staged there with these modules, else the source's
    python/ (where mpcue is a namespace package)."""
    build = os.environ.get("MPCUE_BUILD_DIR") or os.path.join(SOURCE, "build")
    staged = os.path.join(build, "python")
    if os.path.isfile(os.path.join(staged, "mpcue", "sweep.py")):
        return staged
    return os.path.join(SOURCE, "python")


PYTHON_DIR = python_dir()
if PYTHON_DIR not in sys.path:
    sys.path.insert(0, PYTHON_DIR)


def mpcue_exe():
    exe = os.environ.get("MPCUE_EXE") or os.path.join(SOURCE, "build", "mpcue")
    return exe if os.access(exe, os.X_OK) else None


def env_with_package():
    env = dict(os.environ)
    env["PYTHONPATH"] = PYTHON_DIR + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


class DaskCluster:
    """`dask scheduler` and `dask worker` processes (the same programs, run by this interpreter)
    on 127.0.0.1; the scheduler picks a free port and says which in its scheduler file."""

    def __init__(self, tmp, workers=2):
        self.tmp, self.procs = str(tmp), []
        self.file = os.path.join(self.tmp, "scheduler.json")
        env = env_with_package()
        log = open(os.path.join(self.tmp, "dask.log"), "w")
        self.procs.append(subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
             "--port", "0", "--no-dashboard", "--scheduler-file", self.file],
            env=env, stdout=log, stderr=subprocess.STDOUT, cwd=self.tmp))
        deadline = time.monotonic() + 30
        while not os.path.exists(self.file) and time.monotonic() < deadline:
            time.sleep(0.1)
        with open(self.file) as f:
            self.address = json.load(f)["address"]
        for i in range(workers):
            self.procs.append(subprocess.Popen(
                [sys.executable, "-m", "distributed.cli.dask_worker", self.address, "--nthreads", "1",
                 "--no-dashboard", "--host", "127.0.0.1", "--name", f"w{i}",
                 "--local-directory", os.path.join(self.tmp, f"w{i}")],
                env=env, stdout=log, stderr=subprocess.STDOUT, cwd=self.tmp))
        from distributed import Client
        with Client(self.address) as client:
            client.wait_for_workers(workers, timeout=60)
            self.workers = len(client.scheduler_info()["workers"])

    def close(self):
        for p in reversed(self.procs):
            p.terminate()
        for p in self.procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
