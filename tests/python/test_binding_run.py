"""mpcue.run(): a whole offline run from Python against the CLI's own outputs for the same drive
(metrics.json, trajectory.csv), and the arrays' lengths and units against physics."""

import csv
import json

import numpy as np
import pytest

from binding_support import TORCS_LAP, cli, require_extension

require_extension()
import mpcue  # noqa: E402


def cli_run(tmp_path, *args):
    out = tmp_path / "cli"
    cli("run", "--quiet", "--out", str(out), *args)
    metrics = json.loads((out / "metrics.json").read_text())
    with open(out / "trajectory.csv", newline="") as f:
        rows = list(csv.reader(f))
    # The CLI's text as written ("%.9g"), per column.
    columns = {name: [r[i] for r in rows[1:]] for i, name in enumerate(rows[0])}
    return metrics, columns


def without_solver_times(metrics):
    """The solvers' wall-clock times (solve_time_*) differ between two runs; nothing else may."""
    if isinstance(metrics, dict):
        return {k: without_solver_times(v) for k, v in metrics.items()
                if not k.startswith("solve_time")}
    if isinstance(metrics, list):
        return [without_solver_times(v) for v in metrics]
    return metrics


@pytest.mark.parametrize(
    "args, kwargs",
    [
        (["--algorithm", "mpc"], dict(algorithm="mpc")),
        (["--algorithm", "washout", "--preprocess", "baseline", "--scenario", "slalom"],
         dict(algorithm="washout", preprocess="baseline", scenario="slalom")),
        (["--algorithm", "washout", "--platform", "generic-hexapod", "--scenario", "braking"],
         dict(algorithm="washout", platform="generic-hexapod", scenario="braking")),
    ],
    ids=["mpc-double-s", "washout-baseline-slalom", "washout-hexapod-braking"],
)
def test_metrics_and_trajectory_equal_the_clis(tmp_path, args, kwargs):
    metrics, columns = cli_run(tmp_path, *args)
    r = mpcue.run(**kwargs)
    assert without_solver_times(r.metrics) == without_solver_times(metrics)
    assert r.columns == list(columns)
    for name, text in columns.items():
        # trajectory.csv holds "%.9g" of the same doubles.
        assert [f"{v:.9g}" for v in r[name]] == text, name


def test_metrics_keep_their_json_types():
    m = mpcue.run(algorithm="washout").metrics
    assert m["drive"] == "double-s" and m["algorithm"] == "washout"
    assert m["preprocess"] == "side-slip" and m["platform"] == "generic-mid"
    assert isinstance(m["samples"], int) and isinstance(m["channels"]["f_y"]["rmse"], float)
    assert m["limit_violations"] == 0 and m["non_finite_commands"] == 0


def test_the_bound_is_the_clis(tmp_path):
    metrics, _ = cli_run(tmp_path, "--algorithm", "washout", "--scenario", "step-steer",
                         "--bound")
    r = mpcue.run(algorithm="washout", scenario="step-steer", bound=True)
    assert "bound" in r.metrics
    assert without_solver_times(r.metrics) == without_solver_times(metrics)
    assert "bound" not in mpcue.run(algorithm="washout", scenario="step-steer").metrics


@pytest.mark.filterwarnings("ignore::mpcue.MpcueWarning")  # block_time at 0.02 s
def test_a_config_as_text_or_file_is_the_clis(tmp_path):
    # A key of the shipped configuration, changed: the same change by file (CLI and Python) and
    # by text must give the same run, and differ from the defaults.
    text = mpcue.default_config()
    assert "sample_time" in text
    changed = text.replace("sample_time = 0.01", "sample_time = 0.02", 1)
    assert changed != text
    path = tmp_path / "config.toml"
    path.write_text(changed)
    metrics, columns = cli_run(tmp_path, "--algorithm", "washout", "--config", str(path))
    by_file = mpcue.run(algorithm="washout", config=str(path))
    by_text = mpcue.run(algorithm="washout", config=changed)
    assert by_file.metrics == metrics == by_text.metrics
    assert by_file.sample_time == 0.02 and len(by_file) == len(columns["t"])


def test_arrays_have_one_value_per_tick_in_si_units():
    r = mpcue.run(algorithm="washout", scenario="braking")
    duration = next(s["duration_s"] for s in mpcue.scenarios() if s["name"] == "braking")
    t = r["t"]
    assert len(r) == r.metrics["samples"] == len(t)
    assert all(len(v) == len(t) for v in r.trajectory.values())
    np.testing.assert_allclose(np.diff(t), r.sample_time, rtol=1e-9)
    assert t[0] == 0.0 and abs(t[-1] - duration) <= r.sample_time
    # Before braking at t = 1 s: 30 m/s forward, f_z at its 1 g (the f channels are specific
    # force less its value at rest); then braking: f_x < 0, m/s^2.
    assert r["vehicle_f_z"][0] == pytest.approx(0.0, abs=1e-9)
    assert r["vehicle_v_x"][0] == pytest.approx(30.0, abs=0.1)
    assert r["vehicle_f_x"][(t > 1.5) & (t < 2.5)].max() < -5.0
    lim = mpcue.platform("generic-mid").limits
    for axis in mpcue.AXES:
        p = r[f"platform_{axis}"]
        assert lim[axis]["min_position"] - 1e-9 <= p.min() and p.max() <= lim[axis]["max_position"] + 1e-9


def test_a_log_file_runs_as_the_cli_does(tmp_path):
    # The first 12 s of the shared TORCS lap (header and rows as recorded).
    lines = TORCS_LAP.read_text().splitlines()
    short = tmp_path / "lap-start.csv"
    short.write_text("\n".join(lines[:1201]) + "\n")
    metrics, _ = cli_run(tmp_path, "--algorithm", "washout", "--input", str(short))
    r = mpcue.run(algorithm="washout", input=short)
    assert r.drive == "lap-start" and r.metrics == metrics


def test_other_threads_run_while_a_run_runs():
    # The run releases the GIL: a Python thread polling the clock meanwhile is never held up
    # for the run's duration (it would be, in one gap, if the GIL were kept).
    import threading
    import time

    done = []
    worker = threading.Thread(target=lambda: done.append(mpcue.run(algorithm="mpc")))
    start = time.perf_counter()
    worker.start()
    last, longest = start, 0.0
    while worker.is_alive():
        now = time.perf_counter()
        longest = max(longest, now - last)
        last = now
    worker.join()
    duration = time.perf_counter() - start
    assert done and len(done[0]) == 1001
    assert longest < 0.5 * duration, (longest, duration)
