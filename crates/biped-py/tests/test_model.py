"""`biped.Model` against `biped eom --json`: the same numbers, bit for bit where the program
prints the same quantity, and to rounding for `dynamics()`, whose factored form
(docs/benchmarks.md) sums the same terms in another order."""

from __future__ import annotations

import json

import numpy as np
import pytest

import biped

MODELS = {"human6": 6, "compass": 2, "roundfoot": 2, "threelink": 3}


def state(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.uniform(-0.6, 0.6, n), rng.uniform(-2.0, 2.0, n)


def csv(x: np.ndarray) -> str:
    # repr() of a float is the shortest text that reads back as the same float.
    return ",".join(repr(float(v)) for v in x)


def eom(run_json, name, q, dq, *extra):
    return run_json("eom", "--model", name, "--q", csv(q), "--dq", csv(dq), *extra)


@pytest.mark.parametrize("name", sorted(MODELS))
@pytest.mark.parametrize("seed", [1, 2])
def test_model_equals_eom(run_json, name, seed):
    n = MODELS[name]
    q, dq = state(n, seed)
    ref = eom(run_json, name, q, dq)
    m = biped.Model(name)
    assert m.name == name and m.dof == n and m.coordinates == ref["coordinates"]
    np.testing.assert_array_equal(m.mass_matrix(q), np.array(ref["mass_matrix"]))
    np.testing.assert_array_equal(m.coriolis(q, dq), np.array(ref["coriolis"]))
    np.testing.assert_array_equal(m.gravity(q), np.array(ref["gravity"]))
    np.testing.assert_array_equal(m.hip(q), np.array(ref["hip"]))
    assert m.kinetic_energy(q, dq) == ref["kinetic_energy"]
    assert m.potential_energy(q) == ref["potential_energy"]
    assert m.energy(q, dq) == ref["kinetic_energy"] + ref["potential_energy"]
    np.testing.assert_array_equal(
        m.forward_dynamics(q, dq), np.array(ref["passive_acceleration"])
    )
    d, bias = m.dynamics(q, dq)
    big_d = np.array(ref["mass_matrix"])
    expected_bias = np.array(ref["coriolis"]) @ dq + np.array(ref["gravity"])
    scale = np.abs(big_d).max()
    np.testing.assert_allclose(d, big_d, rtol=1e-13, atol=1e-13 * scale)
    np.testing.assert_allclose(
        bias, expected_bias, rtol=1e-12, atol=1e-12 * np.abs(expected_bias).max()
    )


@pytest.mark.parametrize("subject", ["slow", "average", "fast"])
def test_human_subjects_equal_eom(run_json, subject):
    q, dq = state(6, 7)
    ref = eom(run_json, "human6", q, dq, "--subject", subject)
    m = biped.Model("human6", subject=subject)
    np.testing.assert_array_equal(m.mass_matrix(q), np.array(ref["mass_matrix"]))
    np.testing.assert_array_equal(
        m.forward_dynamics(q, dq), np.array(ref["passive_acceleration"])
    )


@pytest.mark.parametrize("name", sorted(MODELS))
def test_params_equal_eom_params_file(run_json, tmp_path, name):
    n = MODELS[name]
    q, dq = state(n, 3)
    base = biped.Model(name).params
    changed = {"g": base["g"] * 1.1}
    m = biped.Model(name, params=changed)
    assert m.params == {**base, **changed}
    path = tmp_path / "params.json"
    path.write_text(json.dumps(m.params))
    ref = eom(run_json, name, q, dq, "--params", str(path))
    np.testing.assert_array_equal(m.gravity(q), np.array(ref["gravity"]))
    np.testing.assert_array_equal(m.coriolis(q, dq), np.array(ref["coriolis"]))
    np.testing.assert_array_equal(
        m.forward_dynamics(q, dq), np.array(ref["passive_acceleration"])
    )


@pytest.mark.parametrize("name", sorted(MODELS))
def test_vectorised_equals_one_by_one(name):
    n = MODELS[name]
    rng = np.random.default_rng(11)
    q = rng.uniform(-0.6, 0.6, (200, n))
    dq = rng.uniform(-2, 2, (200, n))
    u = rng.uniform(-5, 5, (200, n))
    m = biped.Model(name)
    d, bias = m.dynamics(q, dq)
    assert d.shape == (200, n, n) and bias.shape == (200, n)
    acc = m.forward_dynamics(q, dq, u)
    energy = m.energy(q, dq)
    assert acc.shape == (200, n) and energy.shape == (200,)
    for k in range(0, 200, 17):
        dk, bk = m.dynamics(q[k], dq[k])
        np.testing.assert_array_equal(d[k], dk)
        np.testing.assert_array_equal(bias[k], bk)
        np.testing.assert_array_equal(acc[k], m.forward_dynamics(q[k], dq[k], u[k]))
        assert energy[k] == m.energy(q[k], dq[k])
    np.testing.assert_array_equal(m.mass_matrix(q)[5], m.mass_matrix(q[5]))
    # Lists and non-contiguous arrays are accepted too.
    np.testing.assert_array_equal(m.dynamics(list(q[3]), list(dq[3]))[0], d[3])
    qt = np.asfortranarray(q)
    np.testing.assert_array_equal(m.dynamics(qt, dq)[1], bias)


def test_forward_dynamics_solves_the_equations():
    m = biped.Model("human6")
    q, dq = state(6, 5)
    u = np.array([0.0, 10.0, -5.0, 3.0, 1.0, -2.0])
    acc = m.forward_dynamics(q, dq, u)
    d, bias = m.dynamics(q, dq)
    np.testing.assert_allclose(d @ acc + bias, u, atol=1e-9)
    assert m.total_mass == pytest.approx(70.0)
