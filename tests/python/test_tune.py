"""mpcue.tune: a tiny tuning (a few trials on built-in scenarios, a local Dask cluster) writes a
complete configuration the CLI loads, with every tuned parameter inside its range and every
other key at mpcue's default; and the objective's rules (infeasible on a limit violation)."""
import csv
import os
import subprocess
import tomllib

import pytest

import sweep_support as support
from mpcue import sweep, tune

MPCUE = support.mpcue_exe()
RANGES = {"washout.sway.gain": (0.1, 0.6), "mpc.lateral.position": (0.3, 3.0),
          "mpc.decay_time": (0.2, 1.0)}


@pytest.mark.skipif(MPCUE is None, reason="no mpcue executable (build it, or set MPCUE_EXE)")
def test_a_tiny_tuning_writes_a_loadable_configuration_inside_the_ranges(tmp_path):
    out = tmp_path / "tune"
    space = [f"{k}={lo}:{hi}" + (":log" if k.startswith("mpc.lateral") else "") for k, (lo, hi) in RANGES.items()]
    rc = tune.main(["--mpcue", MPCUE, "--quiet", "--workers", "2", "--trials", "3", "--startup-trials", "2",
                    "--train", "scenario:double-s,scenario:slalom", "--validation", "scenario:lane-change",
                    "--algorithm", "washout,mpc", "--no-train-eval", "--out", str(out)]
                   + [x for s in space for x in ("--space", s)])
    assert rc == 0
    with open(out / "best.toml", "rb") as f:
        best = sweep.flatten(tomllib.load(f))
    defaults = sweep.flatten(tomllib.loads(
        subprocess.run([MPCUE, "config"], capture_output=True, text=True, check=True).stdout))
    assert set(best) == set(defaults)  # complete: every key of `mpcue config`
    for key, (lo, hi) in RANGES.items():
        assert lo <= best[key] <= hi, key
    for key, value in defaults.items():
        if key not in RANGES:
            assert best[key] == value, key
    # The CLI loads it and runs both algorithms with it.
    subprocess.run([MPCUE, "run", "--scenario", "step-steer", "--algorithm", "washout,mpc", "--config",
                    str(out / "best.toml"), "--quiet", "--out", str(tmp_path / "check")], check=True)
    with open(out / "trials.csv", newline="") as f:
        trials = list(csv.DictReader(f))
    assert len(trials) == 6 and {t["algorithm"] for t in trials} == {"washout", "mpc"}
    with open(out / "results.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    phases = {r["phase"] for r in rows}
    assert phases == {"train-trial", "validation-eval"}
    # Training runs only on the training drives, the validation drive only evaluated.
    assert {r["drive"] for r in rows if r["phase"] == "train-trial"} == {"double-s", "slalom"}
    assert {r["drive"] for r in rows if r["phase"] == "validation-eval"} == {"lane-change"}
    assert all(r["error"] == "" for r in rows)
    report = (out / "report.html").read_text()
    assert "validation drives" in report and "best.toml" in report and "data:image/png;base64" in report


def row(**kw):
    r = {"drive": "d", "error": "", "limit_violations": 0, "non_finite_commands": 0, "samples": 100,
         "limit_hits": 0, "false_cue_share": 0.0, "workspace_use": 0.5,
         **{f"channels.{c}.reference_rmse": 1.0 for c in tune.CHANNELS}}
    r.update(kw)
    return r


BOUNDS = {"d": {"tracking": {c: {"nothing_rmse": 2.0, "bound_rmse": 0.0} for c in tune.CHANNELS}}}
W = {"false_cue": 0.5, "workspace": 2.0, "workspace_free": 0.9, "limiter": 1.0}


def test_the_objective_is_the_gap_closed_minus_the_penalties():
    value, parts = tune.score([row()], BOUNDS, W)
    assert parts["tracking_gap"] == pytest.approx(0.5)  # (2 - 1) / (2 - 0)
    assert value == pytest.approx(0.5)
    value, _ = tune.score([row(false_cue_share=0.2, workspace_use=1.0, limit_hits=10)], BOUNDS, W)
    assert value == pytest.approx(0.5 - 0.5 * 0.2 - 2.0 * 0.1 - 1.0 * 0.1)


@pytest.mark.parametrize("bad", [{"limit_violations": 1}, {"non_finite_commands": 3}, {"error": "boom"}])
def test_a_limit_violation_or_a_failed_run_makes_the_trial_infeasible(bad):
    value, parts = tune.score([row(), row(**bad)], BOUNDS, W)
    assert not parts["feasible"] and value == tune.INFEASIBLE
    assert value < tune.score([row(**{f"channels.{c}.reference_rmse": 50.0 for c in tune.CHANNELS})], BOUNDS, W)[0]


def test_keys_the_bound_depends_on_are_refused():
    with pytest.raises(SystemExit):
        tune.parse_space(["preprocessing.lateral.gain=0.1:1"])
    with pytest.raises(SystemExit):
        tune.parse_space(["mpc.max_tilt_rate=0.01:0.1"])
    assert tune.parse_space(["mpc.yaw.rate=0.01:1:log"]) == {"mpc": {"mpc.yaw.rate": (0.01, 1.0, True)}}
