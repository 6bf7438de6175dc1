"""`fdi.identify` against the analytical modes of a model and against `fdi identify`."""

import json

import numpy as np
import pytest
import scipy.linalg

import fdi
from conftest import EXAMPLES

MASSES = [2.0, 1.0, 1.5]
SPRINGS = [4.0e3, 2.0e3, 3.0e3, 1.0e3]
DAMPING = [0.02, 0.015, 0.01]

#: A chain fixed at both ends: springs ground-m1, m1-m2, m2-m3, m3-ground; forces at masses 1
#: and 3, a displacement sensor on every mass.
CHAIN = f"""
name = "three-dof"
[structure]
kind = "chain"
masses = {MASSES}
springs = {SPRINGS}
grounded = "both"
[damping]
modal = {DAMPING}
[[actuators]]
dof = 1
[[actuators]]
dof = 3
[[sensors]]
dof = 1
quantity = "displacement"
[[sensors]]
dof = 2
quantity = "displacement"
[[sensors]]
dof = 3
quantity = "displacement"
"""


def analytical_frequencies_hz():
    """Undamped natural frequencies from M and K, assembled here from the chain."""
    k1, k2, k3, k4 = SPRINGS
    stiffness = np.array(
        [[k1 + k2, -k2, 0.0], [-k2, k2 + k3, -k3], [0.0, -k3, k3 + k4]]
    )
    omega_squared = scipy.linalg.eigh(stiffness, np.diag(MASSES), eigvals_only=True)
    return np.sqrt(omega_squared) / (2 * np.pi)


@pytest.fixture(scope="module")
def exact_test():
    """20 s of noise-free white-noise response at 100 Hz."""
    (record,) = fdi.simulate(CHAIN, duration=20.0, dt=0.01, excitation="white", seed=3)
    return record


def test_an_exact_simulation_gives_the_analytical_modes(exact_test):
    r = fdi.identify(exact_test.u, exact_test.y, exact_test.dt)
    assert r.order == 6 and len(r.modes) == 3
    natural = np.array([m.natural_frequency_hz for m in r.modes])
    np.testing.assert_allclose(natural, analytical_frequencies_hz(), rtol=1e-9)
    # Modal damping as the model states it; the damped frequency follows from both.
    damping = np.array([m.damping_ratio for m in r.modes])
    np.testing.assert_allclose(damping, DAMPING, atol=1e-9)
    damped = np.array([m.frequency_hz for m in r.modes])
    np.testing.assert_allclose(damped, natural * np.sqrt(1 - damping**2), rtol=1e-12)
    for m in r.modes:
        assert m.oscillatory and m.stable
        assert m.mpc == pytest.approx(1.0, abs=1e-6)
        assert m.mac(m) == pytest.approx(1.0)
        assert m.shape.shape == (3,) and m.shape.dtype == np.complex128


def test_the_realization_reproduces_the_record(exact_test):
    """A, B, C, D simulated in numpy from the record's commands give its outputs."""
    r = fdi.identify(exact_test.u, exact_test.y, exact_test.dt)
    assert r.A.shape == (6, 6) and r.B.shape == (6, 2)
    assert r.C.shape == (3, 6) and r.D.shape == (3, 2)
    assert r.dt == exact_test.dt
    x = np.zeros(6)
    predicted = np.empty_like(exact_test.y)
    for k, u in enumerate(exact_test.u):
        predicted[k] = r.C @ x + r.D @ u
        x = r.A @ x + r.B @ u
    scale = np.abs(exact_test.y).max()
    assert np.abs(predicted - exact_test.y).max() < 1e-6 * scale
    # The eigenvalues of A are the modes' discrete poles.
    poles = np.log(np.linalg.eigvals(r.A)) / r.dt
    from_poles = np.sort(np.abs(poles[poles.imag > 0]) / (2 * np.pi))
    np.testing.assert_allclose(from_poles, analytical_frequencies_hz(), rtol=1e-9)


def test_a_fixed_order_is_kept(exact_test):
    r = fdi.identify(exact_test.u, exact_test.y, exact_test.dt, order=4, observer_order=5)
    assert r.order == 4 and r.observer_order == 5
    assert r.order_rule == "as configured"


def test_identify_gives_the_json_of_fdi_identify(cli, tmp_path):
    path = EXAMPLES / "healthy" / "test-001.csv"
    out = tmp_path / "identify.json"
    cli("identify", "--data", path, "--json", out)
    record = fdi.read(path)
    r = fdi.identify(record.u, record.y, record.dt)
    assert r.to_dict() == json.loads(out.read_text())
    assert r.to_json() == out.read_text()
    np.testing.assert_array_equal(r.A, np.array(r.to_dict()["a"]))
    assert len(r.hankel_singular_values) == len(r.to_dict()["hankel_singular_values"])
