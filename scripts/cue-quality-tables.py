#!/usr/bin/python3
"""Tables of docs/cue-quality.md from the runs of scripts/cue-quality-report.sh.

Reads OUT/DRIVE/base/{washout,mpc}-{side-slip,vehicle}/metrics.json and
OUT/DRIVE/{decay,linear,hold,vehicle,oracle}/metrics.json (each an `mpcue run --bound`),
OUT/DRIVE/tilt/bound.json (`mpcue bound --tilt-trade-off`) and the manifest's split; writes the
report. Standard library only.
"""
import argparse
import csv
import json
import math
import os
import statistics

# (key, label, pre-processing, run folder relative to OUT/DRIVE)
RUNS = [
    ("washout", "washout", "side-slip", "base/washout-side-slip"),
    ("default", "MPC track", "side-slip", "base/mpc-side-slip"),
    ("decay", "MPC decay", "side-slip", "decay"),
    ("linear", "MPC linear", "side-slip", "linear"),
    ("hold", "MPC hold", "side-slip", "hold"),
    ("vehicle", "MPC vehicle-pred.", "side-slip", "vehicle"),
    ("oracle", "MPC oracle", "side-slip", "oracle"),
    ("washout_veh", "washout", "vehicle", "base/washout-vehicle"),
    ("default_veh", "MPC track", "vehicle", "base/mpc-vehicle"),
]
SIDE_SLIP = [r for r in RUNS if r[2] == "side-slip"]
VEHICLE = [r for r in RUNS if r[2] == "vehicle"]
CHANNELS = ["f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"]
SYMBOL = {"f_x": "f_x", "f_y": "f_y", "f_z": "f_z",
          "omega_x": "ω_x", "omega_y": "ω_y", "omega_z": "ω_z"}
MAIN = ["f_x", "f_y", "omega_z"]  # the channels issue 11's targets name
# The tilt trade-off's pairs: a force's tracking against the rate its tilt makes (docs/bound.md).
TILT_PAIRS = [("f_y", "omega_x", "f_y_omega_x"), ("f_x", "omega_y", "f_x_omega_y")]
TARGETS = ["tracking", "fidelity"]


def label(run):
    return f"{run[1]} ({run[2]})"


def load(out, drive):
    """{run key: metrics dict or None (run missing or failed)}."""
    result = {}
    for key, _, _, folder in RUNS:
        path = os.path.join(out, drive, folder, "metrics.json")
        ok = os.path.join(out, drive, folder.split("/")[0], "ok")
        result[key] = None
        if os.path.exists(path) and os.path.exists(ok):
            with open(path) as f:
                result[key] = json.load(f)
    return result


def load_tilt(out, drive):
    """The drive's tilt trade-off (bound.json "tilt_trade_off") or None (missing or failed)."""
    path = os.path.join(out, drive, "tilt", "bound.json")
    if not (os.path.exists(path) and os.path.exists(os.path.join(out, drive, "tilt", "ok"))):
        return None
    with open(path) as f:
        return json.load(f).get("tilt_trade_off")


def faithful_point(front):
    """Of the front's points that close part of the rate's fidelity gap (> 0), the one closing
    most of the force's tracking gap; None when none does (or the rate has no gap)."""
    points = [p for p in front if p.get("fidelity_gap_closed") is not None
              and p.get("tracking_gap_closed") is not None and p["fidelity_gap_closed"] > 0]
    return max(points, key=lambda p: p["tracking_gap_closed"]) if points else None


def tilt_section(drives, all_runs, tilts, split):
    """Per drive, the ideal motion's best tracking with fidelity > 0 against the default MPC's
    (tracking / fidelity gaps closed), and on the validation drives whether one exists with
    tracking >= 0.5 on both pairs."""
    head = ["drive", "split"]
    for force, rate, _ in TILT_PAIRS:
        head += [f"{SYMBOL[force]} / {SYMBOL[rate]}: ideal (λ)", "default MPC"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for d in drives:
        row = [d, split.get(d, "?")]
        for force, rate, key in TILT_PAIRS:
            t = tilts.get(d)
            if t is None or key not in t or all(
                    p.get("fidelity_gap_closed") is None for p in t[key]):
                row.append("–")
            else:
                p = faithful_point(t[key])
                row.append("none" if p is None else
                           f"{gap_text(p['tracking_gap_closed'])} / "
                           f"{gap_text(p['fidelity_gap_closed'])} (λ {p['weight']:g})")
            m = all_runs[d]["default"]
            row.append(f"{gap_text(gap(m, 'tracking', force))} / {gap_text(gap(m, 'fidelity', rate))}")
        lines.append("| " + " | ".join(row) + " |")
    validation = [d for d in drives if split.get(d) == "validation"]
    if validation:
        checks = []
        for d in validation:
            t = tilts.get(d) or {}
            points = [faithful_point(t[key]) if key in t else None for _, _, key in TILT_PAIRS]
            checks.append((d, all(p is not None and p["tracking_gap_closed"] >= 0.5 for p in points)))
        failed = sorted(d for d, ok in checks if not ok)
        lines += ["", "- an ideal motion closes > 0 of the ω_x and ω_y fidelity gaps while closing "
                  "≥ 0.5 of f_y's and f_x's tracking gaps (issue 11's fidelity target is "
                  f"reachable): {'**yes**' if not failed else '**no**'} on "
                  f"{len(checks) - len(failed)} of {len(checks)} validation drives"
                  + (f"; not on {', '.join(failed)}" if failed else "")]
    return lines


def num(v, digits=4):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    return f"{v:.{digits}g}" if abs(v) >= 1e-3 or v == 0 else f"{v:.2e}"


def gap_text(v):
    return "–" if v is None else f"{v:.2f}".replace("-", "−")


def bound_of(m, target, ch):
    return m["bound"][target][ch] if m is not None and "bound" in m else None


def gap(m, target, ch):
    b = bound_of(m, target, ch)
    return None if b is None else b["gap_closed"]


def cell(m, target, ch):
    b = bound_of(m, target, ch)
    if b is None:
        return "failed"
    return f"{num(b['run_rmse'])} ({gap_text(b['gap_closed'])})"


def drive_tables(drive, split, runs):
    ref = runs["default"] or runs["washout"]
    ref_veh = runs["default_veh"] or runs["washout_veh"]
    lines = []
    samples = ref["samples"] if ref else None
    lines.append(f"### {drive} ({split}{f', {samples} samples' if samples else ''})")
    lines.append("")
    head = ["target", "channel", "nothing", "bound"] + [r[1] for r in SIDE_SLIP] + \
           ["nothing (veh)", "bound (veh)"] + [f"{r[1]} (veh)" for r in VEHICLE]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "---|" * len(head))
    for target in TARGETS:
        for ch in CHANNELS:
            b = bound_of(ref, target, ch)
            bv = bound_of(ref_veh, target, ch)
            row = [target, SYMBOL[ch],
                   num(b["nothing_rmse"]) if b else "–", num(b["bound_rmse"]) if b else "–"]
            row += [cell(runs[r[0]], target, ch) for r in SIDE_SLIP]
            row += [num(bv["nothing_rmse"]) if bv else "–", num(bv["bound_rmse"]) if bv else "–"]
            row += [cell(runs[r[0]], target, ch) for r in VEHICLE]
            lines.append("| " + " | ".join(row) + " |")
    lines.append("")
    head = ["run"] + [f"false {SYMBOL[c]}" for c in CHANNELS] + \
           ["limit hits", "violations", "fallbacks", "relaxed solves", "iteration caps"]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "---|" * len(head))
    for r in RUNS:
        m = runs[r[0]]
        if m is None:
            lines.append(f"| {label(r)} | failed |" + " |" * (len(head) - 2))
            continue
        solver = m.get("solver") or {}
        row = [label(r)] + [f"{100 * m['channels'][c]['false_cue_share']:.1f} %" for c in CHANNELS]
        row += [str(m["limit_hits"]), str(m["limit_violations"]),
                str(solver.get("fallbacks", "–")), str(solver.get("relaxed_solves", "–")),
                str(solver.get("iteration_limit_hits", "–"))]
        lines.append("| " + " | ".join(row) + " |")
    lines.append("")
    return lines


def summary(drives, all_runs):
    """Median and worst (least) gap closed per run over DRIVES, f_x, f_y, ω_z, both targets."""
    head = ["run"] + [f"{t} {SYMBOL[c]}" for t in TARGETS for c in MAIN]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in RUNS:
        row = [label(r)]
        for t in TARGETS:
            for c in MAIN:
                values = [gap(all_runs[d][r[0]], t, c) for d in drives]
                values = [v for v in values if v is not None]
                row.append(f"{gap_text(statistics.median(values))} / {gap_text(min(values))}"
                           if values else "–")
        lines.append("| " + " | ".join(row) + " |")
    return lines


def lap_gap(m, ch):
    """Tracking gap closed from the second lap on (bound.from_second_lap), or None."""
    part = (m or {}).get("bound", {}).get("from_second_lap")
    return None if part is None else part["tracking"][ch]["gap_closed"]


def first_lap_gap(m, ch):
    """Tracking gap closed over the first lap (bound.laps[0]) of a drive that laps, or None."""
    laps = (m or {}).get("bound", {}).get("laps") or []
    return laps[0]["tracking"][ch]["gap_closed"] if len(laps) > 1 else None


def first_lap(drives, all_runs):
    """Per drive: the first lap's tracking gap closed by the memory-less guesses, the default
    (whose first lap is its live guess) and the true future, f_x, f_y, ω_z; then the verdicts."""
    keys = ("decay", "linear", "default", "oracle")
    head = ["drive"] + [f"{SYMBOL[c]}: decay / linear / track / oracle" for c in MAIN]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for d in drives:
        row = [d] + [" / ".join(gap_text(first_lap_gap(all_runs[d][k], c)) for k in keys)
                     for c in MAIN]
        lines.append("| " + " | ".join(row) + " |")
    lines.append("")
    lines += part_verdicts(drives, all_runs, first_lap_gap, 0.6, "on the first lap")
    return lines


def part_verdicts(drives, all_runs, part_gap, threshold, where):
    """One line per main channel: does the default close ≥ threshold of the gap over the part of
    each drive that part_gap(metrics, channel) measures (None: the drive has no such part)?"""
    lines = []
    for c in MAIN:
        checks = [(d, part_gap(all_runs[d]["default"], c) >= threshold) for d in drives
                  if part_gap(all_runs[d]["default"], c) is not None]
        failed = sorted(d for d, ok in checks if not ok)
        lines.append(f"- default MPC closes ≥ {threshold:g} of the tracking gap on {SYMBOL[c]} "
                     f"{where}: {'**met**' if checks and not failed else '**not met**'} "
                     f"({len(checks) - len(failed)} of {len(checks)}"
                     + (f"; not on {', '.join(failed)}" if failed else "") + ")")
    return lines


def from_second_lap(drives, all_runs):
    """Per run: median / worst tracking gap closed from lap 2, f_x, f_y, ω_z (side-slip runs)."""
    head = ["run"] + [f"{SYMBOL[c]} from lap 2" for c in MAIN]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in SIDE_SLIP:
        row = [label(r)]
        for c in MAIN:
            values = [v for v in (lap_gap(all_runs[d][r[0]], c) for d in drives) if v is not None]
            row.append(f"{gap_text(statistics.median(values))} / {gap_text(min(values))}"
                       if values else "–")
        lines.append("| " + " | ".join(row) + " |")
    lines.append("")
    head = ["drive"] + [f"{SYMBOL[c]}: decay / track / oracle" for c in MAIN]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for d in drives:
        row = [d] + [" / ".join(gap_text(lap_gap(all_runs[d][k], c))
                                for k in ("decay", "default", "oracle")) for c in MAIN]
        lines.append("| " + " | ".join(row) + " |")
    return lines


def rmse(m, target, ch):
    b = bound_of(m, target, ch)
    return None if b is None else b["run_rmse"]


def verdicts(drives, all_runs):
    """Issue 11's targets on DRIVES for today's default (MPC, track, side-slip)."""
    n = len(drives)
    out = []

    def tally(name, checks):
        passed = [d for d, ok in checks if ok]
        failed = [d for d, ok in checks if not ok]
        state = "**met**" if not failed else "**not met**"
        out.append(f"- {name}: {state} ({len(passed)} of {len(checks)}"
                   + (f"; not on {', '.join(sorted(set(failed)))}" if failed else "") + ")")

    for c in MAIN:
        tally(f"default MPC closes ≥ 0.5 of the tracking gap on {SYMBOL[c]}",
              [(d, (gap(all_runs[d]["default"], "tracking", c) or -math.inf) >= 0.5) for d in drives])
    for c in MAIN:
        checks = []
        for d in drives:
            a, w = rmse(all_runs[d]["default"], "tracking", c), rmse(all_runs[d]["washout"], "tracking", c)
            checks.append((d, a is not None and w is not None and a < w))
        tally(f"default MPC tracks {SYMBOL[c]} better than the washout (linear-model RMSE)", checks)
    checks = []
    for d in drives:
        for c in CHANNELS:
            b = bound_of(all_runs[d]["default"], "fidelity", c)
            if b is None or b["gap_closed"] is not None:
                checks.append((f"{d} {SYMBOL[c]}", b is not None and b["gap_closed"] > 0))
    tally("default MPC's fidelity gap closed > 0 (drive-channels with a gap)", checks)
    for c in ["f_x", "f_y"]:
        tally(f"MPC in vehicle pre-processing closes ≥ 0.3 of the fidelity gap on {SYMBOL[c]}",
              [(d, (gap(all_runs[d]["default_veh"], "fidelity", c) or -math.inf) >= 0.3)
               for d in drives])
    for name, key in [("limit violations", "limit_violations"),
                      ("final-limiter hits (no target, but none expected)", "limit_hits")]:
        tally(f"default MPC: 0 {name}",
              [(d, all_runs[d]["default"] is not None and all_runs[d]["default"][key] == 0)
               for d in drives])
    tally("default MPC: 0 solver fallbacks",
          [(d, all_runs[d]["default"] is not None and all_runs[d]["default"]["solver"]["fallbacks"] == 0)
           for d in drives])
    checks = []
    for d in drives:
        m, w = all_runs[d]["default"], all_runs[d]["washout"]
        for c in CHANNELS:
            if m is None or w is None:
                checks.append((f"{d} {SYMBOL[c]}", False))
                continue
            checks.append((f"{d} {SYMBOL[c]}", m["channels"][c]["false_cue_share"]
                           <= w["channels"][c]["false_cue_share"]))
    tally("default MPC's false-cue share ≤ the washout's (drive-channels)", checks)
    return out


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--out", required=True)
    p.add_argument("--manifest", required=True)
    p.add_argument("--doc", required=True)
    p.add_argument("--drives", default="")
    p.add_argument("--skipped", default="")
    p.add_argument("--command", default="scripts/cue-quality-report.sh")
    p.add_argument("--seconds", type=float, default=float("nan"))
    p.add_argument("--cpu", default="unknown")
    p.add_argument("--commit", default="unknown")
    p.add_argument("--jobs", default="?")
    a = p.parse_args()
    drives = a.drives.split()
    skipped = a.skipped.split()
    with open(a.manifest) as f:
        split = {row["name"]: row["split"] for row in csv.DictReader(f)}
    split["double-s"] = "built-in"
    all_runs = {d: load(a.out, d) for d in drives}
    tilts = {d: load_tilt(a.out, d) for d in drives}
    validation = [d for d in drives if split.get(d) == "validation"]
    train = [d for d in drives if split.get(d) == "train"]

    doc = ["# Cue quality against the achievable bound, on the corpus", "",
           "Generated by `scripts/cue-quality-report.sh` (do not edit by hand: rerun it). Every "
           "drive on `generic-mid` at 10 ms with **today's default configuration**, each run "
           "`mpcue run --bound` (the bound and `gap_closed`: docs/bound.md; the drives and their "
           "split: docs/corpus.md).", "",
           f"- command: `{a.command.strip()}` ({a.jobs} run{'s' if str(a.jobs) != '1' else ''} at a time)",
           f"- took {a.seconds:.0f} s wall time on {a.cpu} (`lscpu`; 2 cores shared with other work)",
           f"- mpcue at commit {a.commit}",
           f"- validation drives (defaults not chosen on them): {', '.join(validation) or 'none'}",
           f"- training drives: {', '.join(train) or 'none'}; double-s (built-in) counts as "
           "training material (the defaults were tuned on it) and is in neither summary",
           ]
    if skipped:
        doc.append(f"- **skipped, no log** (scripts/record-corpus.sh records them): {', '.join(skipped)}")
    doc += ["",
            "Runs: the washout and the MPC with each prediction (`[mpc] prediction`: `track`, the "
            "lap memory, is the default and is the linear guess on each drive's first lap; "
            "`decay`, `linear` (the linear guess everywhere), `hold`, `vehicle` (vehicle-pred.), "
            "and `oracle`, the true future, an offline upper bound), all "
            "with the default horizon (`[mpc] block_times`: 20 stages over 3 s, docs/mpc.md), in "
            "the paper's `side-slip` pre-processing (the default), and the washout and "
            "the default MPC in the `vehicle` pre-processing (docs/preprocessing.md), marked (veh). "
            "Cells are `run_rmse (gap_closed)`: the run's RMSE against the target measured in the "
            "bound's linear model, and (nothing − run)/(nothing − bound): 0 is doing nothing, 1 the "
            "bound, < 0 worse than doing nothing, – where there is no gap. **tracking** is against "
            "the perceived pre-processed reference (so its nothing and bound differ between the two "
            "pre-processings), **fidelity** against the perceived unscaled vehicle (the same target "
            "for every run). RMSE in m/s² (f) and rad/s (ω). False cues: share of samples where the "
            "perceived platform and the perceived reference are both above threshold with opposite "
            "signs; limit hits: ticks the final limiter altered; violations: output samples outside "
            "the limits; fallbacks, relaxed solves and iteration caps: the MPC's solver "
            "(docs/outputs.md, docs/mpc.md).", ""]

    doc += ["## Against issue 11's targets (validation drives, default MPC: track, side-slip)", ""]
    doc += ["The washout is today's default one: tuned on the training drives, its whole roll and "
            "pitch rate held to the MPC's 3 deg/s tilt-rate limit (docs/washout.md); "
            "\"better\" compares the two runs' tracking RMSE in the bound's linear model.", ""]
    doc += verdicts(validation, all_runs) if validation else ["- no validation drive was run"]
    if validation:
        def medians(key, target):
            parts = []
            for c in MAIN:
                v = [gap(all_runs[d][key], target, c) for d in validation]
                v = [x for x in v if x is not None]
                parts.append(f"{SYMBOL[c]} {gap_text(statistics.median(v)) if v else '–'}")
            return ", ".join(parts)
        doc += ["", "In short, median tracking gap closed on the validation drives: default MPC "
                f"{medians('default', 'tracking')} (target ≥ 0.5 on each), washout "
                f"{medians('washout', 'tracking')}, MPC with the true future (oracle) "
                f"{medians('oracle', 'tracking')}; fidelity, MPC in vehicle pre-processing "
                f"{medians('default_veh', 'fidelity')} (target ≥ 0.3 on f_x and f_y)."]
    doc += ["", "## Summary: gap closed, median / worst", ""]
    for name, group in [("validation", validation), ("training", train)]:
        doc += [f"Over the {len(group)} {name} drives:", ""]
        doc += summary(group, all_runs) if group else ["none run"]
        doc.append("")
    doc += ["## From the second lap on", "",
            "What the lap memory previews: the tracking gap closed over the ticks from each "
            "drive's second lap to its end (`bound.from_second_lap`, docs/bound.md, \"Per lap\"; "
            "the first lap of `track` is the linear guess). Issue 12's target for the default "
            "from lap 2 is ≥ 0.75 on each channel.", ""]
    for name, group in [("validation", validation), ("training", train)]:
        with_laps = [d for d in group if lap_gap(all_runs[d]["default"], "f_x") is not None]
        doc += [f"Over the {len(with_laps)} {name} drives that lap, median / worst:", ""]
        doc += from_second_lap(with_laps, all_runs) if with_laps else ["none"]
        doc.append("")
        if name != "validation" or not with_laps:
            continue
        doc += part_verdicts(with_laps, all_runs, lap_gap, 0.75, "from lap 2")
        doc.append("")
    laps = [d for d in validation if first_lap_gap(all_runs[d]["default"], "f_x") is not None]
    doc += ["## The first lap (no memory)", "",
            "The tracking gap closed over each validation drive's first lap (`bound.laps`, "
            "docs/bound.md), where no lap memory exists: the default's first lap is its live "
            "guess (`[mpc] live_guess`, the linear guess). Issue 12's target without a memory "
            "is ≥ 0.6 on each channel.", ""]
    doc += first_lap(laps, all_runs) if laps else ["no validation drive laps"]
    doc += ["", "## The tilt trade-off (an ideal motion's)", "",
            "Tilt coordination buys the forces' tracking with roll and pitch rates that the "
            "fidelity of ω_x and ω_y counts as false rotation. `mpcue bound --tilt-trade-off` "
            "traces, over the whole drive with the true future, the motions weighing a force's "
            "tracking against its tilt rate's fidelity (docs/bound.md, \"The tilt trade-off\"). "
            "Cells are tracking / fidelity gaps closed: for the ideal motion the point of its "
            "front closing most of the tracking gap among those with fidelity > 0 (none: no point "
            "has; – where the rate has no gap, as on the flat double-s), and the default MPC's own "
            "pair (whole drive).", ""]
    doc += tilt_section(drives, all_runs, tilts, split)
    doc += ["", "## Per drive", ""]
    for d in drives:
        doc += drive_tables(d, split.get(d, "?"), all_runs[d])
    with open(a.doc, "w") as f:
        f.write("\n".join(doc).rstrip("\n") + "\n")


if __name__ == "__main__":
    main()
