"""mpcue: real-time MPC motion cueing with side-slip dynamics, from Python (docs/python.md).

The cueing chain tick by tick (Chain), a whole offline run with numpy arrays and the metrics of
metrics.json (run), the built-in scenarios, platform presets and files, and hexapod kinematics
(Hexapod). SI units, ISO 8855 axes (x forward, y left, z up); poses are (x, y, z, roll, pitch,
yaw) in m and rad. The library's errors are raised as InputError (a file: log, output) and
ConfigError (a setting), both ValueError, and ValueError itself (an unknown name, a bad argument),
with the one-line messages the command line prints after "mpcue: error: ".

The compiled part (mpcue._mpcue) is imported when first needed, so that the pure-Python modules
(mpcue.report, the tuning) import without it.
"""

from __future__ import annotations

import json
import os
import warnings as _warnings
from typing import Any, NamedTuple

__version__ = "0.1.0"
__all__ = [
    "AXES",
    "Chain",
    "ConfigError",
    "Hexapod",
    "InputError",
    "MpcueWarning",
    "Platform",
    "RunResult",
    "VehicleSample",
    "default_config",
    "drive_samples",
    "hexapod_presets",
    "platform",
    "platform_presets",
    "run",
    "scenarios",
]

#: The platform's axes in the order of every 6-vector (poses, commands, limits).
AXES = ("x", "y", "z", "roll", "pitch", "yaw")


def _ext():
    from mpcue import _mpcue  # noqa: PLC0415 (deferred: see the module's docstring)

    return _mpcue


class MpcueWarning(UserWarning):
    """A legal but implausible setting, or replaced values in a log (the CLI's warning lines)."""


def __getattr__(name: str) -> Any:
    # The extension's types, without importing it at package import time.
    if name in ("InputError", "ConfigError", "VehicleSample", "PlatformCommand", "ChainTick"):
        return getattr(_ext(), name)
    raise AttributeError(f"module 'mpcue' has no attribute {name!r}")


def _config_args(config) -> tuple[str, str]:
    """(path, text) for the extension: None (the defaults), a TOML file's path, or TOML text."""
    if config is None:
        return "", ""
    if isinstance(config, os.PathLike):
        return os.fspath(config), ""
    if not isinstance(config, str):
        raise TypeError("config: None, a TOML file's path or TOML text")
    if os.path.isfile(config) or not any(c in config for c in "=[\n"):
        return config, ""
    return "", config


def _warn(lines) -> None:
    for line in lines:
        _warnings.warn(line, MpcueWarning, stacklevel=3)


def _file_arg(path) -> str:
    return "" if path is None else os.fspath(path)


# ---- Catalogues -----------------------------------------------------------------------------


def scenarios() -> list[dict]:
    """The built-in scenarios: [{"name", "description", "duration_s"}], as `mpcue scenarios`."""
    return _ext().scenarios()


def platform_presets() -> list[str]:
    """Every preset name `--platform` accepts."""
    return list(_ext().platform_presets())


def hexapod_presets() -> list[str]:
    """The presets with a hexapod geometry."""
    return list(_ext().hexapod_presets())


def default_config() -> str:
    """The shipped configuration as commented TOML (what `mpcue config` prints)."""
    return _ext().default_config_toml()


class Platform(NamedTuple):
    """A platform preset or TOML file: its Cartesian limits per axis, and whether it is a hexapod."""

    name: str
    #: {"x": {"min_position", "max_position", "max_velocity", "max_acceleration"}, ...} (SI, rad)
    limits: dict
    has_hexapod: bool
    #: The platform as TOML (what a platform file holds).
    toml: str


def platform(preset_or_file) -> Platform:
    """A preset (platform_presets()) or a platform TOML file (docs/platform.md)."""
    return Platform(*_ext().platform_limits(os.fspath(preset_or_file)))


def drive_samples(scenario: str | None = None, input=None, config=None) -> tuple[str, list]:
    """A drive as the chain reads it: (name, [VehicleSample]) on the control grid of `config`.

    `scenario` (default double-s) or `input` (a vehicle log: mpcue CSV or TORCS CSV).
    """
    cpath, ctext = _config_args(config)
    return _ext().drive_samples(scenario or "", _file_arg(input), cpath, ctext)


# ---- The cueing chain, tick by tick ---------------------------------------------------------


class Chain:
    """The cueing chain of one rig, one control period per tick() (what a simulator embeds).

    Input validation, pre-processing, the cueing algorithm and the final limiter, then the
    platform output stage (a hexapod's actuator envelope), as an offline run has them: fed the
    same samples, its commands are those of run()'s trajectory. The MPC's oracle prediction
    (which needs the future) is for offline runs only.
    """

    def __init__(self, algorithm: str = "mpc", preprocess: str | None = None,
                 platform: str = "generic-mid", config=None):
        cpath, ctext = _config_args(config)
        self._chain = _ext().Chain(algorithm, preprocess or "", os.fspath(platform), cpath, ctext)
        _warn(self._chain.warnings)

    def tick(self, sample=None, **fields):
        """One control period: a VehicleSample, or its fields as keywords (t, specific_force,
        angular_velocity, velocity, ...). Returns the ChainTick: .vehicle (validated),
        .reference (pre-processed), .desired, .command (final-limited PlatformCommand, with
        .position/.velocity/.acceleration arrays of 6), .limited. The pose the platform takes
        is .output.pose (a hexapod's: that of its legs, .output.leg_lengths)."""
        if sample is None:
            sample = _ext().VehicleSample()
        for key, value in fields.items():
            setattr(sample, key, value)
        return self._chain.tick(sample)

    @property
    def output(self):
        """The platform output of the last tick (ActuatorCommand: .pose, .leg_lengths, .limited)."""
        return self._chain.output

    def reset(self) -> None:
        """Back to neutral at rest, every stage cleared."""
        self._chain.reset()

    sample_time = property(lambda self: self._chain.sample_time, doc="control period, s")
    algorithm = property(lambda self: self._chain.algorithm)
    preprocess = property(lambda self: self._chain.preprocess)
    platform = property(lambda self: self._chain.platform)
    has_hexapod = property(lambda self: self._chain.has_hexapod)


# ---- A whole offline run --------------------------------------------------------------------


class RunResult:
    """An offline run: its trajectory (the columns of trajectory.csv, numpy arrays, SI) and its
    metrics (metrics.json as a dict: the same keys, null as None)."""

    def __init__(self, native):
        self._native = native
        self._metrics = None
        self._trajectory = None

    drive = property(lambda self: self._native.drive)
    algorithm = property(lambda self: self._native.algorithm)
    preprocess = property(lambda self: self._native.preprocess)
    platform = property(lambda self: self._native.platform)
    sample_time = property(lambda self: self._native.sample_time, doc="s")

    def __len__(self) -> int:
        return self._native.ticks

    @property
    def metrics_json(self) -> str:
        """metrics.json's text, as `mpcue run` writes it."""
        return self._native.metrics_json

    @property
    def metrics(self) -> dict:
        if self._metrics is None:
            self._metrics = json.loads(self._native.metrics_json)
        return self._metrics

    @property
    def trajectory(self) -> dict:
        """{column: array of len(self)}, trajectory.csv's columns in its order (docs/outputs.md)."""
        if self._trajectory is None:
            names, values = self._native.trajectory_columns()
            values.flags.writeable = False
            self._trajectory = dict(zip(names, values))
        return self._trajectory

    @property
    def columns(self) -> list[str]:
        return list(self.trajectory)

    def __getitem__(self, column: str):
        return self.trajectory[column]

    def __repr__(self) -> str:
        return (f"RunResult(drive={self.drive!r}, algorithm={self.algorithm!r}, "
                f"preprocess={self.preprocess!r}, platform={self.platform!r}, ticks={len(self)})")


def run(scenario: str | None = None, input=None, algorithm: str = "mpc",
        preprocess: str | None = None, platform: str = "generic-mid", config=None,
        bound: bool = False) -> RunResult:
    """Cue a drive offline: `mpcue run --algorithm A [--preprocess P] --platform ... [--bound]`.

    scenario: a built-in scenario (default double-s) or input: a vehicle log file, not both;
    algorithm: "washout" or "mpc"; preprocess: "baseline", "side-slip" or "vehicle" (default
    the configuration's); platform: a preset or a platform TOML file; config: None (the
    defaults), a TOML file's path or TOML text; bound: also the achievable bound and the gap
    each channel closed (metrics["bound"]). The GIL is released while it runs.
    """
    cpath, ctext = _config_args(config)
    native = _ext().run_offline(scenario or "", _file_arg(input), algorithm, preprocess or "",
                                os.fspath(platform), cpath, ctext, bound)
    _warn(native.warnings)
    return RunResult(native)


# ---- Hexapod kinematics and workspace -------------------------------------------------------


class Forward(NamedTuple):
    pose: Any  #: (6,) x, y, z (m), roll, pitch, yaw (rad): offset from neutral
    converged: bool
    iterations: int
    residual: float  #: max |L_i(pose) - target_i|, m


class Hexapod:
    """A hexapod's kinematics (docs/platform.md, "Hexapod"): a hexapod preset or a platform file
    with a [hexapod] table. Poses are the motion reference point's offset from neutral and the
    platform's roll, pitch, yaw; leg i joins base_joints[i] (base frame) to platform_joints[i]
    (upper frame)."""

    def __init__(self, preset_or_file="generic-hexapod"):
        self._k = _ext().HexapodKinematics(os.fspath(preset_or_file))

    name = property(lambda self: self._k.name)
    base_joints = property(lambda self: self._k.base_joints, doc="(6, 3) m, base frame")
    platform_joints = property(lambda self: self._k.platform_joints, doc="(6, 3) m, upper frame")
    motion_reference_point = property(lambda self: self._k.motion_reference_point,
                                      doc="(3,) m, upper frame")
    neutral_height = property(lambda self: self._k.neutral_height, doc="m")
    park = property(lambda self: self._k.park, doc="park pose (6,)")
    strokes = property(lambda self: self._k.strokes, doc="(6, 2) min and max leg length, m")
    neutral_lengths = property(lambda self: self._k.neutral_lengths, doc="(6,) m")

    def leg_lengths(self, pose):
        """Inverse kinematics: leg lengths (m) of a pose (6,) -> (6,), or of poses (n, 6) -> (n, 6)."""
        return self._k.leg_lengths(pose)

    def jacobian(self, pose):
        """dL_i/dq_j at a pose, (6, 6)."""
        return self._k.jacobian(pose)

    def forward(self, lengths, guess=None, max_iterations: int = 30,
                tolerance: float = 1e-12) -> Forward:
        """Forward kinematics by Newton's method from `guess` (default neutral)."""
        if guess is None:
            guess = [0.0] * 6
        return Forward(*self._k.forward(lengths, guess, max_iterations, tolerance))

    def reachable(self, pose) -> bool:
        """Every leg of the pose inside its stroke."""
        return self._k.reachable(pose)

    def single_axis_ranges(self) -> dict:
        """{axis: (min, max)}: what each axis alone reaches from neutral (m, rad)."""
        return self._k.single_axis_ranges()
