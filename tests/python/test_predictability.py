"""mpcue.predictability: its least-squares guess is the conditional mean where that is known (an
AR(1) reference), its washout is the recursion LinearGuess runs, its drive-level gap from laps is
the gap of the whole drive's error series, and the coefficients shipped in the C++ source were
fitted on the corpus's training drives only, with the mirror symmetry LinearGuess documents."""
import csv
import os
import re

import numpy as np

import sweep_support as support
from mpcue import predictability as P

INC = os.path.join(support.SOURCE, "src", "cueing", "linear_guess_coefficients.inc")
MANIFEST = os.path.join(support.SOURCE, "data", "corpus", "corpus.csv")


def test_the_fit_is_the_conditional_mean_of_an_ar1_reference():
    # r_{k+1} = a r_k + noise: E[r_{k+L} | past] = a^L r_k, whatever else is known.
    rng = np.random.default_rng(7)
    a, n = np.exp(-0.01 / 0.4), 200_000
    r = np.zeros(n)
    for k in range(1, n):
        r[k] = a * r[k - 1] + 0.1 * rng.standard_normal()
    drive = {"reference": r, "context": np.zeros((n, len(P.CONTEXT)))}
    lags, leads = [0, 10, 30, 60], [1, 20, 50, 100]
    c = P.fit([drive], lags, leads, 0.01, P.allowed("f_x", lags))
    np.testing.assert_allclose(c[0], a ** np.array(leads), rtol=0.02, atol=0.01)
    np.testing.assert_allclose(c[1:4], 0.0, atol=0.05)  # older samples add nothing (Markov)


def test_the_washout_is_linear_guess_recursion():
    T, Tw = 0.01, P.WASHOUT_TIME
    rng = np.random.default_rng(3)
    context = np.cumsum(rng.standard_normal((3000, 4)), axis=0)
    got = P.washed_context(context, T)
    v, r, vy, beta = context.T
    raw = np.stack([v * r, r, vy, beta, v, v * v, np.abs(v * r), np.abs(r)], axis=1)
    a = Tw / (Tw + T)
    want = np.zeros_like(raw)
    for k in range(1, len(raw)):
        want[k] = a * (want[k - 1] + raw[k] - raw[k - 1])
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9)
    # A step in the speed washes out with Tw: e^-1 of it after Tw seconds.
    step = np.zeros((int(2 * Tw / T), 4))
    step[1:, 0] = 20.0
    w = P.washed_context(step, T)[:, 4]
    assert abs(w[int(Tw / T)] / w[1] - np.exp(-1.0)) < 1e-3


def test_the_gap_over_laps_is_the_gap_of_the_whole_error_series():
    rng = np.random.default_rng(11)
    lengths = [700, 650, 300]
    series = {}  # per source run, per lap: errors of the run, of doing nothing, of the bound
    for run in ("first", "later"):
        series[run] = [{k: rng.standard_normal(n) * s for k, s in
                        (("run_rmse", 0.6), ("nothing_rmse", 1.0), ("bound_rmse", 0.3))}
                       for n in lengths]
    laps = {run: [{"samples": n, "tracking": {"f_y": {k: float(np.sqrt(np.mean(e[k] ** 2)))
                                                     for k in e}}}
                  for n, e in zip(lengths, series[run])] for run in series}
    got = P.mixed_gap(laps["first"], laps["later"], "f_y")
    whole = {k: np.sqrt(np.mean(np.concatenate(
        [series["first"][0][k]] + [series["later"][i][k] for i in (1, 2)]) ** 2))
        for k in ("run_rmse", "nothing_rmse", "bound_rmse")}
    want = (whole["nothing_rmse"] - whole["run_rmse"]) / (whole["nothing_rmse"] - whole["bound_rmse"])
    assert abs(got - want) < 1e-12


def test_the_shipped_coefficients_come_from_the_training_drives_with_the_mirror_symmetry():
    text = open(INC, encoding="utf-8").read()
    with open(MANIFEST, encoding="utf-8", newline="") as f:
        rows = list(csv.DictReader(f))
    train = sorted(r["name"] for r in rows if r["split"] == "train")
    named = re.search(r"training drives \(([^)]*)\)", text)
    assert named, "the generated file names its training drives"
    fitted = sorted(x.strip() for x in named.group(1).split(","))
    assert fitted == train
    for reserved in P.RESERVED_TRACKS:
        assert reserved not in text
    body = text[text.index("= {"):]
    numbers = np.array([float(x) for x in re.findall(r"-?\d[\d.e+-]*", body)])
    assert numbers.size == 6 * P.NODES * 13
    c = numbers.reshape(6, 13, P.NODES)
    lags = [round(x / 0.01) for x in P.LAGS_S]
    for j, channel in enumerate(P.CHANNELS):
        assert np.all(c[j][~P.allowed(channel, lags)] == 0.0), channel
        assert np.any(c[j][P.allowed(channel, lags)] != 0.0), channel
