"""Arrays in any layout give the same answer; records round-trip; simulations are those of
`fdi simulate`; the GIL is released while fdi computes."""

import threading
import time

import numpy as np
import pytest

import fdi
from conftest import EXAMPLES, FIVE_DOF


@pytest.fixture(scope="module")
def record():
    return fdi.read(EXAMPLES / "healthy" / "test-002.csv")


def test_c_fortran_strided_and_float32_arrays_give_one_answer(record):
    u, y = np.ascontiguousarray(record.u), np.ascontiguousarray(record.y)
    reference = fdi.identify(u, y, record.dt).to_json()
    assert fdi.identify(np.asfortranarray(u), np.asfortranarray(y), record.dt).to_json() == reference
    # A strided view (every column of a wider array) is copied, then read the same.
    wide = np.empty((u.shape[0], 2 * u.shape[1]))
    wide[:, ::2] = u
    assert fdi.identify(wide[:, ::2], y, record.dt).to_json() == reference
    assert fdi.identify(u.tolist(), y.tolist(), record.dt).to_json() == reference
    # float32 is converted: the answer of the float64 array holding the same values.
    u32, y32 = u.astype(np.float32), y.astype(np.float32)
    assert (
        fdi.identify(u32, y32, record.dt).to_json()
        == fdi.identify(u32.astype(np.float64), y32.astype(np.float64), record.dt).to_json()
    )


def test_a_one_dimensional_array_is_one_channel(record):
    one = fdi.identify(record.u[:, 0], record.y, record.dt, order=4)
    column = fdi.identify(record.u[:, :1], record.y, record.dt, order=4)
    assert one.B.shape == (4, 1) and one.to_json() == column.to_json()


def test_records_are_their_arrays_and_their_csv(record):
    text = (EXAMPLES / "healthy" / "test-002.csv").read_text()
    table = np.loadtxt(EXAMPLES / "healthy" / "test-002.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(record.u, table[:, 1:4])
    np.testing.assert_array_equal(record.y, table[:, 4:9])
    np.testing.assert_allclose(record.t, table[:, 0], rtol=0, atol=1e-12)
    assert record.samples == 500 and record.dt == pytest.approx(0.02)
    again = fdi.Record(table[:, 1:4], table[:, 4:9], 0.02)
    np.testing.assert_array_equal(again.y, record.y)
    # The fixture was written with 5 significant digits.
    assert again.to_csv(precision=5).splitlines()[1:] == text.splitlines()[1:]


@pytest.mark.parametrize("faults", [[], ["sensor:2:gain=0.2", "spring:3:scale=0.8"]])
def test_simulate_gives_the_records_of_fdi_simulate(cli, tmp_path, faults):
    options = dict(duration=4.0, dt=0.02, noise=0.05, tests=3, seed=7)
    records = fdi.simulate(FIVE_DOF, faults=faults, **options)
    out = tmp_path / "sim"
    fault_args = [a for f in faults for a in ("--fault", f)]
    cli("simulate", "--model", FIVE_DOF, "--duration", 4, "--dt", 0.02, "--noise", 0.05,
        "--tests", 3, "--seed", 7, *fault_args, "--out", out)
    files = sorted(out.glob("test-*.csv"))
    assert len(files) == len(records) == 3
    for rec, path in zip(records, files):
        assert rec.to_csv() == path.read_text()
        table = np.loadtxt(path, delimiter=",", skiprows=1)
        np.testing.assert_array_equal(rec.u, table[:, 1:4])
        np.testing.assert_array_equal(rec.y, table[:, 4:9])
    # The model as text is the model.
    text = FIVE_DOF.read_text()
    np.testing.assert_array_equal(fdi.simulate(text, faults=faults, **options)[2].y, records[2].y)


def test_records_serve_as_tests():
    healthy = fdi.simulate(FIVE_DOF, duration=10, dt=0.02, noise=0.02, tests=6, seed=1)
    baseline = fdi.Baseline.from_tests(healthy)
    faulty = fdi.simulate(FIVE_DOF, duration=10, dt=0.02, noise=0.02, tests=2, seed=50,
                          faults=["sensor:4:dead"])
    d = baseline.diagnose(faulty).diagnosis
    assert (d.cls, d.sensor) == ("sensor", 4)
    # Arrays of the same records, sampled at the baseline's interval by default.
    d = baseline.diagnose([(r.u, r.y) for r in faulty]).diagnosis
    assert (d.cls, d.sensor) == ("sensor", 4)


def test_the_gil_is_released_while_fdi_computes():
    """Another Python thread runs during a baseline: it could not if the call held the GIL."""
    tests = fdi.simulate(FIVE_DOF, duration=60, dt=0.02, noise=0.05, tests=30, seed=2)
    inside, call = threading.Event(), {}

    def build():
        inside.set()
        start = time.perf_counter()
        fdi.Baseline.from_tests(tests)
        call["seconds"] = time.perf_counter() - start

    worker = threading.Thread(target=build)
    worker.start()
    inside.wait()
    ticks = 0
    while worker.is_alive():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    seconds = call["seconds"]
    assert seconds > 0.2, f"the baseline took {seconds:.3f} s, too quick to tell"
    # About one tick per millisecond while the GIL is free, none while a call holds it.
    assert ticks > 0.3 * 1000 * seconds, (ticks, seconds)
