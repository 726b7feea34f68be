"""Automatic tuning: an Optuna search over named washout and MPC parameters on the corpus's
training drives, then the best configuration and the defaults on the validation drives, every
run by the `mpcue` CLI on a Dask cluster (a local one by default). docs/tuning.md.

    python3 -m mpcue.tune --corpus-dir data/corpus --algorithm washout,mpc --trials 40 \\
        --workers 2 --out out/tune

Writes OUT/best.toml (a complete configuration for `mpcue run --config`), OUT/results.csv
(every run, one row each), OUT/trials.csv (every trial's score and parameters) and
OUT/report.html.
"""
import argparse
import base64
import hashlib
import html
import io
import json
import math
import os
import subprocess
import sys
import time
import tomllib

from mpcue import sweep

CHANNELS = sweep.SUMMARY_CHANNELS
# Ranks below any feasible trial (TPE uses only the ranking).
INFEASIBLE = -1e6

# Default search space: key -> (low, high, log). Around the shipped defaults (docs/washout.md,
# docs/mpc.md). One weight per MPC subsystem stays fixed as the scale (a QP's solution does not
# change when every weight is scaled): perceived_force of longitudinal and lateral, the yaw
# perceived_rate. Limits (max_tilt_rate, limit_margin, tilt max_rate) are not tuned: they are
# the platform's and the perception threshold's, and the bound is computed with them.
DEFAULT_SPACE = {
    "washout": {
        "washout.surge.gain": (0.02, 0.5, True),
        "washout.surge.omega_n": (0.5, 8.0, True),
        "washout.sway.gain": (0.05, 1.0, True),
        "washout.sway.omega_n": (0.5, 8.0, True),
        "washout.heave.gain": (0.1, 1.0, True),
        "washout.yaw.gain": (0.02, 0.5, True),
        "washout.yaw.omega_n": (0.1, 3.0, True),
        "washout.tilt.longitudinal_gain": (0.0, 1.5, False),
        "washout.tilt.lateral_gain": (0.0, 1.5, False),
        "washout.tilt.omega_n": (0.5, 10.0, True),
    },
    "mpc": {
        "mpc.decay_time": (0.1, 3.0, True),
        "mpc.longitudinal.perceived_rate": (0.1, 100.0, True),
        "mpc.longitudinal.position": (0.1, 40.0, True),
        "mpc.longitudinal.velocity": (0.01, 10.0, True),
        "mpc.longitudinal.angle": (0.01, 10.0, True),
        "mpc.lateral.perceived_rate": (0.1, 100.0, True),
        "mpc.lateral.position": (0.1, 10.0, True),
        "mpc.lateral.velocity": (0.01, 10.0, True),
        "mpc.lateral.angle": (0.01, 10.0, True),
        "mpc.yaw.angle": (0.1, 10.0, True),
        "mpc.yaw.rate": (0.01, 1.0, True),
        # A guessed future (first laps, drives without a lap) is planned with these.
        "mpc.guess.longitudinal.perceived_rate": (0.1, 100.0, True),
        "mpc.guess.longitudinal.position": (0.1, 40.0, True),
        "mpc.guess.longitudinal.velocity": (0.1, 100.0, True),
        "mpc.guess.longitudinal.angle": (0.01, 10.0, True),
        "mpc.guess.lateral.perceived_rate": (0.1, 100.0, True),
        "mpc.guess.lateral.position": (0.1, 10.0, True),
        "mpc.guess.lateral.velocity": (0.1, 100.0, True),
        "mpc.guess.lateral.angle": (0.01, 10.0, True),
    },
}
# Keys the bound depends on: a tuning that changed them would compare with a stale bound.
BOUND_KEYS = ("preprocessing.", "mpc.max_tilt_rate", "mpc.limit_margin", "evaluation.", "run.",
              "input")


def parse_space(items):
    """`KEY=LOW:HIGH[:log]` items -> {algorithm: {key: (low, high, log)}}."""
    space = {}
    for item in items:
        try:
            key, rng = item.split("=", 1)
            parts = rng.split(":")
            low, high = float(parts[0]), float(parts[1])
            log = len(parts) > 2 and parts[2] == "log"
        except (ValueError, IndexError):
            raise SystemExit(f"mpcue.tune: error: --space {item!r}: expected KEY=LOW:HIGH[:log]")
        key = key.strip()
        algorithm = key.split(".")[0]
        if algorithm not in ("washout", "mpc") or key.startswith(BOUND_KEYS):
            raise SystemExit(f"mpcue.tune: error: --space {key}: only washout.* and mpc.* weights "
                             "and filters can be tuned (the bound depends on the others)")
        if not (low < high) or (log and low <= 0):
            raise SystemExit(f"mpcue.tune: error: --space {key}: need LOW < HIGH (and LOW > 0 for log)")
        space.setdefault(algorithm, {})[key] = (low, high, log)
    return space


def gap(nothing, bound, rmse):
    if rmse is None or nothing is None or bound is None or not nothing - bound > 1e-9 * nothing:
        return None
    return (nothing - rmse) / (nothing - bound)


def score(rows, bounds, w):
    """A trial's objective (maximised) from its runs on the training drives: the mean tracking
    gap closed over drives x channels (f_x, f_y, omega_z; the run's reference_rmse against each
    drive's cached bound) minus penalties for false cues, workspace use beyond the free share,
    and final-limiter interventions. Any failed run, limit violation or non-finite command
    makes the trial infeasible."""
    parts = {"feasible": True}
    for r in rows:
        if r.get("error") or (r.get("limit_violations") or 0) > 0 or (r.get("non_finite_commands") or 0) > 0:
            parts["feasible"] = False
    if not parts["feasible"] or not rows:
        return INFEASIBLE, {**parts, "feasible": False}
    gaps = []
    for r in rows:
        b = bounds[r["drive"]]["tracking"]
        for c in CHANNELS:
            g = gap(b[c]["nothing_rmse"], b[c]["bound_rmse"], r.get(f"channels.{c}.reference_rmse"))
            if g is not None:
                gaps.append(g)
    n = len(rows)
    parts["tracking_gap"] = sum(gaps) / len(gaps) if gaps else 0.0
    parts["false_cue_share"] = sum(r["false_cue_share"] for r in rows) / n
    parts["workspace_excess"] = sum(max(0.0, r["workspace_use"] - w["workspace_free"]) for r in rows) / n
    parts["limiter_share"] = sum(r.get("limit_hits", 0) / max(1, r.get("samples", 1)) for r in rows) / n
    value = (parts["tracking_gap"] - w["false_cue"] * parts["false_cue_share"]
             - w["workspace"] * parts["workspace_excess"] - w["limiter"] * parts["limiter_share"])
    return value, parts


def mpcue_defaults(mpcue):
    r = subprocess.run([mpcue, "config"], capture_output=True, text=True, check=True)
    return r.stdout


class Tuner:
    def __init__(self, a, client, mpcue):
        self.a, self.client, self.mpcue = a, client, mpcue
        self.defaults_text = mpcue_defaults(mpcue)
        self.defaults = sweep.flatten(tomllib.loads(self.defaults_text))
        self.base = {}
        if a.config:
            with open(a.config, "rb") as f:
                self.base = sweep.flatten(tomllib.load(f))
        self.weights = {"false_cue": a.false_cue_weight, "workspace": a.workspace_weight,
                        "workspace_free": a.workspace_free, "limiter": a.limiter_weight}
        self.writer = sweep.ResultsWriter(a.out)
        self.trials = []  # one dict per trial: algorithm, number, value, params, parts

    def current(self, key):
        """The value a key has before tuning: the base configuration's, else mpcue's default."""
        return self.base.get(key, self.defaults.get(key))

    def text(self, params):
        return sweep.config_toml({**self.base, **params}, self.defaults_text)

    def tasks(self, drives, algorithm, params, tags, bound=False):
        text = self.text(params)
        return [{"mpcue": self.mpcue, "drive": d, "algorithm": algorithm, "config_text": text,
                 "overrides": params, "bound": bound, "preprocess": self.a.preprocess,
                 "platform": self.a.platform, "tags": tags} for d in drives]

    def bounds(self, drives):
        """Each drive's bound, computed once and kept in OUT/bounds/ (keyed by the drive, the
        configuration, the pre-processing and the platform), so a second tuning reuses it."""
        text = self.text({})
        cache = os.path.join(self.a.out, "bounds")
        os.makedirs(cache, exist_ok=True)
        out, futures = {}, {}
        for d in drives:
            key = hashlib.sha1(json.dumps([d, text, self.a.preprocess, self.a.platform,
                                           os.path.getmtime(d["input"]) if "input" in d else 0],
                                          sort_keys=True).encode()).hexdigest()[:16]
            path = os.path.join(cache, f"{d['name']}-{key}.json")
            if os.path.exists(path):
                with open(path) as f:
                    out[d["name"]] = json.load(f)
            else:
                futures[d["name"]] = (path, self.client.submit(
                    sweep.bound_of_drive, self.mpcue, d, text, self.a.preprocess, self.a.platform,
                    pure=False))
        for name, (path, f) in futures.items():
            try:
                out[name] = f.result()
            except Exception as e:  # noqa: BLE001
                raise SystemExit(f"mpcue.tune: error: the bound of {name}: {e}")
            with open(path, "w") as g:
                json.dump(out[name], g)
        return out

    def study(self, algorithm, space, drives, bounds):
        import optuna
        optuna.logging.set_verbosity(optuna.logging.WARNING)
        study = optuna.create_study(direction="maximize",
                                    sampler=optuna.samplers.TPESampler(
                                        seed=self.a.seed, n_startup_trials=self.a.startup_trials))
        dist = {k: optuna.distributions.FloatDistribution(lo, hi, log=log)
                for k, (lo, hi, log) in space.items()}
        current = {k: min(max(float(self.current(k)), lo), hi)
                   for k, (lo, hi, _) in space.items()}
        study.enqueue_trial(current)  # trial 0: the current configuration
        done, t0 = 0, time.monotonic()
        best = None
        n_trials = self.a.trials[algorithm]
        while done < n_trials:
            batch = [study.ask(dist) for _ in range(min(self.a.parallel_trials, n_trials - done))]
            tasks = []
            for trial in batch:
                tasks += self.tasks(drives, algorithm, dict(trial.params),
                                    {"phase": "train-trial", "trial": trial.number})
            rows = {t.number: [] for t in batch}
            for row in sweep.run_tasks(self.client, tasks, self.writer, progress=False):
                rows[row["trial"]].append(row)
            for trial in batch:
                value, parts = score(rows[trial.number], bounds, self.weights)
                study.tell(trial, value)
                rec = {"algorithm": algorithm, "trial": trial.number, "value": value, **parts,
                       **{f"param.{k}": v for k, v in trial.params.items()}}
                self.trials.append(rec)
                done += 1
                if best is None or value > best["value"]:
                    best = rec
                if not self.a.quiet:
                    print(f"mpcue.tune: {algorithm} trial {trial.number + 1}/{n_trials} "
                          f"score {value:+.4f} (tracking gap {parts.get('tracking_gap', float('nan')):.3f})"
                          f"{'' if parts['feasible'] else ' infeasible'}; best {best['value']:+.4f}; "
                          f"{time.monotonic() - t0:.0f} s", file=sys.stderr, flush=True)
            self.writer.flush()
            sweep.write_csv(os.path.join(self.a.out, "trials.csv"), self.trials)
        feasible = [t for t in study.trials if t.value is not None and t.value > INFEASIBLE]
        if not feasible:
            return None, current
        return dict(study.best_trial.params), current

    def evaluate(self, algorithm, configs, splits):
        """Each named configuration on each split's drives, with --bound (exact gap_closed)."""
        tasks = []
        for label, params in configs.items():
            for split, drives in splits.items():
                tasks += self.tasks(drives, algorithm, params,
                                    {"phase": f"{split}-eval", "setting": label}, bound=True)
        rows = list(sweep.run_tasks(self.client, tasks, self.writer, progress=not self.a.quiet,
                                    label=f"{algorithm} evaluation runs"))
        self.writer.flush()
        return rows


def mean(values):
    v = [x for x in values if x is not None and not (isinstance(x, float) and math.isnan(x))]
    return sum(v) / len(v) if v else None


def fmt(v, digits=3):
    if v is None or v == "":
        return "–"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return html.escape(str(v))


def history_figure(trials):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    algorithms = sorted({t["algorithm"] for t in trials})
    fig, axes = plt.subplots(1, len(algorithms), figsize=(5.5 * len(algorithms), 3.6), squeeze=False)
    for ax, alg in zip(axes[0], algorithms):
        ts = [t for t in trials if t["algorithm"] == alg]
        xs = [t["trial"] for t in ts]
        ys = [t["value"] if t["feasible"] else None for t in ts]
        ax.plot([x for x, y in zip(xs, ys) if y is not None], [y for y in ys if y is not None],
                "o", ms=4, color="tab:blue", label="trial")
        bad = [x for x, y in zip(xs, ys) if y is None]
        if bad:
            ax.plot(bad, [min(y for y in ys if y is not None) if any(y is not None for y in ys) else 0] * len(bad),
                    "x", color="tab:red", label="infeasible")
        run, best = [], -math.inf
        for y in ys:
            best = max(best, y if y is not None else -math.inf)
            run.append(best if best > -math.inf else None)
        ax.step(xs, run, where="post", color="tab:orange", label="best so far")
        ax.axhline(ys[0] if ys and ys[0] is not None else 0, color="grey", lw=0.8, ls="--",
                   label="current defaults (trial 0)")
        ax.set_title(f"{alg}: optimisation history")
        ax.set_xlabel("trial")
        ax.set_ylabel("objective (train)")
        ax.legend(loc="lower right", fontsize=8, framealpha=0.8)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode()


def summary_tables(rows):
    """{algorithm: {split: {setting: {drive: row}}}} of the evaluation rows."""
    out = {}
    for r in rows:
        split = r["phase"][:-5]
        out.setdefault(r["algorithm"], {}).setdefault(split, {}).setdefault(r["setting"], {})[r["drive"]] = r
    return out


def split_means(table):
    """Per setting: mean tracking gap_closed per channel and overall, false cues, workspace."""
    res = {}
    for setting, drives in table.items():
        rs = list(drives.values())
        res[setting] = {
            **{c: mean([r.get(f"bound.tracking.{c}.gap_closed") for r in rs]) for c in CHANNELS},
            "gap_closed": mean([r.get("gap_closed") for r in rs]),
            "false_cue_share": mean([r.get("false_cue_share") for r in rs]),
            "workspace_use": mean([r.get("workspace_use") for r in rs]),
            "limit_violations": sum(r.get("limit_violations") or 0 for r in rs),
            "errors": sum(1 for r in rs if r.get("error")),
        }
    return res


def write_report(path, a, eval_rows, trials, best, spaces, defaults, best_text):
    tables = summary_tables(eval_rows)
    cols = ["f_x", "f_y", "omega_z"]
    h = ["<!doctype html><html><head><meta charset='utf-8'><title>mpcue tuning report</title>",
         "<style>body{font-family:sans-serif;max-width:75em;margin:1em auto;padding:0 1em}"
         "table{border-collapse:collapse;margin:0.5em 0 1.5em}td,th{border:1px solid #bbb;"
         "padding:0.2em 0.5em;text-align:right}th{background:#eee}td:first-child{text-align:left}"
         ".up{color:#070}.down{color:#a00}pre{background:#f6f6f6;padding:0.5em;overflow:auto;"
         "max-height:30em}</style></head><body>",
         "<h1>mpcue tuning report</h1>",
         f"<p>{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; mpcue {html.escape(a.mpcue_path)}; "
         f"{len(trials)} trials; objective (maximised, training drives): mean tracking gap closed "
         f"over drives &times; f_x, f_y, &omega;_z &minus; {a.false_cue_weight} &times; false-cue share "
         f"&minus; {a.workspace_weight} &times; workspace use above {a.workspace_free} &minus; "
         f"{a.limiter_weight} &times; final-limiter share; a limit violation, a non-finite command or "
         "a failed run makes a trial infeasible. Evaluation tables: every run with <code>--bound</code> "
         "(exact <code>gap_closed</code>, docs/bound.md): 0 is doing nothing, 1 the achievable bound.</p>"]
    for alg in sorted(tables):
        h.append(f"<h2>{html.escape(alg)}</h2>")
        means = {}
        for split in ("validation", "train"):
            if split not in tables[alg]:
                continue
            m = split_means(tables[alg][split])
            means[split] = m
            h.append(f"<h3>{split} drives: tracking gap closed (mean over drives)</h3><table><tr><th>setting</th>"
                     + "".join(f"<th>{c}</th>" for c in cols)
                     + "<th>mean</th><th>false-cue share</th><th>workspace use</th><th>limit violations</th>"
                     "<th>failed runs</th></tr>")
            for setting in ("defaults", "best"):
                if setting in m:
                    s = m[setting]
                    h.append(f"<tr><td>{setting}</td>" + "".join(f"<td>{fmt(s[c])}</td>" for c in cols)
                             + f"<td><b>{fmt(s['gap_closed'])}</b></td><td>{fmt(s['false_cue_share'])}</td>"
                             f"<td>{fmt(s['workspace_use'])}</td><td>{s['limit_violations']}</td>"
                             f"<td>{s['errors']}</td></tr>")
            if "defaults" in m and "best" in m and m["best"]["gap_closed"] is not None \
                    and m["defaults"]["gap_closed"] is not None:
                d = m["best"]["gap_closed"] - m["defaults"]["gap_closed"]
                cls = "up" if d > 0 else "down"
                h.append(f"<tr><td>improvement</td>" + "".join(
                    f"<td>{fmt(None if m['best'][c] is None or m['defaults'][c] is None else m['best'][c] - m['defaults'][c])}</td>"
                    for c in cols) + f"<td class='{cls}'><b>{d:+.3f}</b></td><td colspan=4></td></tr>")
            h.append("</table>")
            h.append(f"<details><summary>per drive ({split})</summary><table><tr><th>drive</th><th>setting</th>"
                     + "".join(f"<th>{c}</th>" for c in cols)
                     + "<th>mean</th><th>false-cue share</th><th>workspace use</th><th>limit hits</th>"
                     "<th>violations</th><th>error</th></tr>")
            for setting, drives in sorted(tables[alg][split].items()):
                for name, r in sorted(drives.items()):
                    h.append(f"<tr><td>{html.escape(name)}</td><td>{setting}</td>"
                             + "".join(f"<td>{fmt(r.get(f'bound.tracking.{c}.gap_closed'))}</td>" for c in cols)
                             + f"<td>{fmt(r.get('gap_closed'))}</td><td>{fmt(r.get('false_cue_share'))}</td>"
                             f"<td>{fmt(r.get('workspace_use'))}</td><td>{fmt(r.get('limit_hits'))}</td>"
                             f"<td>{fmt(r.get('limit_violations'))}</td><td>{fmt(r.get('error'))}</td></tr>")
            h.append("</table></details>")
        ts = [t for t in trials if t["algorithm"] == alg]
        if ts:
            best_t = max(ts, key=lambda t: t["value"])
            h.append("<h3>training drives: the objective (mean over the training drives; tracking gap "
                     "from the runs' reference_rmse against each drive's bound, computed once)</h3>"
                     "<table><tr><th>trial</th><th>objective</th><th>tracking gap closed</th>"
                     "<th>false-cue share</th><th>workspace use above the free share</th>"
                     "<th>final-limiter share</th><th>feasible</th></tr>")
            for label, t in (("current defaults (trial 0)", ts[0]), (f"best (trial {best_t['trial']})", best_t)):
                h.append(f"<tr><td>{label}</td><td><b>{fmt(t['value'])}</b></td>"
                         f"<td>{fmt(t.get('tracking_gap'))}</td><td>{fmt(t.get('false_cue_share'))}</td>"
                         f"<td>{fmt(t.get('workspace_excess'))}</td><td>{fmt(t.get('limiter_share'), 4)}</td>"
                         f"<td>{'yes' if t['feasible'] else 'no'}</td></tr>")
            h.append(f"</table><p>{len(ts)} trials, {sum(1 for t in ts if not t['feasible'])} infeasible.</p>")
        h.append("<h3>parameters</h3><table><tr><th>key</th><th>range</th><th>current</th><th>best</th></tr>")
        for k, (lo, hi, log) in spaces.get(alg, {}).items():
            h.append(f"<tr><td>{k}</td><td>[{lo:g}, {hi:g}]{' log' if log else ''}</td>"
                     f"<td>{fmt(defaults.get(k), 4)}</td><td>{fmt(best.get(alg, {}).get(k), 4)}</td></tr>")
        h.append("</table>")
    fig = history_figure(trials) if trials else None
    if fig:
        h.append(f"<h2>optimisation history</h2><img alt='objective per trial' src='data:image/png;base64,{fig}'>")
    h.append("<h2>the best configuration (best.toml)</h2><pre>" + html.escape(best_text) + "</pre>")
    h.append("</body></html>")
    with open(path, "w") as f:
        f.write("\n".join(h))


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m mpcue.tune", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--algorithm", default="washout,mpc", help="comma-separated: one study each")
    p.add_argument("--space", action="append", default=[], metavar="KEY=LOW:HIGH[:log]",
                   help="a parameter and its range (repeatable; replaces the default space of "
                        "its algorithm)")
    p.add_argument("--trials", default="40", metavar="N|ALG=N,...",
                   help="trials per algorithm, e.g. 40 or washout=30,mpc=20 (the first: the current values)")
    p.add_argument("--parallel-trials", type=int, default=2, help="trials evaluated at once")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--startup-trials", type=int, default=5,
                   help="random trials before TPE models the objective (the first is the current values)")
    p.add_argument("--config", metavar="FILE.toml", help="base configuration (default: mpcue's defaults)")
    p.add_argument("--train", default="corpus:train", help="training drives (mpcue.sweep --drives syntax)")
    p.add_argument("--validation", default="corpus:validation", help="validation drives")
    p.add_argument("--corpus-dir", default=None, help="where the corpus logs are (default data/corpus)")
    p.add_argument("--manifest", default=None, help="corpus manifest (default data/corpus/corpus.csv)")
    p.add_argument("--preprocess", default=None, help="passed to mpcue run")
    p.add_argument("--platform", default=None, help="passed to mpcue run")
    p.add_argument("--false-cue-weight", type=float, default=0.25)
    p.add_argument("--workspace-weight", type=float, default=2.0)
    p.add_argument("--workspace-free", type=float, default=0.98,
                   help="share of each axis's range usable without penalty")
    p.add_argument("--limiter-weight", type=float, default=20.0,
                   help="per unit share of ticks the final limiter altered (1 %% of ticks: 0.2)")
    p.add_argument("--no-train-eval", action="store_true",
                   help="skip the exact (--bound) evaluation of defaults and best on the training drives")
    p.add_argument("--mpcue", default=None, help="mpcue executable (env MPCUE_EXE, default the build tree's)")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT")
    p.add_argument("--out", default="out/tune")
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args(argv)
    algorithms = [x for x in a.algorithm.split(",") if x]
    for alg in algorithms:
        if alg not in DEFAULT_SPACE:
            raise SystemExit(f"mpcue.tune: error: --algorithm {alg}: washout or mpc")
    spaces = {alg: dict(DEFAULT_SPACE[alg]) for alg in algorithms}
    try:
        if "=" in a.trials:
            given = {k.strip(): int(v) for k, v in (x.split("=") for x in a.trials.split(","))}
            a.trials = {alg: given.get(alg, 40) for alg in algorithms}
        else:
            a.trials = {alg: int(a.trials) for alg in algorithms}
    except ValueError:
        raise SystemExit(f"mpcue.tune: error: --trials {a.trials!r}: N or ALG=N,...")
    for alg, keys in parse_space(a.space).items():
        if alg in spaces:
            spaces[alg] = keys
    a.mpcue_path = os.path.abspath(a.mpcue or sweep.default_mpcue())
    if not os.access(a.mpcue_path, os.X_OK):
        raise SystemExit(f"mpcue.tune: error: no mpcue executable at {a.mpcue_path} (--mpcue or MPCUE_EXE)")
    train = sweep.parse_drives(a.train.split(","), a.corpus_dir, a.manifest)
    validation = sweep.parse_drives(a.validation.split(","), a.corpus_dir, a.manifest)
    overlap = {d["name"] for d in train} & {d["name"] for d in validation}
    if overlap:
        raise SystemExit(f"mpcue.tune: error: drives both in training and validation: {sorted(overlap)}")
    for d in train + validation:
        if "input" in d and not os.path.isfile(d["input"]):
            raise SystemExit(f"mpcue.tune: error: no log {d['input']} (--corpus-dir?)")
    os.makedirs(a.out, exist_ok=True)
    client = sweep.make_client(a.scheduler, a.workers)
    t0 = time.monotonic()
    try:
        tuner = Tuner(a, client, a.mpcue_path)
        if not a.quiet:
            print(f"mpcue.tune: {len(train)} training, {len(validation)} validation drives; "
                  f"{len(client.scheduler_info()['workers'])} workers; bounds of the training drives",
                  file=sys.stderr, flush=True)
        bounds = tuner.bounds(train)
        best, eval_rows, current = {}, [], {}
        for alg in algorithms:
            params, current[alg] = tuner.study(alg, spaces[alg], train, bounds)
            if params is None:
                print(f"mpcue.tune: {alg}: no feasible trial; its keys keep their current values",
                      file=sys.stderr)
                params = current[alg]
            best[alg] = params
            splits = {"validation": validation}
            if not a.no_train_eval:
                splits["train"] = train
            eval_rows += tuner.evaluate(alg, {"defaults": {}, "best": params}, splits)
        all_best = {k: v for alg in algorithms for k, v in best[alg].items()}
        best_text = ("# mpcue configuration tuned by `python3 -m mpcue.tune` "
                     f"({time.strftime('%Y-%m-%d', time.gmtime())}): the tuned keys are\n# "
                     + ", ".join(sorted(all_best)) + "\n" + tuner.text(all_best))
        best_path = os.path.join(a.out, "best.toml")
        with open(best_path, "w") as f:
            f.write(best_text)
        defaults = {k: tuner.current(k) for k in all_best}
        write_report(os.path.join(a.out, "report.html"), a, eval_rows, tuner.trials, best, spaces,
                     defaults, best_text)
        summary = {}
        for alg, splits in summary_tables(eval_rows).items():
            summary[alg] = {split: split_means(t) for split, t in splits.items()}
        tuner.writer.close()
        summary["wall_s"] = time.monotonic() - t0
        with open(os.path.join(a.out, "summary.json"), "w") as f:
            json.dump(summary, f, indent=1)
        if not a.quiet:
            for alg in algorithms:
                v = summary.get(alg, {}).get("validation", {})
                if "best" in v and "defaults" in v:
                    print(f"mpcue.tune: {alg}: validation mean tracking gap closed "
                          f"{fmt(v['defaults']['gap_closed'])} (defaults) -> {fmt(v['best']['gap_closed'])} (best)",
                          file=sys.stderr)
            print(f"mpcue.tune: {best_path}, {tuner.writer.csv_path}, "
                  f"{os.path.join(a.out, 'report.html')} ({summary['wall_s']:.0f} s)", file=sys.stderr)
    finally:
        client.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
