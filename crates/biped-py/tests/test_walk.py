"""`biped.walk` and `biped.gait` against `biped walk --json` and `biped gait show --json`: bit
for bit."""

from __future__ import annotations

import numpy as np
import pytest

import biped

STEP_FIELDS = ["duration", "length", "speed", "s_plus", "s_minus"]


def compare_steps(w, ref):
    for field in STEP_FIELDS:
        expected = np.array([s[field] for s in ref["steps"]], dtype=float)
        np.testing.assert_array_equal(w[field], expected, err_msg=field)
    assert w["outcome"] == ref["outcome"]
    assert w["steps_completed"] == len(ref["steps"])
    assert w["completed"] == (ref["outcome"]["kind"] == "completed")


@pytest.mark.parametrize(
    "subject,version,seed,sim,steps",
    [
        ("average", 3, 2016, 0, 40),
        ("slow", 2, 7, 3, 30),
        ("fast", 1, 2016, 1, 30),  # version 1 falls within ten steps
    ],
)
def test_walk_equals_cli(run_json, subject, version, seed, sim, steps):
    ref = run_json(
        "walk",
        "--subject", subject,
        "--version", str(version),
        "--seed", str(seed),
        "--sim", str(sim),
        "--steps", str(steps),
    )
    w = biped.walk(subject, version, seed, steps, walk=sim)
    compare_steps(w, ref)
    np.testing.assert_array_equal(
        w["max_magnitude"], np.array([s["max_magnitude"] for s in ref["steps"]], dtype=float)
    )
    assert w["draws"] == ref["draws"]
    assert (w["version"], w["seed"], w["walk"]) == (version, seed, sim)


def test_fall_is_reported(run_json):
    w = biped.walk("fast", 1, 2016, 30, walk=1)
    assert not w["completed"]
    assert w["outcome"]["kind"] == "fell"
    assert w["outcome"]["direction"] in ("forward", "backward", "other")


def test_walk_without_contact_checks_equals_cli(run_json):
    ref = run_json(
        "walk", "--subject", "average", "--version", "2", "--steps", "25", "--no-contact-checks"
    )
    w = biped.walk("average", 2, 2016, 25, contact_checks=False)
    compare_steps(w, ref)


def test_periodic_walk_equals_cli(run_json):
    ref = run_json("walk", "--subject", "slow", "--steps", "6")
    w = biped.walk("slow", "periodic", steps=6)
    compare_steps(w, ref)
    assert w["version"] == "periodic"


@pytest.mark.parametrize("version", ["periodic", 3])
def test_recorded_walk_has_the_same_steps(version):
    plain = biped.walk("average", version, 2016, 8)
    rec = biped.walk("average", version, 2016, 8, record=True)
    for field in STEP_FIELDS:
        np.testing.assert_array_equal(plain[field], rec[field])
    m = len(rec["t"])
    assert rec["q"].shape == (m, 6) and rec["dq"].shape == (m, 6)
    assert rec["ground_reaction"].shape == (m, 2) and rec["swing_height"].shape == (m,)
    assert np.all(np.diff(rec["t"]) >= 0)
    assert set(rec["step"]) == set(range(rec["steps_completed"]))
    assert rec["t"][-1] == pytest.approx(rec["duration"].sum(), rel=1e-12)
    assert "t" not in plain


@pytest.mark.parametrize("subject", ["slow", "average", "fast"])
def test_gait_equals_cli(run_json, subject):
    ref = run_json("gait", "show", "--subject", subject)
    g = biped.gait(subject)
    assert g["t_star"] == g["step_period"] == ref["step_period"]
    np.testing.assert_array_equal(g["q_plus"], np.array(ref["fixed_point"]["q"]))
    np.testing.assert_array_equal(g["dq_plus"], np.array(ref["fixed_point"]["dq"]))
    np.testing.assert_array_equal(g["alpha"], np.array(ref["alpha"]))
    assert g["alpha"].shape[0] == 5
    assert g["restricted_eigenvalue"] == ref["restricted_eigenvalue"]
    eig = np.array([complex(e["re"], e["im"]) for e in ref["eigenvalues"]])
    np.testing.assert_array_equal(g["eigenvalues"], eig)
    assert [g["theta_plus"], g["theta_minus"]] == ref["theta"]
    assert g["fit_errors"] == ref["fit_errors"]
    for key in ["speed", "stride_period", "step_length", "late_touchdown_normal"]:
        assert g[key] == ref[key], key
