#!/usr/bin/python3
"""Tunes the classical washout into a fair baseline: per channel, the setting with the best
tracking (reference_rmse of the perceived signal) among those that stay inside the platform
limits on every shipped scenario and the recorded TORCS lap (data/), with both pre-processing
variants, without a single final-limiter intervention.

    /usr/bin/python3 tools/tune_washout.py build/mpcue data/torcs_forza_berniw_100hz.csv

Prints the chosen [washout.*] values; copy them into the defaults (src/cueing, then
`build/mpcue config --out config/default.toml`). Coordinate search over small grids, so it takes
a few minutes; it is a development tool, not part of the tests.
"""
import itertools, json, os, subprocess, sys, tempfile

cli, torcs = sys.argv[1], sys.argv[2]
scenarios = [l.split()[0] for l in subprocess.run([cli, "scenarios"], capture_output=True, text=True).stdout.splitlines()]
drives = [["--scenario", s] for s in scenarios] + [["--input", torcs]]
tmp = tempfile.mkdtemp()

def evaluate(params):
    cfg = os.path.join(tmp, "c.toml")
    with open(cfg, "w") as f:
        for section, values in params.items():
            f.write(f"[{section}]\n" + "".join(f"{k} = {float(v)}\n" for k, v in values.items()))
    hits, cost = {}, {"f_x": 0.0, "f_y": 0.0, "omega_z": 0.0}
    for d in drives:
        out = os.path.join(tmp, "o")
        r = subprocess.run([cli, "run", "-q", *d, "--preprocess", "both", "--config", cfg, "--out", out], capture_output=True, text=True)
        if r.returncode != 0:
            raise SystemExit(r.stdout + r.stderr)
        for v in ("washout-baseline", "washout-side-slip"):
            m = json.load(open(os.path.join(out, v, "metrics.json")))
            for axis, n in m["limit_hits_per_axis"].items():
                hits[axis] = hits.get(axis, 0) + n
            for c in cost:
                cost[c] += m["channels"][c]["reference_rmse"]
    return hits, cost

params = {
    "washout.surge": {"gain": 0.5, "omega_n": 4.0, "omega_b": 0.5},
    "washout.sway": {"gain": 0.3, "omega_n": 1.5, "omega_b": 0.5},
    "washout.yaw": {"gain": 0.4, "omega_n": 1.0},
    "washout.tilt": {"longitudinal_gain": 1.0, "lateral_gain": 0.0, "omega_n": 3.0},
}
grids = [
    ("washout.yaw", {"gain": [0.3, 0.4, 0.5, 0.7], "omega_n": [0.6, 1.0, 1.5, 2.0]}, ["yaw"], "omega_z"),
    ("washout.sway", {"gain": [0.3, 0.4, 0.5, 0.7, 1.0], "omega_n": [3.0, 4.0, 5.0, 6.5]}, ["y", "roll"], "f_y"),
    ("washout.surge", {"gain": [0.2, 0.3, 0.4, 0.6, 0.8], "omega_n": [3.0, 4.0, 5.0, 6.5]}, ["x", "pitch"], "f_x"),
]
for section, grid, axes, channel in grids:
    best = None
    keys = list(grid)
    for values in itertools.product(*(grid[k] for k in keys)):
        trial = {s: dict(v) for s, v in params.items()}
        trial[section].update(dict(zip(keys, values)))
        hits, cost = evaluate(trial)
        ok = all(hits.get(a, 0) == 0 for a in axes)
        print(f"{section} {dict(zip(keys, values))} hits={[hits.get(a, 0) for a in axes]} {channel}={cost[channel]:.4f}", flush=True)
        if ok and (best is None or cost[channel] < best[0]):
            best = (cost[channel], dict(zip(keys, values)))
    if best:
        params[section].update(best[1])
    print("BEST", section, best, flush=True)
print(json.dumps(params, indent=1))
