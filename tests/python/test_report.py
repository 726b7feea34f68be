"""mpcue.report (python/mpcue/report/): the figures of a run drawn with matplotlib from the files
`mpcue run` writes, checked on a synthetic run whose columns are known closed forms: the curves
are the CSV's columns (or the paper's identities of them), labels are mathtext with units in
brackets, legends never cover the plotting area, PNG/SVG files are valid, and report.html is
self-contained and shows every metric. Run by ctest (Python.test_report) with PYTHONPATH set."""

import base64
import json
import math
import os
import re
import subprocess
import xml.etree.ElementTree as ET
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
from matplotlib import mathtext  # noqa: E402

import mpcue.report as report  # noqa: E402
from mpcue.report import figures  # noqa: E402
from mpcue.report.data import read_run  # noqa: E402

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
T = np.linspace(0.0, 10.0, 501)
AXES = ("x", "y", "z", "roll", "pitch", "yaw")
CHANNELS = ("f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z")


def synthetic_columns(hexapod, phase=0.0):
    """Every column the figures read, as distinct sines (so a swapped column shows)."""
    c = {"t": T}
    k = 1
    names = ([f"platform_{a}" for a in AXES] + [
        "vehicle_side_slip_angle", "vehicle_side_slip_rate", "vehicle_course_rate",
        "vehicle_direct_lateral_acceleration", "vehicle_centrifugal_acceleration"] +
        [f"{kind}_{ch}" for ch in CHANNELS for kind in (
            "vehicle", "reference", "platform", "perceived_vehicle", "perceived_reference",
            "perceived_platform")])
    if hexapod:
        names += [f"leg_{i}" for i in range(1, 7)]
    for n in names:
        c[n] = (0.1 * k) * np.sin((0.3 + 0.07 * k) * T + phase)
        k += 1
    if hexapod:
        c["actuator_limited"] = (np.sin(T) > 0.9).astype(float)
    return c


def synthetic_metrics(algorithm, preprocess, hexapod):
    m = {"drive": "double-s", "algorithm": algorithm, "preprocess": preprocess,
         "platform": "dim-hexapod" if hexapod else "generic-mid", "sample_time_s": 0.01,
         "samples": len(T), "channels": {}}
    for i, ch in enumerate(CHANNELS):
        m["channels"][ch] = {"rmse": 0.123456789 * (i + 1), "correlation": 0.9 - 0.01 * i,
                             "delay_s": None, "delay_found": False,
                             "reference_rmse": 1.0 / (i + 3)}
    m["workspace_use"] = {a: 0.05 * (j + 1) for j, a in enumerate(AXES)}
    m["limit_hits_per_axis"] = {a: j for j, a in enumerate(AXES)}
    m["limit_hits"] = 15
    m["limit_violations"] = 0
    m["oversteer"] = {"events": 2, "platform_fy_vs_direct_lateral_correlation": 0.6180339}
    if hexapod:
        m["actuators"] = {"limit_hits": 3, "stroke_m": {f"leg_{i}": [0.5, 0.9] for i in
                                                        range(1, 7)}}
    return m


def write_run(directory, algorithm="mpc", preprocess="side-slip", hexapod=False, phase=0.0):
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    cols = synthetic_columns(hexapod, phase)
    names = list(cols)
    np.savetxt(d / "trajectory.csv", np.column_stack([cols[n] for n in names]), delimiter=",",
               header=",".join(names), comments="", fmt="%.17g")
    (d / "metrics.json").write_text(json.dumps(synthetic_metrics(algorithm, preprocess,
                                                                 hexapod)))
    (d / "config.toml").write_text("sample_time = 0.01\n[washout]\nsway_break_hz = 0.5 # <&>\n")
    return cols


@pytest.fixture(scope="module")
def drawn(tmp_path_factory):
    """A synthetic hexapod run and what report_run wrote for it (drawn once: drawing is slow)."""
    d = tmp_path_factory.mktemp("run")
    write_run(d, hexapod=True)
    return d, report.report_run(d)


@pytest.fixture
def run_dir(drawn):
    return drawn[0]


def test_figures_are_valid_png_and_svg(drawn):
    run_dir, written = drawn
    for stem in ("lateral", "yaw", "displacement", "legs"):
        png = (run_dir / f"{stem}.png").read_bytes()
        assert png[:8] == PNG_SIGNATURE
        assert png[12:16] == b"IHDR"
        width, height = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
        assert width >= 800 and height >= 400, (stem, width, height)
        root = ET.parse(run_dir / f"{stem}.svg").getroot()
        assert root.tag == "{http://www.w3.org/2000/svg}svg"
        assert str(run_dir / f"{stem}.svg") in written


def lines_by_label(ax):
    return {line.get_label(): line for line in ax.get_lines()}


def test_lateral_figure_draws_the_csv_columns_and_eq_12(run_dir):
    run = read_run(run_dir)
    cols = run.columns
    fig = figures.lateral_figure([run])
    a, b, p = fig.axes[:3]
    la = lines_by_label(a)
    direct = cols["vehicle_direct_lateral_acceleration"]
    centrifugal = cols["vehicle_centrifugal_acceleration"]
    np.testing.assert_allclose(la[r"$\dot v_y$ (direct lateral)"].get_ydata(), direct)
    np.testing.assert_allclose(la[r"$v_x\dot\psi$ (centrifugal)"].get_ydata(), centrifugal)
    # eq. 12: a_y = v_y' + v_x r
    np.testing.assert_allclose(la["$a_y$"].get_ydata(), direct + centrifugal)
    for line in a.get_lines():
        np.testing.assert_allclose(line.get_xdata(), T)
    lb = lines_by_label(b)
    np.testing.assert_allclose(lb["platform $f_y$, mpc side-slip"].get_ydata(),
                               cols["platform_f_y"])
    lp = lines_by_label(p)
    np.testing.assert_allclose(lp["platform, mpc side-slip"].get_ydata(),
                               cols["perceived_platform_f_y"])
    np.testing.assert_allclose(lp["reference, mpc side-slip"].get_ydata(),
                               cols["perceived_reference_f_y"])


def test_yaw_and_displacement_figures_are_in_degrees(run_dir):
    run = read_run(run_dir)
    cols = run.columns
    deg = 180.0 / math.pi
    a, b, s = figures.yaw_figure([run]).axes[:3]
    la = lines_by_label(a)
    np.testing.assert_allclose(la[r"side-slip rate $\dot\beta$"].get_ydata(),
                               deg * cols["vehicle_side_slip_rate"])
    # eq. 13: r = nu' - beta'
    np.testing.assert_allclose(la[r"yaw rate $\dot\psi$"].get_ydata(),
                               deg * (cols["vehicle_course_rate"] - cols["vehicle_side_slip_rate"]))
    np.testing.assert_allclose(lines_by_label(b)["platform, mpc side-slip"].get_ydata(),
                               deg * cols["platform_omega_z"])
    np.testing.assert_allclose(s.get_lines()[0].get_ydata(), deg * cols["vehicle_side_slip_angle"])
    y, psi, phi = figures.displacement_figure([run]).axes[:3]
    np.testing.assert_allclose(y.get_lines()[0].get_ydata(), cols["platform_y"])
    np.testing.assert_allclose(psi.get_lines()[0].get_ydata(), deg * cols["platform_yaw"])
    np.testing.assert_allclose(phi.get_lines()[0].get_ydata(), deg * cols["platform_roll"])


def test_legs_figure_has_six_legs_and_the_stroke(run_dir):
    run = read_run(run_dir)
    lengths = figures.legs_figure(run).axes[0]
    ll = lines_by_label(lengths)
    for i in range(1, 7):
        np.testing.assert_allclose(ll[f"leg {i}"].get_ydata(), run.columns[f"leg_{i}"])
    strokes = sorted(line.get_ydata()[0] for line in lengths.get_lines()
                     if "stroke" in line.get_label())
    assert strokes == [0.5, 0.9]


def all_figures(run_dir, tmp_path):
    run = read_run(run_dir)
    other = read_run(run_dir)
    other.metrics = dict(other.metrics, preprocess="baseline")
    yield from figures.run_figures([run, other]).values()
    yield figures.legs_figure(run)
    plane = {"pitch": np.linspace(-0.3, 0.3, 21), "x_min": -np.ones(21), "x_max": np.ones(21)}
    limits = {a: [-0.2, 0.2] for a in AXES}
    yield figures.workspace_figure("dim-hexapod", "x", "pitch", plane, limits)


def test_labels_are_mathtext_with_units_in_brackets(run_dir, tmp_path):
    parser = mathtext.MathTextParser("path")
    seen = []
    for fig in all_figures(run_dir, tmp_path):
        for ax in fig.axes:
            texts = [ax.get_xlabel(), ax.get_ylabel(), ax.get_title(loc="left")]
            texts += [line.get_label() for line in ax.get_lines()
                      if not line.get_label().startswith("_")]
            for text in texts:
                if text.count("$") % 2:
                    pytest.fail(f"unbalanced $ in {text!r}")
                for math_part in re.findall(r"\$[^$]+\$", text):
                    parser.parse(math_part)  # raises if not valid mathtext
                seen.append(text)
            assert re.search(r"\[[^\]]+\]$", ax.get_ylabel()) or ax.get_ylabel() == "limited", \
                ax.get_ylabel()
            assert re.search(r"\[[^\]]+\]$", ax.get_xlabel()) or not ax.get_xlabel()
    joined = "\n".join(seen)
    for symbol in (r"$\dot v_y$", r"$\dot\beta$", r"$\dot\psi$", "$f_y$", r"$\omega_z$",
                   r"[m/s$^2$]", "[deg/s]", "$t$ [s]"):
        assert symbol in joined, symbol
    # Not the old ASCII stand-ins.
    assert "v_y'" not in joined and "f_y~" not in joined


def overlap(a, b):
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def test_legends_do_not_cover_any_plotting_area(run_dir, tmp_path):
    checked = 0
    for fig in all_figures(run_dir, tmp_path):
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        whole = fig.bbox
        plotting_areas = [ax.get_window_extent(renderer) for ax in fig.axes]
        for ax in fig.axes:
            legend = ax.get_legend()
            if legend is None:
                continue
            box = legend.get_window_extent(renderer)
            # Inside the image (not cut off) ...
            assert box.x0 >= whole.x0 - 1 and box.x1 <= whole.x1 + 1, (box, whole)
            assert box.y0 >= whole.y0 - 1 and box.y1 <= whole.y1 + 1, (box, whole)
            # ... and over no axes' data region, hence over no curve.
            for area in plotting_areas:
                assert not overlap(box, area), (ax.get_title(loc="left"), box, area)
            # Every curve's data points lie in the plotting areas (the legend is elsewhere).
            for line in ax.get_lines():
                xy = ax.transData.transform(np.column_stack([line.get_xdata(),
                                                             line.get_ydata()]))
                inside = ((xy[:, 0] >= box.x0) & (xy[:, 0] <= box.x1) &
                          (xy[:, 1] >= box.y0) & (xy[:, 1] <= box.y1))
                assert not inside.any(), line.get_label()
            checked += 1
    assert checked >= 8


class Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.references, self.cells, self.tags, self.images = [], [], [], []
        self._in_cell = False

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        for name, value in attrs:
            if name in ("src", "href", "data", "poster", "srcset", "action"):
                self.references.append(value)
            if tag == "img" and name == "src":
                self.images.append(value)
        self._in_cell = tag == "td"

    def handle_endtag(self, tag):
        if tag == "td":
            self._in_cell = False

    def handle_data(self, data):
        if self._in_cell:
            self.cells.append(data.strip())


def numbers_in(cells):
    out = []
    for c in cells:
        for part in c.split(","):
            try:
                out.append(float(part))
            except ValueError:
                pass
    return out


def leaves(d):
    for v in d.values():
        if isinstance(v, dict):
            yield from leaves(v)
        elif isinstance(v, list):
            yield from v
        else:
            yield v


def check_self_contained(page):
    p = Links()
    p.feed(page)
    assert p.references, "no embedded figure"
    for ref in p.references:
        assert ref.startswith("data:"), ref
    assert "link" not in p.tags and "script" not in p.tags and "iframe" not in p.tags
    assert "url(" not in page and "@import" not in page
    for src in p.images:
        assert src.startswith("data:image/png;base64,")
        assert base64.b64decode(src.split(",", 1)[1])[:8] == PNG_SIGNATURE
    return p


def expect_every_metric(parser, metrics):
    values = numbers_in(parser.cells)
    for v in leaves(metrics):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            continue
        assert any(math.isclose(v, w, rel_tol=1e-5, abs_tol=1e-12) for w in values), v


def test_run_report_is_self_contained_with_metrics_and_configuration(run_dir):
    page = (run_dir / "report.html").read_text()
    parser = check_self_contained(page)
    assert len(parser.images) == 4  # lateral, yaw, displacement, legs
    metrics = json.loads((run_dir / "metrics.json").read_text())
    expect_every_metric(parser, metrics)
    assert "0.123457" in page  # f_x rmse 0.123456789 to 6 digits
    assert "sway_break_hz = 0.5 # &lt;&amp;&gt;" in page  # config.toml, escaped


def test_comparison_report_has_each_algorithms_figures_and_all_runs(tmp_path):
    out = tmp_path / "out"
    variants = ["washout-baseline", "washout-side-slip", "mpc-baseline", "mpc-side-slip"]
    for i, v in enumerate(variants):
        algorithm, preprocess = v.split("-", 1)
        write_run(out / v, algorithm, preprocess, phase=0.1 * i)
    report.report_comparison(out, variants)
    # The MPC's comparison unprefixed (the paper's), the washout's prefixed.
    for stem in ("lateral", "yaw", "displacement"):
        for name in (stem, f"washout-{stem}"):
            assert (out / f"{name}.png").read_bytes()[:8] == PNG_SIGNATURE
            ET.parse(out / f"{name}.svg")
        for v in variants:
            assert (out / v / f"{stem}.png").is_file()
    page = (out / "report.html").read_text()
    parser = check_self_contained(page)
    assert len(parser.images) == 6
    for v in variants:
        assert v in page
        expect_every_metric(parser, json.loads((out / v / "metrics.json").read_text()))
    # One line per run of the algorithm in its comparison.
    runs = [read_run(out / v) for v in variants[2:]]
    b = figures.lateral_figure(runs).axes[1]
    labels = [line.get_label() for line in b.get_lines()]
    assert labels == [r"vehicle $\dot v_y$", "platform $f_y$, mpc baseline",
                      "platform $f_y$, mpc side-slip"]


def test_workspace_figures_from_the_csv(tmp_path):
    d = tmp_path / "ws"
    d.mkdir()
    pitch = np.linspace(-0.4, 0.4, 11)
    np.savetxt(d / "workspace_surge_pitch.csv", np.column_stack([pitch, -0.1 - pitch**2,
                                                                 0.1 + pitch**2]),
               delimiter=",", header="pitch,x_min,x_max", comments="")
    roll = np.linspace(-0.3, 0.3, 11)
    np.savetxt(d / "workspace_sway_roll.csv", np.column_stack([roll, -0.2 + 0 * roll,
                                                               0.2 + 0 * roll]),
               delimiter=",", header="roll,y_min,y_max", comments="")
    (d / "workspace.json").write_text(json.dumps(
        {"platform": "dim-hexapod", "cartesian_limits": {a: [-0.05, 0.05] for a in AXES}}))
    report.report_workspace(d)
    for stem in ("workspace_surge_pitch", "workspace_sway_roll"):
        assert (d / f"{stem}.png").read_bytes()[:8] == PNG_SIGNATURE
        ET.parse(d / f"{stem}.svg")
    workspace, planes = report.read_workspace(d)
    fig = figures.workspace_figures("dim-hexapod", planes, workspace["cartesian_limits"])[
        "workspace_surge_pitch"]
    ax = fig.axes[0]
    top = lines_by_label(ax)["reachable max"]
    np.testing.assert_allclose(top.get_xdata(), np.degrees(pitch))  # rotations in degrees
    np.testing.assert_allclose(top.get_ydata(), 0.1 + pitch**2)    # translations in metres
    box = lines_by_label(ax)["Cartesian limits"]
    assert max(box.get_xdata()) == pytest.approx(np.degrees(0.05))
    assert max(box.get_ydata()) == pytest.approx(0.05)
    assert ax.get_xlabel() == r"pitch $\theta$ [deg]" and ax.get_ylabel() == "surge $x$ [m]"


def test_missing_matplotlib_is_one_note_and_exit_status_3(tmp_path):
    shadow = tmp_path / "shadow" / "matplotlib"
    shadow.mkdir(parents=True)
    (shadow / "__init__.py").write_text("raise ImportError('absent')\n")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path / "shadow"), env.get("PYTHONPATH", "")])
    r = subprocess.run(["/usr/bin/python3", "-m", "mpcue.report", "run", str(tmp_path)],
                       env=env, capture_output=True, text=True)
    assert r.returncode == 3
    assert r.stderr.startswith("mpcue: note: no plots: matplotlib missing")
    assert r.stderr.count("\n") == 1
    assert "apt-get install python3-matplotlib" in r.stderr


@pytest.mark.skipif(not os.environ.get("MPCUE_CLI"), reason="MPCUE_CLI (the built mpcue) unset")
def test_real_run_report_shows_every_metric(tmp_path):
    out = tmp_path / "out"
    subprocess.run([os.environ["MPCUE_CLI"], "run", "--no-plots", "--quiet", "--scenario",
                    "double-s", "--algorithm", "mpc", "--preprocess", "side-slip", "--platform",
                    "dim-hexapod", "--out", str(out)], check=True)
    report.report_run(out)
    parser = check_self_contained((out / "report.html").read_text())
    assert len(parser.images) == 4
    expect_every_metric(parser, json.loads((out / "metrics.json").read_text()))
    run = read_run(out)
    np.testing.assert_allclose(
        lines_by_label(figures.lateral_figure([run]).axes[1])[
            "platform $f_y$, mpc side-slip"].get_ydata(),
        np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1)[
            :, (out / "trajectory.csv").read_text().split("\n")[0].split(",").index(
                "platform_f_y")])
