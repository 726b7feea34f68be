#!/usr/bin/python3
"""Tunes the classical washout into a fair baseline on the corpus (docs/corpus.md, docs/washout.md):
per channel, the setting with the best tracking (sum over the drives of reference_rmse of the
perceived signal; side-slip pre-processing, generic-mid, 10 ms) among those with the fewest (none,
where any setting manages) final-limiter interventions on the channel's axes on the TRAINING drives
(and on the rest of the training material: the built-in scenarios and the shipped forza lap) of data/corpus/corpus.csv. The tilt-rate
limit is not tuned: it is the MPC's (3 deg/s on the whole roll and pitch rate).

    nice -n 19 /usr/bin/python3 tools/tune_washout.py build/mpcue              # tune on train
    /usr/bin/python3 tools/tune_washout.py build/mpcue --report validation     # report, defaults

Tuning prints the chosen [washout.*] values; copy them into WashoutParameters
(include/mpcue/cueing/classical_washout.hpp), then `build/mpcue config --out config/default.toml`.
--report runs the binary's defaults (or --config FILE) on the drives of one split and prints,
per drive, the tracking RMSE per channel, the final-limiter interventions and the largest roll
and pitch rates. Coordinate search over small grids, two runs at a time: some minutes. A
development tool, not part of the tests.
"""
import argparse, concurrent.futures, csv, itertools, json, os, subprocess, sys, tempfile

import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("cli")
ap.add_argument("--corpus", default="data/corpus/corpus.csv")
ap.add_argument("--split", default="train", help="drives to tune on (default train)")
ap.add_argument("--report", metavar="SPLIT", help="only report the defaults on this split")
ap.add_argument("--config", help="with --report: this TOML instead of the defaults")
ap.add_argument("--jobs", type=int, default=2)
args = ap.parse_args()

RESERVED = {"dirt-3", "alpine-1", "e-track-3"}  # for an independent check (issue 11): never used
corpus_dir = os.path.dirname(args.corpus)


def drives_of(split):
    with open(args.corpus) as f:
        rows = [r for r in csv.DictReader(f) if r["split"] == split]
    for r in rows:
        if r["track"].split("/")[-1] in RESERVED:
            raise SystemExit(f"{r['name']}: reserved track in the corpus")
    return [(r["name"], os.path.join(corpus_dir, r["name"] + ".csv")) for r in rows]


tmp = tempfile.mkdtemp()
CHANNELS = ("f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z")


def run_one(name, log, cfg, rates):
    """One drive, side-slip pre-processing; log is a file or ["--scenario", NAME]."""
    out = os.path.join(tmp, name)
    source = log if isinstance(log, list) else ["--input", log]
    if "--preprocess" not in source:
        source = source + ["--preprocess", "side-slip"]
    cmd = [args.cli, "run", "-q", *source, "--algorithm", "washout", "--platform", "generic-mid",
           "--out", out]
    if cfg:
        cmd += ["--config", cfg]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(r.stdout + r.stderr)
    base = out
    m = json.load(open(os.path.join(base, "metrics.json")))
    if rates:
        t = np.genfromtxt(os.path.join(base, "trajectory.csv"), delimiter=",", names=True)
        m["max_roll_rate"] = float(np.abs(t["platform_roll_velocity"]).max())
        m["max_pitch_rate"] = float(np.abs(t["platform_pitch_velocity"]).max())
    return m


def run_all(drives, cfg, rates=False):
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        return list(pool.map(lambda d: run_one(d[0], d[1], cfg, rates), drives))


def write_config(params):
    cfg = os.path.join(tmp, "c.toml")
    with open(cfg, "w") as f:
        for section, values in params.items():
            f.write(f"[{section}]\n" + "".join(f"{k} = {float(v)}\n" for k, v in values.items()))
    return cfg


if args.report:
    drives = drives_of(args.report)
    ms = run_all(drives, args.config, rates=True)
    print("| drive | " + " | ".join(f"{c} RMSE" for c in CHANNELS) +
          " | f_y false cues | limiter interventions (axes) | max roll rate | max pitch rate |")
    print("|---" * (len(CHANNELS) + 5) + "|")
    for (name, _), m in zip(drives, ms):
        hits = {a: n for a, n in m["limit_hits_per_axis"].items() if n}
        print(f"| {name} | " + " | ".join(f"{m['channels'][c]['reference_rmse']:.4f}" for c in CHANNELS)
              + f" | {m['channels']['f_y']['false_cue_share']:.3f} | {m['limit_hits']} {hits if hits else ''} | {np.degrees(m['max_roll_rate']):.2f} deg/s"
              f" | {np.degrees(m['max_pitch_rate']):.2f} deg/s |")
    sys.exit(0)

drives = drives_of(args.split)


# The other training material (docs/corpus.md): the built-in scenarios and the shipped lap must
# stay free of limiter interventions too (Cli.EveryScenarioRunsInsideTheLimitsWithoutTheLimiter);
# they do not enter the cost.
scenarios = [l.split()[0] for l in subprocess.run([args.cli, "scenarios"], capture_output=True,
                                                  text=True).stdout.splitlines()]
extra = [(f"scenario-{s}-{p}", ["--scenario", s, "--preprocess", p]) for s in scenarios
         for p in ("baseline", "side-slip")] + [
    ("forza", os.path.join(os.path.dirname(corpus_dir), "torcs_forza_berniw_100hz.csv"))]


def evaluate(params):
    ms = run_all(drives + extra, write_config(params))
    hits, worst, cost = {}, {}, {c: 0.0 for c in CHANNELS}
    for i, m in enumerate(ms):
        for axis, n in m["limit_hits_per_axis"].items():
            hits[axis] = hits.get(axis, 0) + n
            worst[axis] = max(worst.get(axis, 0), n)
        if i < len(drives):
            for c in cost:
                cost[c] += m["channels"][c]["reference_rmse"]
    return hits, cost


params = json.loads(os.environ["TUNE_START"]) if "TUNE_START" in os.environ else {
    "washout.surge": {"gain": 0.2, "omega_n": 3.0, "omega_b": 0.5},
    "washout.sway": {"gain": 0.3, "omega_n": 1.5, "omega_b": 0.5},
    "washout.heave": {"gain": 1.0},
    "washout.yaw": {"gain": 0.5, "omega_n": 0.6},
    "washout.tilt": {"longitudinal_gain": 1.0, "lateral_gain": 0.0, "omega_n": 3.0},
}
# (section, grid, axes that must stay free of limiter interventions, channel to minimise)
grids = [
    ("washout.yaw", {"gain": [0.1, 0.2, 0.3], "omega_n": [0.6, 1.0, 1.5, 2.5]}, ["yaw"], "omega_z"),
    ("washout.sway", {"gain": [0.15, 0.3, 0.45], "omega_n": [1.5, 2.5]}, ["y", "roll"], "f_y"),
    ("washout.tilt", {"lateral_gain": [0.0, 0.5]}, ["y", "roll"], "f_y"),
    ("washout.surge", {"gain": [0.1, 0.2, 0.35], "omega_n": [2.0, 3.0]}, ["x", "pitch"], "f_x"),
    ("washout.tilt", {"longitudinal_gain": [0.6, 1.0], "omega_n": [1.5, 3.0]}, ["x", "pitch"], "f_x"),
    ("washout.heave", {"gain": [0.5, 0.7, 1.0]}, ["z"], "f_z"),
]
ap_skip = os.environ.get("TUNE_SKIP", "")  # sections already chosen, e.g. "washout.yaw" (resume)
cache = {}
for section, grid, axes, channel in grids:
    if section in ap_skip.split(","):
        continue
    best = None
    keys = list(grid)
    for values in itertools.product(*(grid[k] for k in keys)):
        trial = {s: dict(v) for s, v in params.items()}
        trial[section].update(dict(zip(keys, values)))
        key = json.dumps(trial, sort_keys=True)
        if key not in cache:
            cache[key] = evaluate(trial)
        hits, cost = cache[key]
        n = sum(hits.get(a, 0) for a in axes)
        print(f"{section} {dict(zip(keys, values))} hits={[hits.get(a, 0) for a in axes]} "
              f"{channel}={cost[channel]:.4f} all={ {c: round(v, 4) for c, v in cost.items()} }", flush=True)
        # Fewest limiter interventions on the channel's axes first (none, if any setting manages),
        # then the best tracking.
        if best is None or (n, cost[channel]) < (best[0], best[1]):
            best = (n, cost[channel], dict(zip(keys, values)))
    params[section].update(best[2])
    print("BEST", section, best, flush=True)
print(json.dumps(params, indent=1))
