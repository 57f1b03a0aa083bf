"""The two-domain gaits with a finite double support from Python, against the `biped` program
(`biped gait show --double-support --json`, `biped walk --double-support --json`)."""

from __future__ import annotations

import numpy as np
import pytest

import biped


@pytest.mark.parametrize("subject", ["slow", "average", "fast"])
def test_gait_double_support_equals_cli(run_json, subject):
    ref = run_json("gait", "show", "--subject", subject, "--double-support")
    g = biped.gait(subject, double_support=True)
    assert g["domains"] == ["double_support", "single_support"]
    for key in [
        "double_support_fraction",
        "toe_off_percent",
        "grf_peak_per_leg_bw",
        "grf_valley_per_leg_bw",
        "grf_peak_total_bw",
        "fit_rms_deg",
        "ankle_fit_rms_deg",
        "restricted_eigenvalue",
        "step_period",
    ]:
        assert g[key] == ref[key], key
    assert 0.09 <= g["double_support_fraction"] <= 0.15


def test_walk_double_support_equals_cli(run_json):
    ref = run_json("walk", "--subject", "average", "--double-support", "--steps", "20")
    w = biped.walk("average", steps=20, double_support=True)
    assert w["completed"] and w["steps_completed"] == 20
    for field, key in [
        ("duration", "duration"),
        ("double_support_duration", "double_support"),
        ("speed", "speed"),
    ]:
        expected = np.array([s[key] for s in ref["steps"]], dtype=float)
        np.testing.assert_array_equal(w[field], expected, err_msg=field)


def test_walk_double_support_records_both_feet():
    w = biped.walk("slow", steps=2, double_support=True, record=True)
    n = len(w["t"])
    assert w["force_stance"].shape == (n, 2) and w["force_other"].shape == (n, 2)
    assert w["q"].shape == (n, 6)
    single = np.array([d == "single_support" for d in w["domain"]])
    assert single.any() and (~single).any()
    # One foot in single support, both in double support.
    assert np.all(w["force_other"][single] == 0.0)
    assert np.all(w["force_other"][~single][:, 1] >= -1e-6)
    assert np.all(w["force_stance"][:, 1] > 0.0)


def test_walk_double_support_version_equals_cli(run_json):
    ref = run_json(
        "walk", "--subject", "fast", "--double-support", "--version", "3",
        "--steps", "15", "--seed", "4",
    )
    w = biped.walk("fast", version=3, seed=4, steps=15, double_support=True)
    assert w["double_support"] is True
    expected = np.array([s["duration"] for s in ref["steps"]], dtype=float)
    np.testing.assert_array_equal(w["duration"], expected)
    assert len(w["double_support_draws"]) == len(ref["double_support_draws"])
    # Recording a variability walk with double support is not offered yet: a clear error.
    with pytest.raises(ValueError, match="double_support"):
        biped.walk("average", version=3, double_support=True, record=True)


def test_table1_and_human_likeness_double_support_equal_cli(run_json):
    t = biped.table1(sims=2, steps=10, seed=3, versions=[3], subjects=["slow"], double_support=True)
    assert t.spec["double_support"] is True
    ref = run_json(
        "human-likeness", "--subject", "slow", "--strides", "20", "--double-support",
    )
    h = biped.human_likeness("slow", strides=20, double_support=True)
    assert h["spec"]["double_support"] is True
    assert h["measures"] == ref["measures"]
