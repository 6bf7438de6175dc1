"""Bad input raises the exception of its kind with a message that says what is wrong; the
messages are the command line's."""

import json

import numpy as np
import pytest

import fdi
from conftest import EXAMPLES, FIVE_DOF

RNG = np.random.default_rng(0)
U = RNG.standard_normal((300, 2))
Y = RNG.standard_normal((300, 3))


def test_every_exception_is_an_fdi_error():
    for kind in (fdi.DataError, fdi.ConfigError, fdi.ModelError, fdi.BaselineError,
                 fdi.AnalysisError):
        assert issubclass(kind, fdi.FdiError) and kind is not fdi.FdiError
    assert issubclass(fdi.FdiError, Exception)


def test_an_array_of_three_dimensions_is_refused():
    with pytest.raises(fdi.DataError) as e:
        fdi.identify(np.zeros((10, 2, 2)), Y, 0.01)
    assert str(e.value) == (
        "u must be a 1-D array (one channel) or a 2-D array of samples x channels, not an "
        "array of shape (10, 2, 2)"
    )


@pytest.mark.parametrize(
    "bad, dtype",
    [(U.astype(np.int64), "int64"), (U > 0, "bool"), (U.astype(complex), "complex128"),
     (np.full((300, 2), "a"), "<U1")],
)
def test_arrays_of_anything_but_floats_are_a_type_error(bad, dtype):
    with pytest.raises(TypeError) as e:
        fdi.identify(bad, Y, 0.01)
    assert str(e.value) == f"u must hold floating-point numbers (float64), not {dtype}"


def test_a_nan_names_its_sample_and_channel():
    y = Y.copy()
    y[4, 1] = np.nan
    with pytest.raises(fdi.DataError) as e:
        fdi.identify(U, y, 0.01)
    assert str(e.value) == "outputs holds a non-finite value at sample 4 (column 2)"
    u = U.copy()
    u[7, 0] = np.inf
    with pytest.raises(fdi.DataError, match=r"^inputs holds a non-finite value at sample 7"):
        fdi.identify(u, Y, 0.01)


def test_inputs_and_outputs_of_different_lengths_are_refused():
    with pytest.raises(fdi.DataError) as e:
        fdi.identify(U, Y[:-1], 0.01)
    assert str(e.value) == "inputs have 300 samples but outputs have 299"
    # In a baseline, the message names the test (1-based).
    tests = [(U, Y)] * 4 + [(U, Y[:-1])]
    with pytest.raises(fdi.DataError) as e:
        fdi.Baseline.from_tests(tests, dt=0.01)
    assert str(e.value) == "healthy test 5: inputs have 300 samples but outputs have 299"


def test_a_bad_interval_and_missing_intervals_are_refused():
    with pytest.raises(fdi.ConfigError, match="sample interval must be positive, got -1"):
        fdi.identify(U, Y, -1.0)
    with pytest.raises(fdi.DataError) as e:
        fdi.Baseline.from_tests([(U, Y)] * 3)
    assert str(e.value) == "test 1: (u, y) arrays need the sample interval: give dt"


def test_tests_of_the_wrong_kind_are_a_type_error():
    with pytest.raises(TypeError, match="a directory, a file or a list of tests, not int"):
        fdi.Baseline.from_tests(5)
    with pytest.raises(TypeError, match=r"^test 2: expected a \(u, y\) tuple"):
        fdi.Baseline.from_tests([(U, Y), 5], dt=0.01)


def test_settings_out_of_range_are_config_errors():
    healthy = EXAMPLES / "healthy"
    with pytest.raises(fdi.ConfigError) as e:
        fdi.Baseline.from_tests(healthy, stats="fast")
    assert str(e.value) == "invalid setting: unknown statistics 'fast' (robust or paper)"
    with pytest.raises(fdi.ConfigError) as e:
        fdi.Baseline.from_tests(healthy, order=0)
    assert str(e.value) == "invalid settings: order must be at least 1, got 0"
    with pytest.raises(fdi.ConfigError, match="unknown rules 'x'"):
        fdi.Baseline.from_tests(healthy).diagnose(EXAMPLES / "structural", rules="x")


def test_simulation_settings_are_named_as_python_names_them(cli, tmp_path):
    with pytest.raises(fdi.ConfigError) as e:
        fdi.simulate(FIVE_DOF, duration=2, dt=-0.01)
    ours = str(e.value)
    assert ours == "dt must be a positive number of seconds, got -0.01"
    # The command line says the same of its option.
    run = cli("simulate", "--model", FIVE_DOF, "--duration", "2", "--dt", "-0.01",
              "--out", tmp_path / "x", check=False)
    assert run.returncode == 1
    assert run.stderr.strip() == f"error: --{ours}"
    with pytest.raises(fdi.ModelError, match="unknown kind 'valve'"):
        fdi.simulate(FIVE_DOF, duration=1, dt=0.01, faults=["valve:1:dead"])
    with pytest.raises(fdi.ModelError, match="line 3, column 8: unknown variant `x`"):
        fdi.simulate('name = "m"\n[structure]\nkind = "x"\n', duration=1, dt=0.01)


def test_a_broken_baseline_file_gives_the_clis_message(cli, cli_baseline, tmp_path):
    truncated = tmp_path / "truncated.json"
    truncated.write_text(cli_baseline.read_text()[:1000])
    inconsistent = tmp_path / "inconsistent.json"
    data = json.loads(cli_baseline.read_text())
    data["baseline"]["order"] += 2
    inconsistent.write_text(json.dumps(data))
    missing = tmp_path / "missing.json"
    for path in (truncated, inconsistent, missing):
        with pytest.raises(fdi.BaselineError) as e:
            fdi.Baseline.load(path)
        run = cli("diagnose", "--baseline", path, "--current", EXAMPLES / "structural",
                  "--quiet", check=False)
        assert run.returncode == 1
        assert run.stderr.strip() == f"error: {e.value}"
        assert str(path) in str(e.value)


def test_an_unreadable_data_file_gives_the_clis_message(cli, cli_baseline, tmp_path):
    current = tmp_path / "current"
    current.mkdir()
    (current / "test-001.csv").write_text("time,u1,u2,u3,y1,y2,y3,y4,y5\n0,1,2,3,4,5,6,7,x\n")
    with pytest.raises(fdi.DataError) as e:
        fdi.Baseline.load(cli_baseline).diagnose(current)
    run = cli("diagnose", "--baseline", cli_baseline, "--current", current, "--quiet",
              check=False)
    assert run.returncode == 1
    assert run.stderr.strip() == f"error: {e.value}"
    assert "not a number" in str(e.value)
