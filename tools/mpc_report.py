#!/usr/bin/python3
"""The MPC against the fair washout, per reference prediction, as a Markdown table.

    /usr/bin/python3 tools/mpc_report.py build/mpcue data/torcs_forza_berniw_100hz.csv

For the double-s scenario and the given logs: tracking RMSE (platform perceived vs perceived
pre-processed reference) of f_y, omega_z and f_x with the side-slip pre-processing, as the
ratio to the washout's, the false-cue share of f_y, limit hits and solver fallbacks. Tick times
are wall clock of a single run (noisy on a shared machine; bench_cueing_tick gives the figures).
"""
import json, os, subprocess, sys, tempfile

cli, logs = sys.argv[1], sys.argv[2:]
tmp = tempfile.mkdtemp()
drives = [("double-s", ["--scenario", "double-s"])] + [(os.path.basename(l).split("_")[1] if "_" in os.path.basename(l) else l, ["--input", l]) for l in logs]

def run(args, algorithm, extra=""):
    cfg = os.path.join(tmp, "c.toml")
    open(cfg, "w").write(extra)
    out = os.path.join(tmp, "o")
    r = subprocess.run([cli, "run", "-q", *args, "--algorithm", algorithm, "--preprocess", "side-slip", "--config", cfg, "--out", out], capture_output=True, text=True)
    if r.returncode:
        raise SystemExit(r.stdout + r.stderr)
    return json.load(open(os.path.join(out, "metrics.json")))

print("| drive | algorithm | f_y rmse (× washout) | omega_z rmse (×) | f_x rmse (×) | f_y false cues | limit hits | fallbacks | tick median / p99 / max µs |")
print("|---|---|---|---|---|---|---|---|---|")
for name, args in drives:
    w = run(args, "washout")
    c = w["channels"]
    print(f"| {name} | washout | {c['f_y']['reference_rmse']:.3f} | {c['omega_z']['reference_rmse']:.4f} | {c['f_x']['reference_rmse']:.3f} | {c['f_y']['false_cue_share']:.3f} | {w['limit_hits']} | – | – |", flush=True)
    # The oracle also without move blocking: with the true future known, a plan of every period
    # uses it better (offline evaluation, where speed does not matter).
    for pred, block in [("hold", 0), ("decay", 0), ("vehicle", 0), ("oracle", 0), ("oracle", 1)]:
        extra = f'[mpc]\nprediction = "{pred}"\n' + (f"block_time = {0.01 * block}\n" if block else "")
        m = run(args, "mpc", extra)
        pred = pred + (f", block {block}" if block else "")
        mc, s = m["channels"], m["solver"]
        ratio = lambda ch: mc[ch]["reference_rmse"] / c[ch]["reference_rmse"]
        t = s["solve_time_us"]
        print(f"| {name} | mpc {pred} | {mc['f_y']['reference_rmse']:.3f} ({ratio('f_y'):.2f}) | {mc['omega_z']['reference_rmse']:.4f} ({ratio('omega_z'):.2f}) | {mc['f_x']['reference_rmse']:.3f} ({ratio('f_x'):.2f}) | {mc['f_y']['false_cue_share']:.3f} | {m['limit_hits']} | {s['fallbacks']} ({s['braking_fallbacks']} braking) | {t['median']:.0f} / {t['p99']:.0f} / {t['max']:.0f} |", flush=True)
