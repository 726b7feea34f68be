"""How much of the reference's future a live guess can know without a lap memory (docs/mpc.md,
"What a live guess can know").

    python3 -m mpcue.predictability --corpus DIR [--manifest data/corpus/corpus.csv] \\
        [--out out/predictability] [--mpcue build/mpcue] [--jobs 2]

Two measurements on the corpus, both cross-validated (fitted on the manifest's training drives,
reported on its validation drives):

1. **The best linear guess of the future reference.** For each channel and lead time, the
   least-squares predictor of the pre-processed reference from what a live MPC knows now: the
   reference's own recent history, the speed, the yaw rate and the side-slip terms the
   pre-processing cues (LinearGuess's features, with its mirror symmetry). It is the conditional mean within that class, so its error
   is what any certainty-equivalent guess of this kind is left with. It is compared with `decay`
   (the MPC's memory-less default) and with guessing zero (the reference's own RMS).
2. **What the laps after the first can buy.** The whole-drive tracking gap closed when lap 1 is the
   `decay` run's and every later lap the `oracle` run's (the true future: no memory does better),
   from the per-lap RMSEs of metrics.json (bound.laps): the best any lap memory can reach over a
   drive whose first lap is unknown.

Each drive is run by the `mpcue` CLI twice (`[mpc] prediction = "decay"` and `"oracle"`, with
`--bound --no-plots`) into OUT/decay/NAME and OUT/oracle/NAME; runs already there are reused.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from scipy.signal import lfilter

from mpcue.sweep import RESERVED_TRACKS, SUMMARY_CHANNELS, data_dir, default_mpcue

CHANNELS = ("f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z")
# Lead times reported, s, and the history a guess may use, s (both in samples of `sample_time`).
LEADS_S = (0.1, 0.35, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0)
LAGS_S = (0.0, 0.1, 0.3, 0.6)
# The lead times LinearGuess keeps coefficients for, s (it interpolates between them).
NODE_STEP_S, NODES = 0.05, 60
# s: LinearGuess::kWashoutTime, the high-pass of the vehicle's signals.
WASHOUT_TIME = 10.0


def lagged(signal, index, lag):
    """signal[index - lag], holding the first sample before the start."""
    return signal[np.maximum(index - lag, 0)]


# The lateral channels: mirrored driving (left for right) flips their sign.
LATERAL = ("f_y", "omega_x", "omega_z")
# Besides the channel's reference: trajectory.csv's columns of what the chain knows now.
CONTEXT = ("vehicle_v_x", "vehicle_omega_z", "cued_direct_lateral_acceleration",
           "cued_side_slip_rate")


def washed_context(context, sample_time, washout_time=WASHOUT_TIME):
    """LinearGuess's washed-out context over a whole drive (samples x 8): v_x r, r, v_y'*, beta'*,
    v_x, v_x^2, |v_x r| and |r| through y_k = a (y_{k-1} + x_k - x_{k-1}), y_0 = 0,
    a = washout_time / (washout_time + sample_time)."""
    v, r, vy, beta = (context[:, j] for j in range(4))
    raw = np.stack([v * r, r, vy, beta, v, v * v, np.abs(v * r), np.abs(r)], axis=1)
    a = washout_time / (washout_time + sample_time)
    return lfilter([a, -a], [1.0, -a], raw - raw[:1], axis=0)


def features(reference, context, index, lags, sample_time):
    """What a live guess knows at each of `index`, in LinearGuess's order
    (include/mpcue/cueing/linear_guess.hpp): the reference at the given lags (samples), v_x times
    it, and washed_context (context: samples x CONTEXT)."""
    washed = washed_context(context, sample_time)
    cols = [lagged(reference, index, l) for l in lags]
    cols += [context[index, 0] * reference[index]]
    cols += [washed[index, j] for j in range(washed.shape[1])]
    return np.stack(cols, axis=1)


def allowed(channel, lags):
    """The features a channel's guess may use: mirrored driving mirrors the guess, so a lateral
    channel has no v_x, v_x^2, |v_x r| and |r| terms, the others none of v_x r, r, v_y'* and
    beta'*."""
    n = len(lags)
    lateral = channel in LATERAL
    return np.array([True] * (n + 1) + [lateral] * 4 + [not lateral] * 4)


def futures(reference, index, leads):
    """The reference `leads` samples after each of `index`."""
    return np.stack([reference[index + L] for L in leads], axis=1)


def usable(n, lags, leads):
    """The samples with the whole history and the whole future inside a drive of n samples."""
    return np.arange(max(lags), n - max(leads))


def fit(train, lags, leads, sample_time, use=None):
    """Least-squares coefficients (features x leads) over the training drives' samples, zero
    where `use` (a mask over the features) is False; each drive is a dict with 'reference' and
    'context' arrays (load_trajectory)."""
    X, Y = [], []
    for d in train:
        idx = usable(len(d["reference"]), lags, leads)
        X.append(features(d["reference"], d["context"], idx, lags, sample_time))
        Y.append(futures(d["reference"], idx, leads))
    X = np.vstack(X)
    use = np.ones(X.shape[1], bool) if use is None else use
    coefficients = np.zeros((X.shape[1], len(leads)))
    coefficients[use], *_ = np.linalg.lstsq(X[:, use], np.vstack(Y), rcond=None)
    return coefficients


def guess_errors(drives, coefficients, lags, leads, decay_time, sample_time):
    """RMS error per lead over the drives' samples of: guessing zero, `decay` and the fitted
    linear guess."""
    decay = np.exp(-np.asarray(leads) * sample_time / decay_time)
    sums = np.zeros((3, len(leads)))
    count = 0
    for d in drives:
        r = d["reference"]
        idx = usable(len(r), lags, leads)
        Y = futures(r, idx, leads)
        X = features(r, d["context"], idx, lags, sample_time)
        sums[0] += (Y**2).sum(axis=0)
        sums[1] += ((r[idx, None] * decay - Y) ** 2).sum(axis=0)
        sums[2] += ((X @ coefficients - Y) ** 2).sum(axis=0)
        count += len(idx)
    return np.sqrt(sums / count)


def mixed_gap(first_laps, later_laps, channel, target="tracking"):
    """Gap closed over the whole drive with lap 1 from `first_laps` and the laps after it from
    `later_laps` (two runs' bound.laps of one drive): the drive's RMSEs are the samples-weighted
    root mean squares of the laps'."""
    if len(first_laps) != len(later_laps):
        raise ValueError(f"the runs split the drive into {len(first_laps)} and "
                         f"{len(later_laps)} laps")
    total = run = nothing = bound = 0.0
    for i, lap in enumerate(first_laps):
        source = lap if i == 0 else later_laps[i]
        w = source["samples"]
        t = source[target][channel]
        total += w
        run += w * t["run_rmse"] ** 2
        nothing += w * t["nothing_rmse"] ** 2
        bound += w * t["bound_rmse"] ** 2
    run, nothing, bound = (np.sqrt(x / total) for x in (run, nothing, bound))
    return (nothing - run) / (nothing - bound)


def load_trajectory(path, channel):
    """One channel's reference and the CONTEXT columns from trajectory.csv."""
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    wanted = [f"reference_{channel}", *CONTEXT]
    for name in wanted:
        if name not in header:
            raise ValueError(f"{path}: no column {name}")
    cols = [header.index(n) for n in wanted]
    data = np.loadtxt(path, delimiter=",", skiprows=1, usecols=cols, ndmin=2)
    return {"reference": data[:, 0], "context": data[:, 1:]}


def read_manifest(path):
    """(name, split) of every drive; a reserved track is refused."""
    drives = []
    with open(path, encoding="utf-8", newline="") as f:
        for row in csv.DictReader(f):
            track = row["track"].split("/")[-1]
            if track in RESERVED_TRACKS:
                raise ValueError(f"{path}: {row['name']}: track {track} is reserved")
            drives.append((row["name"], row["split"]))
    return drives


def run_drive(mpcue, log, prediction, out):
    """One `mpcue run` of the MPC with the given prediction; kept if already there."""
    if os.path.isfile(os.path.join(out, "metrics.json")):
        return
    os.makedirs(out, exist_ok=True)
    config = os.path.join(out, "prediction.toml")
    with open(config, "w", encoding="utf-8") as f:
        f.write(f'[mpc]\nprediction = "{prediction}"\n')
    cmd = [mpcue, "run", "-q", "--input", log, "--algorithm", "mpc", "--bound", "--no-plots",
           "--config", config, "--out", out]
    r = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if r.returncode:
        raise RuntimeError(f"{' '.join(cmd)}: {(r.stderr or r.stdout).strip()}")


def report(out, drives, sample_time, decay_time):
    """The two Markdown tables."""
    lags = [round(s / sample_time) for s in LAGS_S]
    leads = [round(s / sample_time) for s in LEADS_S]
    train = [n for n, s in drives if s == "train"]
    validation = [n for n, s in drives if s == "validation"]
    lines = [f"Linear guess fitted on {len(train)} training drives, errors on {len(validation)} "
             "validation drives (RMS over their samples; zero = the reference's own RMS).", "",
             "| channel | guess | " + " | ".join(f"{s:g} s" for s in LEADS_S) + " |",
             "|---|---|" + "---|" * len(LEADS_S)]
    for c in CHANNELS:
        load = {n: load_trajectory(os.path.join(out, "decay", n, "trajectory.csv"), c)
                for n in train + validation}
        coefficients = fit([load[n] for n in train], lags, leads, sample_time, allowed(c, lags))
        errors = guess_errors([load[n] for n in validation], coefficients, lags, leads,
                              decay_time, sample_time)
        for label, e in zip(("zero", "decay", "best linear"), errors):
            lines.append(f"| {c} | {label} | " + " | ".join(f"{x:.3g}" for x in e) + " |")
    lines += ["", "Whole-drive tracking gap closed, lap 1 `decay`, later laps as named:", "",
              "| drive | " + " | ".join(f"{c}: decay / oracle" for c in SUMMARY_CHANNELS) + " |",
              "|---|" + "---|" * len(SUMMARY_CHANNELS)]
    for n in validation:
        laps = {p: json.load(open(os.path.join(out, p, n, "metrics.json"),
                                  encoding="utf-8"))["bound"]["laps"] for p in ("decay", "oracle")}
        cells = [f"{mixed_gap(laps['decay'], laps['decay'], c):.3f} / "
                 f"{mixed_gap(laps['decay'], laps['oracle'], c):.3f}" for c in SUMMARY_CHANNELS]
        lines.append(f"| {n} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def coefficients_include(out, drives, sample_time):
    """LinearGuess's built-in coefficients (src/cueing/linear_guess_coefficients.inc), fitted on
    the training drives' `decay` runs."""
    lags = [round(x / sample_time) for x in LAGS_S]
    leads = [round((k + 1) * NODE_STEP_S / sample_time) for k in range(NODES)]
    train = [n for n, s in drives if s == "train"]
    lines = ["// Generated by `python3 -m mpcue.predictability --write-coefficients` (docs/mpc.md,",
             "// \"The linear guess\"): fitted on the corpus's training drives "
             f"({', '.join(train)}),",
             f"// side-slip pre-processing, {sample_time:g} s. Do not edit.",
             "// kLinearGuessCoefficients[channel][feature][lead node], features as in linear_guess.hpp.",
             "// clang-format off"]
    lines.append(f"inline constexpr double kLinearGuessCoefficients[6][13][{NODES}] = {{")
    for c in CHANNELS:
        coefficients = fit([load_trajectory(os.path.join(out, "decay", n, "trajectory.csv"), c)
                            for n in train], lags, leads, sample_time, allowed(c, lags))
        lines.append(f"  {{  // {c}")
        for f in range(coefficients.shape[0]):
            lines.append("    {" + ", ".join(f"{x:.17g}" for x in coefficients[f]) + "},")
        lines.append("  },")
    lines += ["};", "// clang-format on", ""]
    return "\n".join(lines)


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m mpcue.predictability", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--corpus", required=True, help="directory with NAME.csv per manifest drive")
    p.add_argument("--manifest", default=os.path.join(data_dir(), "corpus", "corpus.csv"))
    p.add_argument("--out", default=os.path.join("out", "predictability"))
    p.add_argument("--mpcue", default=default_mpcue())
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--decay-time", type=float, default=0.5, help="the decay guess's, s")
    p.add_argument("--write-coefficients", metavar="FILE",
                   help="also write LinearGuess's coefficients, fitted on the training drives")
    a = p.parse_args(argv)
    if a.jobs < 1:
        p.error("--jobs takes a whole number >= 1")
    drives = read_manifest(a.manifest)
    for n, _ in drives:
        if not os.path.isfile(os.path.join(a.corpus, n + ".csv")):
            p.error(f"no log {n}.csv in {a.corpus} (scripts/record-corpus.sh records it)")
    tasks = [(n, pred) for n, _ in drives for pred in ("decay", "oracle")]
    with ThreadPoolExecutor(a.jobs) as pool:
        done = 0
        for _ in pool.map(lambda t: run_drive(a.mpcue, os.path.join(a.corpus, t[0] + ".csv"),
                                              t[1], os.path.join(a.out, t[1], t[0])), tasks):
            done += 1
            print(f"\r{done}/{len(tasks)} runs", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    sample_time = json.load(open(os.path.join(a.out, "decay", drives[0][0], "metrics.json"),
                                 encoding="utf-8"))["sample_time_s"]
    print(report(a.out, drives, sample_time, a.decay_time))
    if a.write_coefficients:
        with open(a.write_coefficients, "w", encoding="utf-8") as f:
            f.write(coefficients_include(a.out, drives, sample_time))
    return 0


if __name__ == "__main__":
    sys.exit(main())
