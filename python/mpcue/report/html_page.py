"""One self-contained HTML page per run or comparison: the figures embedded (base64 PNG, data:
URIs), the metrics of metrics.json as tables, and the configuration the run used. Nothing is
fetched: no external src or href, so the file can be mailed or archived alone."""

import base64
import html
import math
from pathlib import Path

from mpcue._nested import flatten

STYLE = """
body { font-family: sans-serif; margin: 2em; color: #222; max-width: 1400px; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.5em 0 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: right; }
th:first-child, td:first-child { text-align: left; }
th { background: #f2f2f2; }
img { max-width: 100%; display: block; margin: 0.5em 0 1.5em 0; }
pre { background: #f7f7f7; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
"""


def number(v):
    """A metric as the tables show it: 6 significant digits; null (not measured) as "-"."""
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "nan" if math.isnan(v) else f"{v:.6g}"
    if isinstance(v, list):
        return ", ".join(number(x) for x in v)
    return str(v)


def table(header, rows):
    e = html.escape
    head = "".join(f"<th>{e(str(h))}</th>" for h in header)
    body = "".join(
        "<tr>" + "".join(f"<td>{e(number(c) if i else str(c))}</td>" for i, c in enumerate(r))
        + "</tr>" for r in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>\n"


def image(png_path, alt):
    data = base64.b64encode(Path(png_path).read_bytes()).decode("ascii")
    return f'<img alt="{html.escape(alt)}" src="data:image/png;base64,{data}">\n'


SUMMARY_KEYS = ("drive", "algorithm", "preprocess", "platform", "sample_time_s", "samples",
                "limit_hits", "limit_hit_episodes", "limit_violations", "non_finite_commands")


def metrics_tables(m):
    """The tables of one run's metrics.json: summary, per channel, per axis, then every other
    section (oversteer, input, solver, actuators, bound) as key and value."""
    parts = ["<h3>Summary</h3>", table(("metric", "value"),
                                       [(k, m[k]) for k in SUMMARY_KEYS if k in m])]
    channels = m.get("channels", {})
    if channels:
        keys = list(next(iter(channels.values())).keys())
        parts += ["<h3>Per channel</h3>",
                  table(["channel"] + keys, [[c] + [v.get(k) for k in keys]
                                             for c, v in channels.items()])]
    axes = m.get("workspace_use", {})
    if axes:
        hits = m.get("limit_hits_per_axis", {})
        parts += ["<h3>Per axis</h3>",
                  table(("axis", "workspace_use", "limit_hits"),
                        [(a, axes[a], hits.get(a)) for a in axes])]
    shown = set(SUMMARY_KEYS) | {"channels", "workspace_use", "limit_hits_per_axis"}
    for section, value in m.items():
        if section in shown:
            continue
        rows = list(flatten(value).items()) if isinstance(value, dict) else [(section, value)]
        parts += [f"<h3>{html.escape(section)}</h3>", table(("metric", "value"), rows)]
    return "".join(parts)


def configuration(run):
    parts = []
    for title, text in (("Configuration (config.toml)", run.config_toml),
                        ("Platform (platform.toml)", run.platform_toml)):
        if text:
            parts.append(f"<h3>{title}</h3><pre>{html.escape(text)}</pre>\n")
    return "".join(parts) or "<p>No config.toml in the run's directory.</p>\n"


def page(title, body):
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f"<title>{html.escape(title)}</title><style>{STYLE}</style></head>\n"
            f"<body><h1>{html.escape(title)}</h1>\n{body}</body></html>\n")


def run_page(run, pngs):
    """pngs: [(caption, PNG path)]."""
    m = run.metrics
    title = f"mpcue run: {m.get('drive', '?')}, {run.label}, platform {m.get('platform', '?')}"
    body = ["<h2>Figures</h2>\n"] + [f"<h3>{html.escape(c)}</h3>" + image(p, c) for c, p in pngs]
    body += ["<h2>Metrics (metrics.json)</h2>\n", metrics_tables(m),
             "<h2>Configuration used</h2>\n", configuration(run)]
    return page(title, "".join(body))


def comparison_page(runs, pngs):
    """One table of every metric with a column per run, the figures, each run's configuration."""
    first = runs[0].metrics
    title = f"mpcue comparison: {first.get('drive', '?')}, platform {first.get('platform', '?')}"
    body = ["<h2>Figures</h2>\n"] + [f"<h3>{html.escape(c)}</h3>" + image(p, c) for c, p in pngs]
    flat = [flatten(r.metrics) for r in runs]
    keys = []
    for f in flat:
        keys += [k for k in f if k not in keys]
    rows = [[k] + [f.get(k) for f in flat] for k in keys]
    body += ["<h2>Metrics (each run's metrics.json)</h2>\n",
             table(["metric"] + [r.name or r.label for r in runs], rows)]
    body.append("<h2>Configuration used</h2>\n")
    for r in runs:
        body.append(f"<details><summary>{html.escape(r.name or r.label)}</summary>"
                    f"{configuration(r)}</details>\n")
    return page(title, "".join(body))
