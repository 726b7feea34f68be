#!/usr/bin/python3
"""Tunes the MPC's defaults on the corpus's TRAINING drives and reports any setting on the
VALIDATION drives (issue 11, item 4; docs/mpc.md, "Tuned on the corpus").

    # search (appends every trial to out/tune-mpc/trials.jsonl; stop with Ctrl-C at any time)
    nice -n 19 /usr/bin/python3 tools/tune_mpc.py tune --time-limit 1800
    # best trial so far as an [mpc] TOML file
    /usr/bin/python3 tools/tune_mpc.py best --out out/tune-mpc/best.toml
    # whole validation drives, exact gap_closed (mpcue run --bound), one or more settings
    nice -n 19 /usr/bin/python3 tools/tune_mpc.py validate --config out/tune-mpc/best.toml
    # the guess weights of today's defaults: each training drive's first lap, one study per
    # subsystem (docs/mpc.md, "Weights for a guessed future")
    nice -n 19 /usr/bin/python3 tools/tune_mpc.py --corpus-dir /work/corpus tune --first-laps \
        --per-subsystem --subsystems longitudinal,lateral --trials 150 --out out/tune-mpc/guess.toml

Objective (maximised) on the training drives (`split = train` in data/corpus/corpus.csv), each
cut to the window [--window-start, --window-start + --window-length) s (default 30-75 s: every
drive is at least 74 s long) with its time re-based to 0: the tracking gap closed on f_x, f_y
and omega_z (docs/bound.md), score = 1/2 mean + 1/2 worst over the drive x channel pairs. A
trial with a solver fallback, an iteration-cap hit or a limit violation on any drive is
penalised by 1 + 0.1 per event (it ranks below every clean one). The search uses
`mpcue run` without --bound: the bound does not depend on the MPC settings, so each window's
bound (`mpcue bound`) is computed once and cached, and a trial's gap uses the run's tracking
RMSE of the evaluation chain (`channels.C.reference_rmse`), which agrees with the bound's
linear-model `run_rmse` to about 0.01 in gap closed. `validate` uses `mpcue run --bound` (the
exact figures) on whole drives.

What is tuned: the guess weights ([mpc.guess.*]), because a window holds no remembered lap (the
lap memory previews from a drive's second lap on), so every plan in it rests on a guess and the
weights for a known future ([mpc.longitudinal] ...) are never used. --first-laps replaces the
window by each drive's first lap (its end from the laps of `mpcue run --bound`, cached).
--per-subsystem searches the longitudinal weights on f_x, the lateral on f_y and the yaw on
omega_z, each by its own TPE study on the same runs (the subsystems' QPs are independent: one
subsystem's weights do not move another's channel), each study's score 1/2 mean + 1/2 worst of
its channel; decay_time, terminal_scale and the solver settings stay at their defaults.

The search: Optuna's TPE (Debian's python3-optuna) when installed, otherwise a (1+1) random
search in log space around the best so far. The first trial is today's defaults. Runs go over
at most --jobs processes (2). A development tool, not part of the tests.
"""
import argparse, concurrent.futures as cf, csv, json, math, os, random, subprocess, sys, time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CHANNELS = ("f_x", "f_y", "omega_z")
COMMON = ["--preprocess", "side-slip", "--platform", "generic-mid"]

# Search space: key -> (default, low, high), all log-uniform. One weight per subsystem is the
# fixed scale (a QP's solution does not change when every weight is scaled): perceived_force of
# longitudinal and lateral (1) and the yaw perceived_rate (20). Vertical is not in the
# objective and keeps its defaults; max_tilt_rate and limit_margin are limits, not tuning.
# The defaults are read from `mpcue config` (Evaluator), so a search starts from today's.
SPACE = {}
for sub in ("longitudinal", "lateral"):
    SPACE.update({
        f"mpc.guess.{sub}.perceived_rate": (None, 0.1, 300.0),
        f"mpc.guess.{sub}.position": (None, 0.03, 100.0),
        f"mpc.guess.{sub}.velocity": (None, 0.01, 100.0),
        f"mpc.guess.{sub}.angle": (None, 0.01, 100.0),
        f"mpc.guess.{sub}.rate": (None, 0.01, 100.0),
        f"mpc.guess.{sub}.linear_input": (None, 1e-5, 1e-1),
        f"mpc.guess.{sub}.angular_input": (None, 1e-4, 1.0),
    })
SPACE.update({
    "mpc.guess.yaw.angle": (None, 0.01, 100.0),
    "mpc.guess.yaw.rate": (None, 0.001, 10.0),
    "mpc.guess.yaw.angular_input": (None, 1e-5, 1e-1),
    "mpc.decay_time": (None, 0.1, 3.0),
    "mpc.terminal_scale": (None, 0.01, 10.0),
})
# --per-subsystem: the channel each subsystem's weights are scored on.
SUBSYSTEM_CHANNEL = {"longitudinal": "f_x", "lateral": "f_y", "yaw": "omega_z"}
# Integer choices: Gondzio correctors per interior-point iteration. With 0 (plain Mehrotra) a
# few QPs per drive hit the iteration cap (30, and still 100) on the corpus; 2 solved them.
CHOICES = {"mpc.correctors": (0, (0, 1, 2))}
# --solver-fixed: the solver settings the search found to remove every fallback (with the
# default weights: no fallback and no iteration-cap hit on any training window), kept fixed
# while the weights are searched.
SOLVER_FIXED = {"mpc.correctors": 2, "mpc.max_iterations": 50}


def shipped_defaults(mpcue):
    """Today's values of the SPACE and CHOICES keys, from `mpcue config`."""
    text = subprocess.run([mpcue, "config"], capture_output=True, text=True, check=True).stdout
    values = parse_toml(text.splitlines())
    return {**{k: values[k] for k in SPACE}, **{k: int(values[k]) for k in CHOICES}}


def drives(split):
    with open(os.path.join(REPO, "data/corpus/corpus.csv")) as f:
        rows = [r for r in csv.DictReader(f) if r["split"] == split]
    reserved = ("dirt-3", "alpine-1", "e-track-3")
    assert not any(r["track"].split("/")[1] in reserved for r in rows), "reserved track"
    return [r["name"] for r in rows]


def write_toml(params, path):
    sections = {}
    for key, value in params.items():
        section, name = key.rsplit(".", 1)
        sections.setdefault(section, {})[name] = value
    with open(path, "w") as f:
        for section, values in sections.items():
            f.write(f"[{section}]\n" + "".join(f"{k} = {v!r}\n" for k, v in values.items()) + "\n")


def read_toml(path):
    """The flat `section.key = number` pairs of a simple TOML file (what write_toml writes)."""
    with open(path) as f:
        return parse_toml(f)


def parse_toml(lines):
    """The flat `section.key = value` pairs of simple TOML lines (numbers as floats)."""
    params, section = {}, ""
    for line in lines:
        line = line.split("#")[0].strip()
        if line.startswith("["):
            section = line.strip("[]")
        elif "=" in line:
            k, v = (s.strip() for s in line.split("=", 1))
            try:
                params[f"{section}.{k}"] = float(v)
            except ValueError:
                params[f"{section}.{k}"] = v.strip('"')
    return params


def cut_window(corpus, name, start, length, work, tag=None):
    """The drive's rows with start <= t < start + length, time re-based to 0 (cached)."""
    out = os.path.join(work, "windows", f"{name}_{tag or f'{start:g}_{length:g}'}.csv")
    if os.path.exists(out):
        return out
    os.makedirs(os.path.dirname(out), exist_ok=True)
    with open(os.path.join(corpus, f"{name}.csv")) as f, open(out + ".part", "w") as g:
        g.write(f.readline())
        for line in f:
            t, rest = line.split(",", 1)
            if start <= float(t) < start + length:
                g.write(f"{float(t) - start:.3f},{rest}")
    os.rename(out + ".part", out)
    return out


def first_lap_end(mpcue, corpus, name, work):
    """s: where the drive's first lap ends (the laps of `mpcue run --bound`, whose lap memory
    finds them; cached)."""
    out = os.path.join(work, "laps", name)
    path = os.path.join(out, "metrics.json")
    if not os.path.exists(path):
        run([mpcue, "run", "--no-plots", "--input", os.path.join(corpus, f"{name}.csv"),
             "--algorithm", "mpc", *COMMON, "--bound", "--quiet", "--out", out])
    laps = json.load(open(path))["bound"].get("laps") or []
    if not laps:
        raise RuntimeError(f"{name}: no lap found (the drive needs positions)")
    return laps[0]["end_s"]


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(" ".join(cmd) + "\n" + r.stdout + r.stderr)


def cached_bound(mpcue, log, work):
    """bound.json of a window, computed once: it does not depend on the [mpc] weights."""
    out = os.path.join(work, "bounds", os.path.basename(log)[:-4])
    path = os.path.join(out, "bound.json")
    if not os.path.exists(path):
        run([mpcue, "bound", "--input", log, "--preprocess", "side-slip", "--platform",
             "generic-mid", "--quiet", "--out", out])
    return json.load(open(path))


def run_one(mpcue, log, config, out, exact, algorithm="mpc"):
    cmd = [mpcue, "run", "--no-plots", "--input", log, "--algorithm", algorithm, *COMMON,
           "--quiet", "--out", out]
    if config:
        cmd += ["--config", config]
    if exact:
        cmd.append("--bound")
    run(cmd)
    return json.load(open(os.path.join(out, "metrics.json")))


def events(m):
    s = m.get("solver", {"fallbacks": 0, "braking_fallbacks": 0, "iteration_limit_hits": 0})
    return {"fallbacks": s["fallbacks"], "braking_fallbacks": s["braking_fallbacks"],
            "iteration_limit_hits": s["iteration_limit_hits"],
            "limit_violations": m["limit_violations"],
            "non_finite_commands": m["non_finite_commands"]}


def gap(nothing, bound, rmse):
    return (nothing - rmse) / (nothing - bound) if nothing - bound > 1e-9 * nothing else None


class Evaluator:
    def __init__(self, args):
        self.args, self.mpcue = args, os.path.abspath(args.mpcue)
        self.work = os.path.abspath(args.work)
        corpus = os.path.abspath(args.corpus_dir)
        if args.first_laps:
            with cf.ThreadPoolExecutor(args.jobs) as pool:
                ends = dict(zip(drives("train"), pool.map(
                    lambda n: first_lap_end(self.mpcue, corpus, n, self.work), drives("train"))))
            # Up to and including the lap's last sample.
            self.logs = {n: cut_window(corpus, n, 0.0, end + 1e-6, self.work, "first_lap")
                         for n, end in ends.items()}
        else:
            self.logs = {n: cut_window(corpus, n, args.window_start, args.window_length, self.work)
                         for n in drives("train")}
        with cf.ThreadPoolExecutor(args.jobs) as pool:
            self.bounds = dict(zip(self.logs, pool.map(
                lambda n: cached_bound(self.mpcue, self.logs[n], self.work), self.logs)))
        self.trial = 0

    def __call__(self, params):
        self.trial += 1
        tag = f"{os.getpid()}_{self.trial}"
        config = os.path.join(self.work, "trials", tag + ".toml")
        os.makedirs(os.path.dirname(config), exist_ok=True)
        write_toml(params, config)

        def one(name):
            m = run_one(self.mpcue, self.logs[name], config,
                        os.path.join(self.work, "trials", f"{tag}_{name}"), exact=False)
            b = self.bounds[name]["tracking"]
            g = {c: gap(b[c]["nothing_rmse"], b[c]["bound_rmse"], m["channels"][c]["reference_rmse"])
                 for c in CHANNELS}
            return name, g, events(m), m["channels"]["f_y"]["false_cue_share"]

        t0 = time.time()
        with cf.ThreadPoolExecutor(self.args.jobs) as pool:
            results = list(pool.map(one, self.logs))
        gaps = [v for _, g, _, _ in results for v in g.values() if v is not None]
        bad = sum(sum(e.values()) for _, _, e, _ in results)
        score = 0.5 * sum(gaps) / len(gaps) + 0.5 * min(gaps) - (1 + 0.1 * bad if bad else 0)
        per_channel = {c: sum(g[c] for _, g, _, _ in results) / len(results) for c in CHANNELS}
        record = {"time": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
                  "seconds": round(time.time() - t0, 1), "score": score,
                  "mean": sum(gaps) / len(gaps), "worst": min(gaps), "events": bad,
                  "mean_per_channel": per_channel, "params": params,
                  "per_drive": {n: {"gap": g, "events": e, "f_y_false_cue_share": fc}
                                for n, g, e, fc in results}}
        with open(self.args.results, "a") as f:
            f.write(json.dumps(record) + "\n")
        for name, _, _, _ in results:
            subprocess.run(["rm", "-rf", os.path.join(self.work, "trials", f"{tag}_{name}")])
        return record


def tune_per_subsystem(args, ev, start):
    """One TPE study per subsystem, told its own channel's score, on one run per trial."""
    import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    chosen = {sub: SUBSYSTEM_CHANNEL[sub] for sub in args.subsystems.split(",")}
    spaces = {sub: {k: v for k, v in SPACE.items() if k.startswith(f"mpc.guess.{sub}.")}
              for sub in chosen}
    studies = {sub: optuna.create_study(direction="maximize",
                                        sampler=optuna.samplers.TPESampler(seed=args.seed + i))
               for i, sub in enumerate(chosen)}
    for sub, study in studies.items():
        study.enqueue_trial({k: start[k] for k in spaces[sub]})
    best = {sub: None for sub in chosen}
    deadline = time.time() + args.time_limit
    try:
        while time.time() < deadline and ev.trial < args.trials:
            asked = {sub: study.ask() for sub, study in studies.items()}
            params = dict(start)
            for sub, trial in asked.items():
                params.update({k: trial.suggest_float(k, lo, hi, log=True)
                               for k, (_, lo, hi) in spaces[sub].items()})
            r = ev(params)
            line = []
            for sub, channel in chosen.items():
                gaps = [d["gap"][channel] for d in r["per_drive"].values()
                        if d["gap"][channel] is not None]
                score = 0.5 * sum(gaps) / len(gaps) + 0.5 * min(gaps) - (
                    1 + 0.1 * r["events"] if r["events"] else 0)
                studies[sub].tell(asked[sub], score)
                if best[sub] is None or score > best[sub][0]:
                    best[sub] = (score, {k: params[k] for k in spaces[sub]})
                line.append(f"{channel} {score:+.4f} (best {best[sub][0]:+.4f})")
            print(f"trial {ev.trial:4d} {r['seconds']:5.1f}s " + " ".join(line)
                  + f" events {r['events']}", flush=True)
    except KeyboardInterrupt:
        pass
    merged = dict(start)
    for sub in chosen:
        merged.update(best[sub][1])
    print("best:", json.dumps(merged), flush=True)
    if args.out:
        write_toml(merged, args.out)
        print("written", args.out)


def tune(args):
    ev = Evaluator(args)
    where = ("first laps" if args.first_laps else
             f"{args.window_start:g}-{args.window_start + args.window_length:g} s")
    print(f"training windows: {len(ev.logs)} drives, {where}; results -> {args.results}",
          flush=True)
    start = shipped_defaults(ev.mpcue)
    if args.per_subsystem:
        tune_per_subsystem(args, ev, start)
        return
    best = [None]
    deadline = time.time() + args.time_limit

    def report(r):
        if best[0] is None or r["score"] > best[0]["score"]:
            best[0] = r
        pc = r["mean_per_channel"]
        print(f"trial {ev.trial:4d} {r['seconds']:5.1f}s score {r['score']:+.4f} mean {r['mean']:.3f} "
              f"worst {r['worst']:.3f} (f_x {pc['f_x']:.3f} f_y {pc['f_y']:.3f} "
              f"omega_z {pc['omega_z']:.3f}) events {r['events']}  best {best[0]['score']:+.4f}",
              flush=True)

    fixed = SOLVER_FIXED if args.solver_fixed else {}
    try:
        import optuna
    except ImportError:
        optuna = None
    if args.sampler == "local" or fixed:
        optuna = None
    if optuna is not None:
        optuna.logging.set_verbosity(optuna.logging.WARNING)
        study = optuna.create_study(direction="maximize",
                                    sampler=optuna.samplers.TPESampler(seed=args.seed, multivariate=True))
        dist = {k: optuna.distributions.FloatDistribution(lo, hi, log=True)
                for k, (_, lo, hi) in SPACE.items()}
        dist.update({k: optuna.distributions.CategoricalDistribution(c)
                     for k, (_, c) in CHOICES.items()})
        resumed = 0
        for path in args.resume:
            # Earlier trials (a key they lack had its default then) seed the sampler.
            for line in open(path):
                r = json.loads(line)
                p = {**start, **r["params"]}
                p = {k: min(max(p[k], SPACE[k][1]), SPACE[k][2]) if k in SPACE else p[k]
                     for k in dist}
                study.add_trial(optuna.trial.create_trial(params=p, distributions=dist,
                                                          value=r["score"]))
                resumed += 1
        if not resumed:
            study.enqueue_trial(start)
        study.enqueue_trial({**start, "mpc.correctors": 2})

        def objective(trial):
            params = {k: trial.suggest_float(k, lo, hi, log=True) for k, (_, lo, hi) in SPACE.items()}
            params.update({k: trial.suggest_categorical(k, c) for k, (_, c) in CHOICES.items()})
            r = ev(params)
            report(r)
            return r["score"]

        try:
            study.optimize(objective, timeout=args.time_limit, n_trials=args.trials)
        except KeyboardInterrupt:
            pass
    else:
        rng = random.Random(args.seed)
        # (1+1) search: perturb the best so far by a log-normal factor per key (sigma --step).
        params, step = {**start, **fixed}, args.step
        try:
            while time.time() < deadline and ev.trial < args.trials:
                r = ev(params)
                report(r)
                base = best[0]["params"]
                params = {k: min(max(base[k] * math.exp(rng.gauss(0, step)), lo), hi)
                          for k, (_, lo, hi) in SPACE.items()}
                params.update({k: rng.choice(c) if rng.random() < 0.2 else base[k]
                               for k, (_, c) in CHOICES.items()})
                params.update(fixed)
        except KeyboardInterrupt:
            pass
    print("best:", json.dumps(best[0]["params"]), flush=True)


def best(args):
    records = [json.loads(l) for l in open(args.results)]
    r = max(records, key=lambda r: r["score"])
    print(f"{len(records)} trials; best score {r['score']:+.4f} mean {r['mean']:.3f} "
          f"worst {r['worst']:.3f} events {r['events']} ({r['time']})")
    for n, d in r["per_drive"].items():
        print(f"  {n:24s} " + " ".join(f"{c} {d['gap'][c]:.3f}" for c in CHANNELS))
    if args.out:
        write_toml(r["params"], args.out)
        print("written", args.out)


def validate(args):
    mpcue = os.path.abspath(args.mpcue)
    configs = [] if args.skip_defaults else [(args.algorithm + " defaults", None)]
    configs += [(os.path.basename(c)[:-5], os.path.abspath(c)) for c in args.config]
    names = drives(args.split)
    jobs = [(label, cfg, n) for label, cfg in configs for n in names]

    def one(job):
        label, cfg, n = job
        out = os.path.join(os.path.abspath(args.work), "validate", label.replace(" ", "_"), n)
        m = run_one(mpcue, os.path.join(os.path.abspath(args.corpus_dir), f"{n}.csv"), cfg, out,
                    exact=True,
                    algorithm=args.algorithm)
        return job, m

    with cf.ThreadPoolExecutor(args.jobs) as pool:
        results = list(pool.map(one, jobs))
    summary = {}
    print("| drive | setting | " + " | ".join(f"{c} tracking" for c in CHANNELS) + " | "
          + " | ".join(f"{c} fidelity" for c in CHANNELS)
          + " | f_y false cues | fallbacks | iteration-cap hits | limit violations |")
    print("|---" * 11 + "|")
    for (label, _, n), m in results:
        b = m["bound"]
        e = events(m)
        row = {"tracking": {c: b["tracking"][c]["gap_closed"] for c in CHANNELS},
               "fidelity": {c: b["fidelity"][c]["gap_closed"] for c in CHANNELS},
               "f_y_false_cue_share": m["channels"]["f_y"]["false_cue_share"], **e}
        summary.setdefault(label, {})[n] = row
        fmt = lambda v: "–" if v is None else f"{v:.2f}"
        print(f"| {n} | {label} | " + " | ".join(fmt(row["tracking"][c]) for c in CHANNELS) + " | "
              + " | ".join(fmt(row["fidelity"][c]) for c in CHANNELS)
              + f" | {row['f_y_false_cue_share']:.3f} | {e['fallbacks']} | "
              f"{e['iteration_limit_hits']} | {e['limit_violations']} |", flush=True)
    out = os.path.join(os.path.abspath(args.work),
                       f"validate-{args.split}-{'-'.join(label for label, _ in configs)}.json".replace(" ", "_"))
    with open(out, "w") as f:
        json.dump(summary, f, indent=1)
    print("written", out)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--mpcue", default=os.path.join(REPO, "build/mpcue"))
    p.add_argument("--work", default=os.path.join(REPO, "out/tune-mpc"))
    p.add_argument("--jobs", type=int, default=2, help="parallel mpcue processes (at most 2 here)")
    p.add_argument("--corpus-dir", default=os.path.join(REPO, "data/corpus"),
                   help="the corpus's logs (scripts/record-corpus.sh --out DIR)")
    sub = p.add_subparsers(dest="command", required=True)
    t = sub.add_parser("tune")
    t.add_argument("--time-limit", type=float, default=1800.0, help="s")
    t.add_argument("--trials", type=int, default=100000)
    t.add_argument("--window-start", type=float, default=30.0)
    t.add_argument("--window-length", type=float, default=45.0)
    t.add_argument("--seed", type=int, default=1)
    t.add_argument("--sampler", default="tpe", choices=("tpe", "local"),
                   help="Optuna TPE, or a (1+1) search around the best so far")
    t.add_argument("--step", type=float, default=0.3, help="local: sigma of the log factor")
    t.add_argument("--solver-fixed", action="store_true",
                   help="fix correctors = 2, max_iterations = 50 (implies --sampler local)")
    t.add_argument("--resume", nargs="*", default=[],
                   help="Optuna: seed the study with these earlier results files")
    t.add_argument("--first-laps", action="store_true",
                   help="each training drive's first lap instead of the window")
    t.add_argument("--per-subsystem", action="store_true",
                   help="one TPE study per subsystem, each on its own channel")
    t.add_argument("--subsystems", default="longitudinal,lateral,yaw",
                   help="--per-subsystem: which ones, comma-separated")
    t.add_argument("--out", default=None, help="--per-subsystem: the best weights as TOML")
    t.add_argument("--results", default=None)
    b = sub.add_parser("best")
    b.add_argument("--results", default=None)
    b.add_argument("--out", default=None)
    v = sub.add_parser("validate")
    v.add_argument("--config", nargs="*", default=[], help="settings to compare with the defaults")
    v.add_argument("--split", default="validation", choices=("train", "validation"))
    v.add_argument("--algorithm", default="mpc", choices=("mpc", "washout"))
    v.add_argument("--skip-defaults", action="store_true", help="only the --config settings")
    args = p.parse_args()
    os.makedirs(args.work, exist_ok=True)
    if getattr(args, "results", None) is None:
        args.results = os.path.join(args.work, "trials.jsonl")
    {"tune": tune, "best": best, "validate": validate}[args.command](args)


if __name__ == "__main__":
    main()
