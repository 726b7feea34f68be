"""Shared helpers of the binding's tests (tests/python/test_binding_*.py): the CLI they compare
with, and the extension, whose absence (a build without MPCUE_BUILD_PYTHON) skips them."""

import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("MPCUE_SOURCE_DIR", Path(__file__).resolve().parents[2]))
CLI = os.environ.get("MPCUE_CLI", str(SOURCE_DIR / "build" / "mpcue"))
TORCS_LAP = SOURCE_DIR / "data" / "torcs_forza_berniw_100hz.csv"


def require_extension():
    """Skips the module's tests without mpcue._mpcue (MPCUE_BUILD_PYTHON=OFF, e.g. the
    sanitizer build)."""
    pytest.importorskip("mpcue._mpcue", reason="mpcue._mpcue not built (MPCUE_BUILD_PYTHON=OFF)")


def cli(*args, check=True):
    """Runs `mpcue ARGS`; returns the CompletedProcess (text)."""
    env = dict(os.environ, MPCUE_PROGRESS="0")
    done = subprocess.run([CLI, *args], capture_output=True, text=True, env=env, check=False)
    if check and done.returncode != 0:
        raise AssertionError(f"mpcue {' '.join(args)} failed ({done.returncode}): {done.stderr}")
    return done


def cli_error(*args) -> str:
    """The message after "mpcue: error: " of a failing `mpcue ARGS` (its last stderr line)."""
    done = cli(*args, check=False)
    assert done.returncode == 1, (done.returncode, done.stderr)
    line = done.stderr.strip().splitlines()[-1]
    assert line.startswith("mpcue: error: "), line
    return line[len("mpcue: error: "):]
