"""Reading what `mpcue run` and `mpcue workspace` write (docs/outputs.md): trajectory.csv,
metrics.json, config.toml and platform.toml of a run, workspace.json and the plane CSVs of a
workspace report. Plain numpy and json: no matplotlib here."""

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


def read_csv_columns(path):
    """{column name: float array} of a CSV with one header line (mpcue's writer: no quoting)."""
    path = Path(path)
    with path.open() as f:
        header = f.readline().strip().split(",")
    values = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if values.size == 0:
        values = np.empty((0, len(header)))
    if values.shape[1] != len(header):
        raise ValueError(f"{path}: {values.shape[1]} values per row, {len(header)} names")
    return {name: values[:, i] for i, name in enumerate(header)}


def _text_if_present(path):
    return path.read_text() if path.is_file() else None


@dataclass
class Run:
    """One run's output directory."""

    dir: Path
    columns: dict
    metrics: dict
    config_toml: str = None
    platform_toml: str = None
    name: str = field(default="")

    @property
    def label(self):
        """"algorithm preprocess", as the CLI's results table and the legends name a run."""
        return f"{self.metrics.get('algorithm', '?')} {self.metrics.get('preprocess', '?')}"

    @property
    def hexapod(self):
        return "actuators" in self.metrics and "leg_1" in self.columns

    def column(self, name):
        return self.columns[name]


def read_run(directory):
    """A run's outputs from DIR (trajectory.csv and metrics.json; the TOML files if there)."""
    d = Path(directory)
    with (d / "metrics.json").open() as f:
        metrics = json.load(f)
    return Run(
        dir=d,
        columns=read_csv_columns(d / "trajectory.csv"),
        metrics=metrics,
        config_toml=_text_if_present(d / "config.toml"),
        platform_toml=_text_if_present(d / "platform.toml"),
        name=d.name,
    )


# The two planes of the workspace report: (file stem, along axis, across axis).
WORKSPACE_PLANES = (("workspace_surge_pitch", "x", "pitch"), ("workspace_sway_roll", "y", "roll"))
ROTATIONS = ("roll", "pitch", "yaw")


def shown(axis, value):
    """SI value in the unit the report shows: m for translations, deg for rotations."""
    return np.degrees(value) if axis in ROTATIONS else value


def unit(axis):
    return "deg" if axis in ROTATIONS else "m"


def finite_or_none(v):
    return v if isinstance(v, (int, float)) and math.isfinite(v) else None
