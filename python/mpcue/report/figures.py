"""The figures of a run and of a comparison of runs (the paper's Figs. 5-7, the hexapod's legs)
and of a hexapod's workspace, drawn with matplotlib's Agg backend (no display needed).

Every function returns the matplotlib Figure, so that a caller (or a test) can look at its
artists; save() writes it as PNG and SVG. Labels are mathtext ($\\dot v_y$, ...), units in
brackets; legends sit outside the axes, to the right, so they never cover a curve."""

import matplotlib

matplotlib.use("Agg")  # before anything imports pyplot: files only, never a window

from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
import numpy as np  # noqa: E402

from .data import WORKSPACE_PLANES, shown, unit  # noqa: E402

# Tableau 10: distinct for colour-blind readers too. Runs use RUN_COLOURS[1:], the vehicle's
# own signals black, grey and the first colour (as the paper's figures).
TABLEAU = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
           "#7f7f7f", "#bcbd22", "#17becf")
RUN_COLOURS = ("#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf")
BLACK = "#141414"
GREY = "#6e6e6e"

WIDTH_IN = 12.0
PANEL_HEIGHT_IN = 3.0
DPI = 110
TIME_LABEL = r"$t$ [s]"


def run_colour(i):
    return RUN_COLOURS[(i + 1) % len(RUN_COLOURS)]


def _figure(title, panels, width=WIDTH_IN, panel_height=PANEL_HEIGHT_IN):
    fig = Figure(figsize=(width, panel_height * panels + 0.5), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    fig.suptitle(title)
    axes = fig.subplots(panels, 1, sharex=True, squeeze=False)[:, 0]
    for ax in axes:
        ax.grid(True, color="#dddddd", linewidth=0.6)
    return fig, list(axes)


def _finish(ax, title, ylabel, xlabel=TIME_LABEL):
    ax.set_title(title, loc="left", fontsize="medium")
    ax.set_ylabel(ylabel)
    ax.set_xlabel(xlabel)
    if any(not line.get_label().startswith("_") for line in ax.get_lines()):
        # Outside the axes, right of the plotting area: it cannot hide any curve.
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
                  fontsize="small", frameon=False)


def _time_axis_once(fig):
    # The panels share t: its label under the lowest only.
    for ax in fig.axes[:-1]:
        ax.set_xlabel("")
    return fig


def _deg(x):
    return np.degrees(x)


def lateral_figure(runs):
    """Fig. 5: the vehicle's lateral dynamics (eq. 12), the platform's lateral specific force at
    the head, and the perceived f_y of platform and pre-processed reference, one line per run."""
    first = runs[0]
    c = first.columns
    t = c["t"]
    fig, (a, b, p) = _figure(f"Lateral dynamics: {first.metrics['drive']}", 3)
    direct = c["vehicle_direct_lateral_acceleration"]
    centrifugal = c["vehicle_centrifugal_acceleration"]
    a.plot(t, direct + centrifugal, color=BLACK, label=r"$a_y$")
    a.plot(t, centrifugal, color=GREY, linestyle="--", label=r"$v_x\dot\psi$ (centrifugal)")
    a.plot(t, direct, color=RUN_COLOURS[0], label=r"$\dot v_y$ (direct lateral)")
    _finish(a, r"(a) Vehicle lateral dynamics (eq. 12: $a_y = \dot v_y + v_x\dot\psi$)",
            r"acceleration [m/s$^2$]")
    b.plot(t, direct, color=GREY, linestyle="--", label=r"vehicle $\dot v_y$")
    for i, r in enumerate(runs):
        b.plot(r.columns["t"], r.columns["platform_f_y"], color=run_colour(i),
               label=rf"platform $f_y$, {r.label}")
    _finish(b, "(b) Platform lateral specific force at the head", r"$f_y$ [m/s$^2$]")
    for i, r in enumerate(runs):
        rt = r.columns["t"]
        p.plot(rt, r.columns["perceived_reference_f_y"], color=run_colour(i), linestyle="--",
               label=f"reference, {r.label}")
        p.plot(rt, r.columns["perceived_platform_f_y"], color=run_colour(i),
               label=f"platform, {r.label}")
    _finish(p, r"(c) Perceived $f_y$: platform vs pre-processed reference",
            r"perceived $f_y$ [m/s$^2$]")
    return _time_axis_once(fig)


def yaw_figure(runs):
    """Fig. 6: the vehicle's yaw dynamics (eq. 13), the platform's yaw rate per run, and the
    vehicle's side-slip angle."""
    first = runs[0]
    c = first.columns
    t = c["t"]
    fig, (a, b, s) = _figure(f"Yaw dynamics: {first.metrics['drive']}", 3)
    course = _deg(c["vehicle_course_rate"])
    slip_rate = _deg(c["vehicle_side_slip_rate"])
    a.plot(t, course - slip_rate, color=BLACK, label=r"yaw rate $\dot\psi$")
    a.plot(t, course, color=GREY, linestyle="--", label=r"course rate $\dot\nu$")
    a.plot(t, slip_rate, color=RUN_COLOURS[0], label=r"side-slip rate $\dot\beta$")
    _finish(a, r"(a) Vehicle yaw dynamics (eq. 13: $\dot\psi = \dot\nu - \dot\beta$)",
            "rate [deg/s]")
    for i, r in enumerate(runs):
        b.plot(r.columns["t"], _deg(r.columns["platform_omega_z"]), color=run_colour(i),
               label=f"platform, {r.label}")
    _finish(b, "(b) Platform yaw rate", r"$\omega_z$ [deg/s]")
    s.plot(t, _deg(c["vehicle_side_slip_angle"]), color=RUN_COLOURS[0], label=r"$\beta$")
    _finish(s, "(c) Vehicle side-slip angle", r"$\beta$ [deg]")
    return _time_axis_once(fig)


def displacement_figure(runs):
    """Fig. 7: the platform's lateral, yaw and roll displacement, one line per run."""
    first = runs[0]
    fig, (y, psi, phi) = _figure(
        f"Platform displacement: {first.metrics['drive']} "
        f"(limits: {first.metrics.get('platform', '?')})", 3)
    for i, r in enumerate(runs):
        t = r.columns["t"]
        y.plot(t, r.columns["platform_y"], color=run_colour(i), label=r.label)
        psi.plot(t, _deg(r.columns["platform_yaw"]), color=run_colour(i), label=r.label)
        phi.plot(t, _deg(r.columns["platform_roll"]), color=run_colour(i), label=r.label)
    _finish(y, "(a) Platform lateral displacement", r"$y$ [m]")
    _finish(psi, "(b) Platform yaw displacement", r"yaw $\psi$ [deg]")
    _finish(phi, "(c) Platform roll (tilt coordination)", r"roll $\phi$ [deg]")
    return _time_axis_once(fig)


def legs_figure(run):
    """Hexapod runs: the six leg lengths with the stroke, and the envelope's interventions."""
    c = run.columns
    t = c["t"]
    m = run.metrics
    fig, (lengths, limited) = _figure(
        f"Actuators: {m['drive']} on {m.get('platform', '?')}, {run.label}", 2)
    for i in range(6):
        lengths.plot(t, c[f"leg_{i + 1}"], color=TABLEAU[i], label=f"leg {i + 1}")
    stroke = m["actuators"]["stroke_m"]["leg_1"]
    for k, s in enumerate(stroke):
        lengths.axhline(s, color=GREY, linestyle="--", label="stroke" if k == 0 else "_stroke")
    _finish(lengths, "Leg lengths after the actuator envelope (dashed: stroke)",
            r"length $l_i$ [m]")
    limited.plot(t, c["actuator_limited"], color=RUN_COLOURS[0], label="actuator limited")
    limited.set_yticks([0, 1])
    _finish(limited, "Envelope interventions (1: some leg altered)", "limited")
    return _time_axis_once(fig)


AXIS_NAMES = {"x": ("surge", "x"), "y": ("sway", "y"), "z": ("heave", "z"),
              "roll": ("roll", r"\phi"), "pitch": ("pitch", r"\theta"), "yaw": ("yaw", r"\psi")}


def axis_label(axis):
    name, symbol = AXIS_NAMES[axis]
    return rf"{name} ${symbol}$ [{unit(axis)}]"


def workspace_figure(platform, along, across, plane, cartesian_limits):
    """The reachable region of (across, along), the other axes at neutral, as its two boundary
    curves, with the Cartesian limits' box. `plane`: the CSV's columns (SI units)."""
    name = {"x": "surge", "y": "sway"}[along]
    fig = Figure(figsize=(9.0, 6.5), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    ax.grid(True, color="#dddddd", linewidth=0.6)
    fig.suptitle(f"{platform}: reachable {name} against {across}")
    u = shown(across, plane[across])
    ax.plot(u, shown(along, plane[f"{along}_max"]), color=TABLEAU[0], label="reachable max")
    ax.plot(u, shown(along, plane[f"{along}_min"]), color=TABLEAU[1], label="reachable min")
    (a_lo, a_hi), (b_lo, b_hi) = cartesian_limits[along], cartesian_limits[across]
    bx = shown(across, np.array([b_lo, b_hi, b_hi, b_lo, b_lo]))
    by = shown(along, np.array([a_lo, a_lo, a_hi, a_hi, a_lo]))
    ax.plot(bx, by, color=TABLEAU[3], linestyle="--", label="Cartesian limits")
    _finish(ax, "reachable set, the other axes at neutral", axis_label(along),
            axis_label(across))
    return fig


def save(fig, stem):
    """Writes STEM.png and STEM.svg; returns their paths."""
    png, svg = f"{stem}.png", f"{stem}.svg"
    fig.savefig(png)
    fig.savefig(svg)
    return png, svg


def run_figures(runs):
    """{file stem: Figure} of one run (or of a comparison of runs of one drive)."""
    figures = {"lateral": lateral_figure(runs), "yaw": yaw_figure(runs),
               "displacement": displacement_figure(runs)}
    return figures


def workspace_figures(platform, planes, cartesian_limits):
    """{file stem: Figure} of the workspace report; planes: {stem: columns}."""
    return {stem: workspace_figure(platform, along, across, planes[stem], cartesian_limits)
            for stem, along, across in WORKSPACE_PLANES if stem in planes}
