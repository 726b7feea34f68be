"""mpcue.sweep on a real Dask cluster: a `dask scheduler` and two `dask worker` processes on
loopback, started here. Each row must equal the metrics.json of the same run made by the CLI
directly; a configuration the CLI refuses is a row with its error, not a crash."""
import csv
import json
import os
import subprocess

import pytest

import sweep_support as support
from mpcue import sweep

MPCUE = support.mpcue_exe()
pytestmark = pytest.mark.skipif(MPCUE is None, reason="no mpcue executable (build it, or set MPCUE_EXE)")


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    c = support.DaskCluster(tmp_path_factory.mktemp("dask"), workers=2)
    yield c
    c.close()


def cli_metrics(tmp, drive, algorithm, overrides):
    out = os.path.join(tmp, f"direct-{drive}-{algorithm}-{sorted(overrides.items())}".replace(" ", ""))
    cfg = out + ".toml"
    with open(cfg, "w") as f:
        f.write(sweep.config_toml(overrides))
    subprocess.run([MPCUE, "run", "--scenario", drive, "--algorithm", algorithm, "--config", cfg,
                    "--quiet", "--out", out], check=True)
    with open(os.path.join(out, "metrics.json")) as f:
        return json.load(f)


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_the_cluster_has_two_workers(cluster):
    assert cluster.workers == 2


def test_rows_equal_the_clis_metrics_for_the_same_runs(cluster, tmp_path):
    out = tmp_path / "sweep"
    rc = sweep.main(["--scheduler", cluster.address, "--mpcue", MPCUE, "--quiet",
                     "--grid", "mpc.guess.lateral.position=0.5,4", "--drives", "scenario:double-s,scenario:lane-change",
                     "--algorithm", "mpc", "--out", str(out)])
    assert rc == 0
    rows = read_rows(out / "results.csv")
    assert len(rows) == 4
    assert {(r["drive"], float(r["config.mpc.guess.lateral.position"])) for r in rows} == {
        (d, p) for d in ("double-s", "lane-change") for p in (0.5, 4.0)}
    for r in rows:
        assert r["error"] == ""
        m = cli_metrics(str(tmp_path), r["drive"], "mpc", {"mpc.guess.lateral.position": float(r["config.mpc.guess.lateral.position"])})
        for ch in ("f_x", "f_y", "omega_z"):
            for key in ("reference_rmse", "rmse", "false_cue_share"):
                # CSV holds repr() of the float: exact.
                assert float(r[f"channels.{ch}.{key}"]) == m["channels"][ch][key], (r["drive"], ch, key)
        for axis, v in m["workspace_use"].items():
            assert float(r[f"workspace_use.{axis}"]) == v
        assert float(r["workspace_use"]) == max(m["workspace_use"].values())
        assert int(r["limit_violations"]) == m["limit_violations"]
        assert float(r["run_time_s"]) > 0
    # The two positions differ in what the platform does (the sweep did pass the key on).
    by = {(r["drive"], float(r["config.mpc.guess.lateral.position"])): r for r in rows}
    assert by[("double-s", 0.5)]["channels.f_y.reference_rmse"] != by[("double-s", 4.0)]["channels.f_y.reference_rmse"]
    with open(out / "summary.json") as f:
        s = json.load(f)
    assert s["runs"] == 4 and s["failed"] == 0 and s["workers"] == 2


def test_a_failing_configuration_is_an_error_row_and_the_rest_run(cluster, tmp_path):
    out = tmp_path / "sweep"
    # -1 is outside [mpc.lateral] position's valid range: the CLI refuses it with one line.
    rc = sweep.main(["--scheduler", cluster.address, "--mpcue", MPCUE, "--quiet",
                     "--grid", "mpc.lateral.position=-1,1", "--drives", "scenario:double-s",
                     "--algorithm", "mpc", "--out", str(out)])
    assert rc == 0
    rows = {float(r["config.mpc.lateral.position"]): r for r in read_rows(out / "results.csv")}
    assert "outside its valid range" in rows[-1.0]["error"]
    assert rows[-1.0]["channels.f_y.reference_rmse"] == ""
    assert rows[1.0]["error"] == "" and float(rows[1.0]["channels.f_y.reference_rmse"]) > 0
    # results.jsonl has the same rows, one a line, as they arrived.
    with open(out / "results.jsonl") as f:
        assert len(f.readlines()) == 2


def test_a_missing_log_is_an_error_row(cluster, tmp_path):
    out = tmp_path / "sweep"
    rc = sweep.main(["--scheduler", cluster.address, "--mpcue", MPCUE, "--quiet",
                     "--drives", f"{tmp_path}/no-such-log.csv,scenario:step-steer",
                     "--algorithm", "washout", "--out", str(out)])
    assert rc == 0
    rows = {r["drive"]: r for r in read_rows(out / "results.csv")}
    assert rows["no-such-log"]["error"] != ""
    assert rows["step-steer"]["error"] == ""


def test_a_drive_that_laps_gets_its_gap_closed_from_lap_2():
    def part(gaps):
        return {"tracking": {c: {"gap_closed": g} for c, g in gaps.items()}}
    bound = part({"f_x": 0.2, "f_y": 0.4, "f_z": None, "omega_z": 0.9})
    bound["from_second_lap"] = part({"f_x": 0.7, "f_y": 0.8, "f_z": 0.1, "omega_z": None})
    row = sweep.summarise({"bound": bound})
    assert row["gap_closed"] == pytest.approx(0.5)  # f_x, f_y, omega_z
    assert row["gap_closed_from_lap_2"] == pytest.approx(0.75)  # omega_z has no gap there
    assert row["bound.from_second_lap.tracking.f_z.gap_closed"] == 0.1
    # A drive that does not lap has neither column.
    del bound["from_second_lap"]
    row = sweep.summarise({"bound": bound})
    assert "gap_closed_from_lap_2" not in row
    assert not any(k.startswith("bound.from_second_lap") for k in row)


def test_config_toml_substitutes_keys_and_keeps_the_rest():
    base = "[mpc]\nhorizon_time = 1.0  # s\n\n[mpc.lateral]\nposition = 1.0  # m^-2\n"
    text = sweep.config_toml({"mpc.lateral.position": 2.5, "washout.sway.gain": 0.2}, base)
    import tomllib
    t = tomllib.loads(text)
    assert t["mpc"]["lateral"]["position"] == 2.5
    assert t["mpc"]["horizon_time"] == 1.0
    assert t["washout"]["sway"]["gain"] == 0.2
    assert "# m^-2" in text


def test_the_grid_is_the_product_of_its_keys():
    configs = sweep.grid_configs(sweep.parse_grid(["a.x=1,2,3", "b.y=fast,slow"]), {"c.z": 1})
    assert len(configs) == 6
    assert {"c.z": 1, "a.x": 3, "b.y": "slow"} in configs


def test_the_shared_lap_and_the_corpus_manifest_are_found_where_the_package_is_imported_from():
    # Staged into <build>/python the package is not beside data/: it finds the source tree the
    # build was configured from (a `lap` drive once pointed into <build>/data and every run failed).
    drives = sweep.parse_drives(["lap"])
    assert os.path.isfile(drives[0]["input"]), drives[0]["input"]
    assert os.path.isfile(os.path.join(sweep.data_dir(), "corpus", "corpus.csv"))
