"""Sweeps: a grid of configurations x drives x algorithms, each run by the `mpcue` CLI, spread
over a Dask cluster (a local one by default). docs/scale-out.md.

    python3 -m mpcue.sweep --grid mpc.lateral.position=0.5,1,2 --drives scenario:double-s,lap \\
        --algorithm mpc,washout --workers 2 --out out/sweep

One row per run in OUT/results.csv (written as results arrive; a failed run is a row with its
error), the same rows in OUT/results.jsonl.
"""
import argparse
import csv
import itertools
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib

from mpcue._nested import flatten

# python/mpcue/sweep.py in the source tree, <build>/python/mpcue/sweep.py when staged.
_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
_PYTHON_DIR = os.path.dirname(_PACKAGE_DIR)
REPO = os.path.dirname(_PYTHON_DIR)

SHARED_LAP = "torcs_forza_berniw_100hz.csv"
# Reserved TORCS tracks (kept out of every corpus: never tuned or reported on).
RESERVED_TRACKS = ("dirt-3", "alpine-1", "e-track-3")
# The tracking channels the summary columns average (those every drive has a gap on).
SUMMARY_CHANNELS = ("f_x", "f_y", "omega_z")


def default_mpcue():
    """The mpcue executable: env MPCUE_EXE, else the build tree's."""
    if os.environ.get("MPCUE_EXE"):
        return os.environ["MPCUE_EXE"]
    # Staged into <build>/python: the executable is <build>/mpcue.
    staged = os.path.join(REPO, "mpcue")
    if os.path.isfile(staged) and os.access(staged, os.X_OK):
        return staged
    return os.path.join(REPO, "build", "mpcue")


def _staged_source_dir():
    """The source tree of the build the package is staged in (<build>/CMakeCache.txt), or ""."""
    try:
        with open(os.path.join(REPO, "CMakeCache.txt"), encoding="utf-8") as f:
            for line in f:
                if line.startswith("mpcue_SOURCE_DIR:"):
                    return line.split("=", 1)[1].strip()
    except OSError:
        pass
    return ""


def data_dir():
    """The project's data/ (the shared lap, the corpus manifest): env MPCUE_DATA_DIR, else the
    source tree's, found from the source checkout or from the build the package is staged in."""
    source = _staged_source_dir()
    for d in (os.environ.get("MPCUE_DATA_DIR", ""), os.path.join(REPO, "data"),
              os.path.join(source, "data") if source else ""):
        if d and os.path.isfile(os.path.join(d, SHARED_LAP)):
            return d
    return os.path.join(REPO, "data")


# ----------------------------------------------------------------------------- configurations


def parse_value(text):
    """A TOML scalar from the command line: int, float, true/false, or else a string."""
    t = text.strip()
    for parse in (int, float):
        try:
            return parse(t)
        except ValueError:
            pass
    if t in ("true", "false"):
        return t == "true"
    return t.strip('"')


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return json.dumps(str(v))


def config_toml(overrides, base_text=None):
    """TOML text with `section.sub.key = value` overrides: substituted into base_text (e.g. the
    output of `mpcue config`, comments kept) where the key is there, appended otherwise."""
    pending = dict(overrides)
    lines = []
    if base_text:
        section = ""
        for line in base_text.splitlines():
            s = line.strip()
            if s.startswith("[") and not s.startswith("[["):
                section = s.strip("[]").strip()
            elif "=" in s and not s.startswith("#"):
                key = s.split("=", 1)[0].strip()
                full = f"{section}.{key}" if section else key
                if full in pending:
                    comment = line[line.index("#"):] if "#" in line.split("=", 1)[1] else ""
                    line = f"{key} = {toml_value(pending.pop(full))}" + (
                        f"  {comment}" if comment else "")
            lines.append(line)
    sections = {}
    for full, value in pending.items():
        section, key = full.rsplit(".", 1) if "." in full else ("", full)
        sections.setdefault(section, []).append(f"{key} = {toml_value(value)}")
    for section, items in sections.items():
        lines.append("")
        if section:
            lines.append(f"[{section}]")
        lines.extend(items)
    text = "\n".join(lines) + "\n"
    tomllib.loads(text)  # a malformed value fails here, not in the CLI
    return text


def parse_grid(items):
    """`key=v1,v2,...` items -> {key: [values]}."""
    grid = {}
    for item in items:
        if "=" not in item:
            raise SystemExit(f"mpcue.sweep: error: --grid {item!r}: expected KEY=V1,V2,...")
        key, values = item.split("=", 1)
        grid[key.strip()] = [parse_value(v) for v in values.split(",") if v.strip()]
    return grid


def read_sweep_file(path):
    """A sweep file (TOML): [grid] key = [values], optional [base] fixed keys, optional
    top-level `drives = [...]` and `algorithms = [...]`."""
    with open(path, "rb") as f:
        spec = tomllib.load(f)
    grid = {k: (v if isinstance(v, list) else [v]) for k, v in flatten(spec.get("grid", {})).items()}
    return grid, flatten(spec.get("base", {})), spec.get("drives"), spec.get("algorithms")


def grid_configs(grid, base=None):
    """Every combination of the grid, each a dict of overrides (base keys first)."""
    keys = list(grid)
    combos = itertools.product(*(grid[k] for k in keys)) if keys else [()]
    return [{**(base or {}), **dict(zip(keys, values))} for values in combos]


# ----------------------------------------------------------------------------- drives


def read_manifest(manifest):
    with open(manifest, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        track = r.get("track", "").split("/")[-1]
        if track in RESERVED_TRACKS or any(r["name"].startswith(t + "_") for t in RESERVED_TRACKS):
            raise SystemExit(f"mpcue.sweep: error: {manifest}: {r['name']} is on a reserved track")
    return rows


def corpus_drives(split, corpus_dir, manifest=None):
    """The corpus's drives of one split ('train', 'validation', 'all') or one drive by name."""
    manifest = manifest or os.path.join(data_dir(), "corpus", "corpus.csv")
    rows = read_manifest(manifest)
    chosen = [r for r in rows if split in ("all", r["split"], r["name"])]
    if not chosen:
        raise SystemExit(f"mpcue.sweep: error: no drive of the corpus {manifest} is {split!r}")
    return [{"name": r["name"], "input": os.path.abspath(os.path.join(corpus_dir, r["name"] + ".csv")),
             "split": r["split"]} for r in chosen]


def parse_drives(specs, corpus_dir=None, manifest=None):
    """Drive specs: `scenario:NAME`, `lap` (the shared TORCS lap), `corpus:SPLIT|NAME`, or a log
    file path. Each drive is a dict: name, and scenario or input."""
    corpus_dir = corpus_dir or os.path.join(data_dir(), "corpus")
    drives = []
    for spec in specs:
        spec = spec.strip()
        if not spec:
            continue
        if spec.startswith("scenario:"):
            drives.append({"name": spec[9:], "scenario": spec[9:]})
        elif spec == "lap":
            drives.append({"name": "torcs-lap", "input": os.path.join(data_dir(), SHARED_LAP)})
        elif spec.startswith("corpus:"):
            drives.extend(corpus_drives(spec[7:], corpus_dir, manifest))
        else:
            name = os.path.splitext(os.path.basename(spec))[0]
            drives.append({"name": name, "input": os.path.abspath(spec)})
    return drives


# ----------------------------------------------------------------------------- the runner


def mean_gap_closed(part):
    """The tracking gap closed over SUMMARY_CHANNELS of a bound object (the whole drive's or a
    part's), None where no channel has one."""
    gaps = [part["tracking"][c]["gap_closed"] for c in SUMMARY_CHANNELS
            if part.get("tracking", {}).get(c, {}).get("gap_closed") is not None]
    return sum(gaps) / len(gaps) if gaps else None


def summarise(metrics):
    """One flat row of a metrics.json: every number under channels, workspace_use, solver,
    bound (tracking and fidelity), the counts, and the summary columns."""
    row = {}
    for ch, m in metrics.get("channels", {}).items():
        for k, v in m.items():
            row[f"channels.{ch}.{k}"] = v
    for axis, v in metrics.get("workspace_use", {}).items():
        row[f"workspace_use.{axis}"] = v
    for k in ("samples", "limit_hits", "limit_hit_episodes", "limit_violations", "non_finite_commands"):
        if k in metrics:
            row[k] = metrics[k]
    solver = metrics.get("solver")
    if solver:
        for k in ("fallbacks", "braking_fallbacks", "relaxed_solves", "iteration_limit_hits",
                  "time_limit_hits"):
            row[f"solver.{k}"] = solver.get(k)
    bound = metrics.get("bound")
    if bound:
        for target in ("tracking", "fidelity"):
            for ch, m in bound.get(target, {}).items():
                for k in ("nothing_rmse", "bound_rmse", "run_rmse", "gap_closed"):
                    row[f"bound.{target}.{ch}.{k}"] = m.get(k)
        row["gap_closed"] = mean_gap_closed(bound)
        # A drive that laps: what a lap memory previews (docs/bound.md, "Per lap").
        part = bound.get("from_second_lap")
        if part:
            for ch, m in part.get("tracking", {}).items():
                row[f"bound.from_second_lap.tracking.{ch}.gap_closed"] = m.get("gap_closed")
            row["gap_closed_from_lap_2"] = mean_gap_closed(part)
    shares = [metrics["channels"][c]["false_cue_share"] for c in SUMMARY_CHANNELS
              if c in metrics.get("channels", {})]
    row["false_cue_share"] = sum(shares) / len(shares) if shares else None
    ws = metrics.get("workspace_use", {})
    row["workspace_use"] = max(ws.values()) if ws else None
    return row


def _cli(mpcue, command, drive, out, work, options, config_text, preprocess, platform, timeout):
    """`mpcue COMMAND` (run or bound) on one drive into OUT, quietly; a configuration's text is
    written into WORK first. Raises RuntimeError with the CLI's last (error) line."""
    cmd = [mpcue, command]
    cmd += ["--scenario", drive["scenario"]] if "scenario" in drive else ["--input", drive["input"]]
    cmd += ["--quiet", "--out", out, *options]
    if config_text is not None:
        path = os.path.join(work, "config.toml")
        with open(path, "w") as f:
            f.write(config_text)
        cmd += ["--config", path]
    if preprocess:
        cmd += ["--preprocess", preprocess]
    if platform:
        cmd += ["--platform", platform]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    if r.returncode != 0:
        msg = (r.stderr.strip() or r.stdout.strip() or f"exit status {r.returncode}")
        raise RuntimeError(msg.splitlines()[-1])


def run_drive(mpcue, drive, algorithm, config_text=None, bound=False, preprocess=None,
              platform=None, keep_dir=None, timeout=3600):
    """Runs one (configuration, drive, algorithm) with the CLI and returns its metrics.json as a
    dict. The one place that knows how a run is made: the binding can replace it. No figures
    (--no-plots): a sweep reads only the metrics."""
    work = tempfile.mkdtemp(prefix="mpcue-run-")
    try:
        out = os.path.join(work, "out")
        options = ["--algorithm", algorithm, "--no-plots"] + (["--bound"] if bound else [])
        _cli(mpcue, "run", drive, out, work, options, config_text, preprocess, platform, timeout)
        with open(os.path.join(out, "metrics.json")) as f:
            metrics = json.load(f)
        if keep_dir:
            shutil.copytree(out, keep_dir, dirs_exist_ok=True)
        return metrics
    finally:
        shutil.rmtree(work, ignore_errors=True)


def bound_of_drive(mpcue, drive, config_text=None, preprocess=None, platform=None, timeout=3600):
    """`mpcue bound` of one drive (bound.json as a dict). It depends on the drive, the
    pre-processing, the platform, the MPC's limits and the evaluation's vestibular model, not
    on the washout's or the MPC's weights: a tuning computes it once per drive."""
    work = tempfile.mkdtemp(prefix="mpcue-bound-")
    try:
        _cli(mpcue, "bound", drive, work, work, [], config_text, preprocess, platform, timeout)
        with open(os.path.join(work, "bound.json")) as f:
            return json.load(f)
    finally:
        shutil.rmtree(work, ignore_errors=True)


def evaluate(task):
    """A Dask task: one run, as a row. Never raises: a failed run is a row with its error."""
    t0 = time.perf_counter()
    row = {"drive": task["drive"]["name"], "algorithm": task["algorithm"], **task.get("tags", {})}
    row.update({f"config.{k}": v for k, v in task.get("overrides", {}).items()})
    try:
        t1 = time.perf_counter()
        metrics = run_drive(task["mpcue"], task["drive"], task["algorithm"], task.get("config_text"),
                            bound=task.get("bound", False), preprocess=task.get("preprocess"),
                            platform=task.get("platform"), keep_dir=task.get("keep_dir"))
        row["run_time_s"] = time.perf_counter() - t1
        row.update(summarise(metrics))
        row["error"] = ""
    except Exception as e:  # noqa: BLE001 - every failure becomes the row's error
        row["error"] = f"{type(e).__name__}: {e}"
    row["task_time_s"] = time.perf_counter() - t0
    row["worker_pid"] = os.getpid()
    return row


# ----------------------------------------------------------------------------- the cluster


def make_client(scheduler=None, workers=2):
    """A Dask client: on the scheduler at tcp://HOST:PORT, else on a local cluster of `workers`
    processes of one thread each (a run is one single-threaded process)."""
    from distributed import Client, LocalCluster
    if scheduler:
        return Client(scheduler)
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           dashboard_address=":0")
    return Client(cluster)


class ResultsWriter:
    """Writes rows as they arrive: appended to results.jsonl at once, results.csv rewritten (its
    columns are the union of every row's) at most once a second and at close."""

    def __init__(self, out_dir, name="results"):
        os.makedirs(out_dir, exist_ok=True)
        self.csv_path = os.path.join(out_dir, name + ".csv")
        self.jsonl_path = os.path.join(out_dir, name + ".jsonl")
        self.rows, self.last = [], 0.0
        open(self.jsonl_path, "w").close()

    def add(self, row):
        self.rows.append(row)
        with open(self.jsonl_path, "a") as f:
            f.write(json.dumps(row) + "\n")
        if time.monotonic() - self.last > 1.0:
            self.flush()

    def flush(self):
        write_csv(self.csv_path, self.rows)
        self.last = time.monotonic()

    def close(self):
        """The final CSV, and results.parquet where pandas and pyarrow are installed (Debian 12
        does not package pyarrow: then the CSV only)."""
        self.flush()
        try:
            import pandas
            import pyarrow  # noqa: F401
        except ImportError:
            return
        pandas.read_csv(self.csv_path).to_parquet(self.csv_path[:-4] + ".parquet")


def write_csv(path, rows):
    columns = []
    for r in rows:
        columns.extend(k for k in r if k not in columns)
    first = [c for c in ("phase", "trial", "drive", "algorithm", "error") if c in columns]
    config = sorted(c for c in columns if c.startswith("config."))
    rest = [c for c in columns if c not in first and c not in config]
    tmp = path + ".part"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=first + config + rest, restval="")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if v is None else v) for k, v in r.items()})
    os.replace(tmp, path)


def run_tasks(client, tasks, writer=None, progress=True, label="runs"):
    """Submits every task, yields rows as they complete (a lost worker is an error row too)."""
    from distributed import as_completed
    futures = {client.submit(evaluate, t, pure=False): t for t in tasks}
    n, done, t0 = len(futures), 0, time.monotonic()
    for fut in as_completed(futures):
        task = futures[fut]
        try:
            row = fut.result()
        except Exception as e:  # noqa: BLE001 - the task itself never raises; its worker may die
            row = {"drive": task["drive"]["name"], "algorithm": task["algorithm"],
                   **task.get("tags", {}), **{f"config.{k}": v for k, v in task.get("overrides", {}).items()},
                   "error": f"{type(e).__name__}: {e}"}
        done += 1
        if writer:
            writer.add(row)
        if progress:
            el = time.monotonic() - t0
            eta = el / done * (n - done)
            status = "error: " + row["error"] if row.get("error") else f"{row.get('run_time_s', 0):.2f} s"
            print(f"[{done}/{n} {label}, {el:.0f} s, ~{eta:.0f} s left] {row['drive']} "
                  f"{row['algorithm']}: {status}", file=sys.stderr, flush=True)
        yield row


def collect(directory):
    """Rows of every metrics.json under directory (e.g. a Slurm array's outputs), sorted by path:
    run = the directory relative to it, drive and algorithm as metrics.json says."""
    rows = []
    for root, _, files in sorted(os.walk(directory)):
        if "metrics.json" in files:
            with open(os.path.join(root, "metrics.json")) as f:
                m = json.load(f)
            rows.append({"run": os.path.relpath(root, directory), "drive": m.get("drive"),
                         "algorithm": m.get("algorithm"), "error": "", **summarise(m)})
    return rows


# ----------------------------------------------------------------------------- the command


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m mpcue.sweep", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--grid", action="append", default=[], metavar="KEY=V1,V2,...",
                   help="a TOML key and its values (repeatable: the grid is their product)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="a key fixed in every configuration")
    p.add_argument("--sweep", metavar="FILE.toml", help="sweep file: [grid], [base], drives, algorithms")
    p.add_argument("--config", metavar="FILE.toml", help="base configuration the grid overrides")
    p.add_argument("--drives", default=None,
                   help="comma-separated: scenario:NAME, lap (the shared TORCS lap), "
                        "corpus:train|validation|all|NAME, or log paths (default scenario:double-s)")
    p.add_argument("--corpus-dir", default=None, help="where the corpus logs are (default data/corpus)")
    p.add_argument("--manifest", default=None, help="corpus manifest (default data/corpus/corpus.csv)")
    p.add_argument("--algorithm", default=None, help="comma-separated: mpc, washout (default mpc)")
    p.add_argument("--preprocess", default=None, help="passed to mpcue run")
    p.add_argument("--platform", default=None, help="passed to mpcue run")
    p.add_argument("--bound", action="store_true", help="mpcue run --bound: gap_closed per run")
    p.add_argument("--repeat", type=int, default=1, help="run every combination this many times")
    p.add_argument("--mpcue", default=None, help="mpcue executable (env MPCUE_EXE, default the build tree's)")
    p.add_argument("--workers", type=int, default=2, help="local cluster: worker processes")
    p.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT", help="use this Dask scheduler")
    p.add_argument("--out", default="out/sweep", help="output directory (results.csv)")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.add_argument("--collect", metavar="DIR",
                   help="run nothing: every DIR/**/metrics.json as a row of DIR/results.csv "
                        "(the Slurm recipe's outputs, docs/scale-out.md)")
    a = p.parse_args(argv)
    if a.collect:
        rows = collect(a.collect)
        write_csv(os.path.join(a.collect, "results.csv"), rows)
        if not a.quiet:
            print(f"mpcue.sweep: {len(rows)} runs -> {os.path.join(a.collect, 'results.csv')}",
                  file=sys.stderr)
        return 0 if rows else 1

    grid, base, drives_spec, algorithms = {}, {}, None, None
    if a.sweep:
        grid, base, drives_spec, algorithms = read_sweep_file(a.sweep)
    grid.update(parse_grid(a.grid))
    base.update({k: v[0] for k, v in parse_grid(a.set).items()})
    drives_spec = a.drives.split(",") if a.drives else (drives_spec or ["scenario:double-s"])
    algorithms = a.algorithm.split(",") if a.algorithm else (algorithms or ["mpc"])
    mpcue = os.path.abspath(a.mpcue or default_mpcue())
    if not os.access(mpcue, os.X_OK):
        raise SystemExit(f"mpcue.sweep: error: no mpcue executable at {mpcue} (--mpcue or MPCUE_EXE)")
    base_text = open(a.config).read() if a.config else None
    drives = parse_drives(drives_spec, a.corpus_dir, a.manifest)
    configs = grid_configs(grid, base)
    tasks = []
    for i, overrides in enumerate(configs):
        try:
            text = config_toml(overrides, base_text) if (overrides or base_text) else None
        except tomllib.TOMLDecodeError as e:
            raise SystemExit(f"mpcue.sweep: error: configuration {overrides}: {e}")
        for drive, algorithm, rep in itertools.product(drives, algorithms, range(a.repeat)):
            tasks.append({"mpcue": mpcue, "drive": drive, "algorithm": algorithm,
                          "config_text": text, "overrides": overrides, "bound": a.bound,
                          "preprocess": a.preprocess, "platform": a.platform,
                          "tags": {"config_id": i, **({"repeat": rep} if a.repeat > 1 else {})}})
    writer = ResultsWriter(a.out)
    t_start = time.monotonic()
    client = make_client(a.scheduler, a.workers)
    try:
        nworkers = len(client.scheduler_info()["workers"])
        t0 = time.monotonic()
        if not a.quiet:
            print(f"mpcue.sweep: {len(tasks)} runs ({len(configs)} configurations x {len(drives)} "
                  f"drives x {len(algorithms)} algorithms) on {nworkers} workers "
                  f"({a.scheduler or 'local cluster'})", file=sys.stderr, flush=True)
        rows = list(run_tasks(client, tasks, writer, progress=not a.quiet))
    finally:
        writer.close()
        client.close()
    wall = time.monotonic() - t0
    failed = sum(1 for r in rows if r.get("error"))
    run_time = sum(r.get("run_time_s", 0) or 0 for r in rows)
    summary = {"runs": len(rows), "failed": failed, "workers": nworkers, "wall_s": wall,
               "cluster_start_s": t0 - t_start,
               "sum_run_time_s": run_time, "runs_per_s": len(rows) / wall if wall else None,
               "results": writer.csv_path}
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    if not a.quiet:
        print(f"mpcue.sweep: {len(rows)} runs ({failed} failed) in {wall:.1f} s; "
              f"results {writer.csv_path}", file=sys.stderr)
    return 1 if failed == len(rows) and rows else 0


if __name__ == "__main__":
    sys.exit(main())
