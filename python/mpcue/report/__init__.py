"""mpcue.report: the figures and HTML reports of `mpcue run` and `mpcue workspace`, drawn with
matplotlib from the files those commands write (docs/outputs.md). `mpcue run` calls it as
`python3 -m mpcue.report run OUT [--variants NAME ...]`; it can be re-run by hand on any output
directory. Imports matplotlib only when drawing (report_* functions and .figures)."""

import json
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path


FIGURE_CAPTIONS = {
    "lateral": "Lateral dynamics (Fig. 5)",
    "yaw": "Yaw dynamics (Fig. 6)",
    "displacement": "Platform displacement (Fig. 7)",
    "legs": "Actuators (hexapod legs)",
}


def _save_all(figures, directory, prefix=""):
    from . import figures as fg

    written = []
    for stem, fig in figures.items():
        written.append((stem, *fg.save(fig, Path(directory) / f"{prefix}{stem}")))
    return written


def report_run(directory):
    """A run's figures (lateral, yaw, displacement; legs for a hexapod; PNG and SVG) and its
    report.html, into its directory. Returns the written paths."""
    from . import figures as fg
    from .data import read_run
    from .html_page import run_page

    run = read_run(directory)
    figures = fg.run_figures([run])
    if run.hexapod:
        figures["legs"] = fg.legs_figure(run)
    written = _save_all(figures, run.dir)
    pngs = [(FIGURE_CAPTIONS[stem], png) for stem, png, _ in written]
    (run.dir / "report.html").write_text(run_page(run, pngs))
    return [p for _, png, svg in written for p in (png, svg)] + [str(run.dir / "report.html")]


def primary_algorithm(algorithms):
    """The algorithm whose comparison figures are OUT/*.png unprefixed: the MPC's (the paper's
    comparison) if it ran, else the first."""
    return "mpc" if "mpc" in algorithms else algorithms[0]


def _comparison_figures(out, variants, prefix):
    from . import figures as fg
    from .data import read_run

    group = [read_run(Path(out) / v) for v in variants]
    return [(stem, png, svg) for stem, png, svg in _save_all(fg.run_figures(group), out, prefix)]


def _jobs():
    # Processes drawing at once: figures are CPU-bound (Agg), one per core, at most 4.
    return max(1, min(4, len(os.sched_getaffinity(0))))


def report_comparison(out, variants):
    """Several runs of one drive in OUT/VARIANT/: each run's own report, and in OUT the
    comparison figures per algorithm (one line per pre-processing mode; the primary algorithm's
    unprefixed, the others' as ALGORITHM-lateral.png ...) and one report.html of all runs."""
    from .data import read_run
    from .html_page import comparison_page

    out = Path(out)
    runs = [read_run(out / v) for v in variants]
    algorithms = []
    for r in runs:
        if r.metrics["algorithm"] not in algorithms:
            algorithms.append(r.metrics["algorithm"])
    primary = primary_algorithm(algorithms)
    groups = [(a, [v for v, r in zip(variants, runs) if r.metrics["algorithm"] == a])
              for a in algorithms]
    written = []
    # Each run's report and each algorithm's comparison are independent: drawn side by side.
    with ProcessPoolExecutor(_jobs(), mp_context=multiprocessing.get_context("fork")) as pool:
        per_run = [pool.submit(report_run, out / v) for v in variants]
        per_group = [(a, pool.submit(_comparison_figures, out, vs, "" if a == primary else a + "-"))
                     for a, vs in groups]
        for f in per_run:
            written += f.result()
        pngs = []
        for a, f in per_group:
            for stem, png, svg in f.result():
                pngs.append((f"{FIGURE_CAPTIONS[stem]}, {a}", png))
                written += [png, svg]
    (out / "report.html").write_text(comparison_page(runs, pngs))
    return written + [str(out / "report.html")]


def read_workspace(directory):
    """(workspace.json as a dict, {plane stem: columns}) of a workspace report's directory."""
    from .data import WORKSPACE_PLANES, read_csv_columns

    d = Path(directory)
    with (d / "workspace.json").open() as f:
        workspace = json.load(f)
    planes = {stem: read_csv_columns(d / f"{stem}.csv") for stem, _, _ in WORKSPACE_PLANES
              if (d / f"{stem}.csv").is_file()}
    return workspace, planes


def report_workspace(directory):
    """The workspace report's figures (surge-pitch and sway-roll planes, PNG and SVG)."""
    from . import figures as fg

    workspace, planes = read_workspace(directory)
    figures = fg.workspace_figures(workspace["platform"], planes, workspace["cartesian_limits"])
    return [p for _, png, svg in _save_all(figures, directory) for p in (png, svg)]
