"""The Python API against the `fdi` binary on fixtures/examples: the same diagnoses,
coefficients, JSON and HTML reports, and baseline files that each side reads from the other."""

import json
import pickle

import numpy as np
import pytest

import fdi
from conftest import EXAMPLES, FAULTY_SETS

#: What `cargo xtask examples` injected into each faulty set (independent of fdi's output).
INJECTED = {
    "structural": ("structural", None, None),
    "sensor-2-damaged": ("sensor", 2, None),
    "actuator-2-dead": ("actuator", None, 2),
}


def relative_difference(a, b):
    return abs(a - b) / max(abs(a), abs(b), 1e-300)


def cli_diagnosis(cli, baseline, current, tmp_path):
    """`fdi diagnose --baseline B --current DIR` with its JSON and HTML reports."""
    out, html = tmp_path / "report.json", tmp_path / "report.html"
    cli(
        "diagnose", "--baseline", baseline, "--current", current,
        "--json", out, "--report", html, "--quiet",
    )
    return out.read_text(), html.read_text()


@pytest.mark.parametrize("name", FAULTY_SETS)
def test_the_json_and_html_reports_are_the_clis(cli, cli_baseline, tmp_path, name):
    current = EXAMPLES / name
    cli_json, cli_html = cli_diagnosis(cli, cli_baseline, current, tmp_path)
    result = fdi.Baseline.load(cli_baseline).diagnose(current)
    assert result.to_json() == cli_json
    assert result.to_dict() == json.loads(cli_json)
    python_html = tmp_path / "python.html"
    assert result.report_html(python_html) is None
    assert python_html.read_text() == cli_html
    assert result.report_html() == cli_html


@pytest.mark.parametrize("name", FAULTY_SETS)
def test_the_diagnosis_is_the_injected_fault(cli_baseline, name):
    result = fdi.Baseline.load(cli_baseline).diagnose(EXAMPLES / name)
    d = result.diagnosis
    assert (d.cls, d.sensor, d.actuator) == INJECTED[name]
    assert d.faulty
    assert d.trace and all(isinstance(line, str) for line in d.trace)


@pytest.mark.parametrize("name", FAULTY_SETS)
def test_arrays_give_the_clis_diagnosis_and_coefficients(cli, cli_baseline, tmp_path, name):
    """Arrays parsed by numpy (not fdi's reader) from the same files, sampled at the 0.02 s
    the fixtures were written with."""
    cli_json, _ = cli_diagnosis(cli, cli_baseline, EXAMPLES / name, tmp_path)
    expected = json.loads(cli_json)
    tests = []
    for path in sorted((EXAMPLES / name).glob("*.csv")):
        table = np.loadtxt(path, delimiter=",", skiprows=1)
        tests.append((table[:, 1:4], table[:, 4:9]))
    result = fdi.Baseline.load(cli_baseline).diagnose(tests, dt=0.02)
    got = result.to_dict()
    assert got["diagnosis"] == expected["diagnosis"]
    assert set(result.coefficients) == set(expected["coefficients"])
    worst = max(
        relative_difference(result.coefficients[k], v)
        for k, v in expected["coefficients"].items()
    )
    assert worst <= 1e-12, worst
    assert got["settings"]["current"] == "(tests given in Python)"
    assert got["settings"]["current_files"] == len(tests)


def test_a_python_baseline_loads_in_the_cli_and_diagnoses_alike(cli, cli_baseline, tmp_path):
    built = fdi.Baseline.from_tests(EXAMPLES / "healthy")
    saved = tmp_path / "python-baseline.json"
    built.save(saved)
    # The file holds the CLI's baseline, value for value; only the writer differs.
    ours, theirs = json.loads(saved.read_text()), json.loads(cli_baseline.read_text())
    assert ours.pop("created_by").endswith("(Python)")
    assert theirs.pop("created_by").startswith("fdi ")
    assert ours == theirs
    # The CLI diagnoses with it as with its own.
    current = EXAMPLES / "sensor-2-damaged"
    cli_json, _ = cli_diagnosis(cli, saved, current, tmp_path)
    assert fdi.Baseline.load(saved).diagnose(current).to_json() == cli_json
    # Diagnosed straight from memory, only the report's note of a baseline file differs.
    direct = built.diagnose(current).to_dict()
    from_file = json.loads(cli_json)
    assert direct["settings"].pop("baseline") is None
    assert from_file["settings"].pop("baseline") == str(saved)
    assert direct == from_file


def test_a_cli_baseline_loads_in_python_and_saves_back_unchanged(cli_baseline, tmp_path):
    loaded = fdi.Baseline.load(cli_baseline)
    copy = tmp_path / "copy.json"
    loaded.save(copy)
    assert json.loads(copy.read_text()) == json.loads(cli_baseline.read_text())
    assert loaded.inputs == 3 and loaded.outputs == 5 and loaded.dt == pytest.approx(0.02)
    assert loaded.realizations == 5
    assert len(loaded.healthy_files) == 5
    assert "order 10" in str(loaded)


def test_a_list_of_files_builds_the_baseline_of_their_directory():
    files = sorted((EXAMPLES / "healthy").glob("*.csv"))
    listed = json.loads(fdi.Baseline.from_tests(files).to_json())
    whole = json.loads(fdi.Baseline.from_tests(EXAMPLES / "healthy").to_json())
    assert listed.pop("healthy_directory") == "(tests given in Python)"
    whole.pop("healthy_directory")
    assert listed == whole


def test_frequencies_and_warnings_are_the_reports(cli_baseline):
    result = fdi.Baseline.load(cli_baseline).diagnose(EXAMPLES / "structural")
    report = result.to_dict()
    np.testing.assert_array_equal(
        result.frequencies["healthy"], report["frequencies_hz"]["healthy"]
    )
    np.testing.assert_array_equal(
        result.frequencies["current"], report["frequencies_hz"]["current"]
    )
    assert result.warnings == report["warnings"]
    assert result.false_alarm == report["false_alarm"]
    # The structural change moved the first mode up: 2.53 Hz -> 2.77 Hz (README).
    assert result.frequencies["current"][0] == pytest.approx(2.77174, abs=1e-4)


def test_a_baseline_pickles_as_its_file(cli_baseline):
    loaded = fdi.Baseline.load(cli_baseline)
    copy = pickle.loads(pickle.dumps(loaded))
    assert copy.to_json() == loaded.to_json() == fdi.Baseline.from_json(loaded.to_json()).to_json()
    current = EXAMPLES / "actuator-2-dead"
    assert copy.diagnose(current).to_json() == loaded.diagnose(current).to_json()
    with pytest.raises(fdi.BaselineError, match="^the baseline text: not a valid baseline file"):
        fdi.Baseline.from_json("{}")
