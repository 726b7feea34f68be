"""The library's errors in Python: the exception types, and the same one-line messages as the
CLI's "mpcue: error: ..." for the same mistake."""

import warnings

import pytest

from binding_support import cli, cli_error, require_extension

require_extension()
import mpcue  # noqa: E402


def test_exception_types():
    assert issubclass(mpcue.InputError, ValueError)
    assert issubclass(mpcue.ConfigError, ValueError)
    from mpcue import ConfigError, InputError  # noqa: F401 (the documented import)


def test_unknown_names_are_value_errors_with_the_clis_message():
    with pytest.raises(ValueError) as e:
        mpcue.run(scenario="no-such-drive")
    assert str(e.value) == cli_error("run", "--scenario", "no-such-drive", "--out", "/dev/null/x")
    with pytest.raises(ValueError) as e:
        mpcue.run(algorithm="no-such-algorithm")
    assert str(e.value) == cli_error("run", "--algorithm", "no-such-algorithm", "--out",
                                     "/dev/null/x")
    with pytest.raises(ValueError) as e:
        mpcue.Chain(algorithm="no-such-algorithm")
    assert "unknown algorithm 'no-such-algorithm'" in str(e.value)


def test_a_bad_setting_is_a_config_error_with_the_clis_message(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[run]\nsample_time = -1.0\n")
    with pytest.raises(mpcue.ConfigError) as e:
        mpcue.run(config=str(path))
    assert "\n" not in str(e.value)
    assert str(e.value) == cli_error("run", "--config", str(path), "--out", str(tmp_path / "o"))
    with pytest.raises(mpcue.ConfigError, match="no_such_key"):
        mpcue.Chain(config="[run]\nno_such_key = 1\n")


def test_a_bad_log_is_an_input_error_with_the_clis_message(tmp_path):
    path = tmp_path / "broken.csv"
    path.write_text("t,f_x\n0.0,1.0\n0.01\n")
    with pytest.raises(mpcue.InputError) as e:
        mpcue.run(input=path)
    assert str(e.value) == cli_error("run", "--input", str(path), "--out", str(tmp_path / "o"))
    assert str(path) in str(e.value)


def test_a_bad_platform_file_is_a_config_error_with_the_clis_message(tmp_path):
    path = tmp_path / "platform.toml"
    path.write_text('name = "half"\n[x]\nmin_position = -0.1\n')
    with pytest.raises(mpcue.ConfigError) as e:
        mpcue.platform(path)
    assert str(e.value) == cli_error("run", "--platform", str(path), "--out", str(tmp_path / "o"))


def test_an_implausible_setting_warns_as_the_cli_does(tmp_path):
    path = tmp_path / "odd.toml"
    path.write_text("[mpc.yaw]\nperceived_rate = 1e12\n")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        mpcue.Chain(algorithm="washout", config=str(path))
    assert [w.category for w in caught] == [mpcue.MpcueWarning]
    done = cli("run", "--quiet", "--algorithm", "washout", "--scenario", "braking", "--config",
               str(path), "--out", str(tmp_path / "o"))
    expected = [line[len("mpcue: warning: "):] for line in done.stderr.splitlines()
                if line.startswith("mpcue: warning: ")]
    assert [str(w.message) for w in caught] == expected
    assert "[mpc.yaw] perceived_rate" in expected[0]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        mpcue.Chain(algorithm="washout", config=mpcue.default_config())
    assert not caught
