"""The Slurm array recipe (scripts/slurm-array.sbatch, docs/scale-out.md) on a one-node Slurm:
one drive per array task, collected by `mpcue.sweep --collect`, equal to the CLI's own runs.
Where no Slurm controller answers, the test starts a private one-node cluster of its own
(scripts/slurm-one-node.sh: Debian's slurmctld, slurmd and munge); it skips, saying what is
missing, only where those are not installed or will not start."""
import csv
import json
import os
import shutil
import subprocess

import pytest

import sweep_support as support
from mpcue import sweep

MPCUE = support.mpcue_exe()
SCRIPT = os.path.join(support.SOURCE, "scripts", "slurm-array.sbatch")


ONE_NODE = os.path.join(support.SOURCE, "scripts", "slurm-one-node.sh")


def slurm_missing(env=None):
    for tool in ("sbatch", "sinfo"):
        if shutil.which(tool) is None:
            return (f"no {tool}: Slurm is not installed (apt-get install slurmctld slurmd "
                    "slurm-client munge; docs/scale-out.md)")
    r = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, timeout=20,
                       env=env)
    if r.returncode != 0:
        return "sinfo failed: no Slurm controller answers (" + (r.stderr.strip() or "no output") + ")"
    if not any(s.startswith(("idle", "mix", "alloc")) for s in r.stdout.split()):
        return f"no Slurm node is up (sinfo: {r.stdout.strip() or 'none'})"
    return None


def test_the_recipe_refuses_to_run_outside_an_array():
    r = subprocess.run(["bash", SCRIPT], capture_output=True, text=True, env={"PATH": os.environ["PATH"]})
    assert r.returncode == 2 and "usage" in r.stderr


def check_collected(tmp_path, out):
    assert sweep.main(["--collect", str(out), "--quiet"]) == 0
    with open(out / "results.csv", newline="") as f:
        rows = {r["drive"]: r for r in csv.DictReader(f)}
    assert set(rows) == {"double-s", "lane-change"}
    for name, r in rows.items():
        direct = tmp_path / f"direct-{name}"
        subprocess.run([MPCUE, "run", "--scenario", name, "--algorithm", "mpc", "--quiet", "--out",
                        str(direct)], check=True)
        m = json.loads((direct / "metrics.json").read_text())
        assert float(r["channels.f_y.reference_rmse"]) == m["channels"]["f_y"]["reference_rmse"]
        assert r["algorithm"] == "mpc"


@pytest.mark.skipif(MPCUE is None, reason="no mpcue executable (build it, or set MPCUE_EXE)")
def test_the_array_tasks_run_by_hand_are_collected_as_the_clis_runs(tmp_path):
    # What Slurm does for each task, without Slurm: the script with SLURM_ARRAY_TASK_ID set.
    drives = tmp_path / "drives.txt"
    drives.write_text("scenario:double-s\nscenario:lane-change\n")
    out = tmp_path / "out"
    for task in ("1", "2"):
        subprocess.run(["bash", SCRIPT, str(drives), str(out), "-", "--algorithm", "mpc"], check=True,
                       env={**os.environ, "MPCUE_EXE": MPCUE, "SLURM_ARRAY_TASK_ID": task})
    check_collected(tmp_path, out)


@pytest.fixture
def slurm(tmp_path_factory):
    """The environment sbatch needs: the cluster that answers, else a private one-node cluster."""
    if slurm_missing() is None:
        yield dict(os.environ)
        return
    if shutil.which("sbatch") is None:
        pytest.skip(slurm_missing())
    d = tmp_path_factory.mktemp("slurm")
    r = subprocess.run(["bash", ONE_NODE, "start", str(d)], capture_output=True, text=True,
                       timeout=60)
    if r.returncode != 0:
        pytest.skip("a one-node Slurm would not start: " + (r.stderr.strip() or r.stdout.strip()))
    try:
        env = {**os.environ, "SLURM_CONF": str(d / "slurm.conf")}
        assert slurm_missing(env) is None
        yield env
    finally:
        subprocess.run(["bash", ONE_NODE, "stop", str(d)], timeout=60)


@pytest.mark.skipif(MPCUE is None, reason="no mpcue executable (build it, or set MPCUE_EXE)")
def test_one_drive_per_array_task_on_a_one_node_slurm(tmp_path, slurm):
    drives = tmp_path / "drives.txt"
    drives.write_text("scenario:double-s\nscenario:lane-change\n")
    out = tmp_path / "out"
    subprocess.run(["sbatch", "--wait", "--array=1-2", f"--chdir={tmp_path}", SCRIPT, str(drives),
                    str(out), "-", "--algorithm", "mpc"], check=True, timeout=600,
                   env={**slurm, "MPCUE_EXE": MPCUE})
    check_collected(tmp_path, out)
