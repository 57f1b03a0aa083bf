"""The human-likeness measures on NumPy series, against `biped dfa --json` and
`biped human-likeness --json`."""

from __future__ import annotations

import numpy as np
import pytest

import biped

from conftest import REPO

SERIES = REPO / "fixtures" / "nonan-stride-intervals" / "s206_selfpaced.csv"


def test_dfa_equals_cli(run_json):
    ref = run_json("dfa", str(SERIES))
    x = np.loadtxt(SERIES, delimiter=",", ndmin=2)[:, -1]
    d = biped.dfa(x)
    assert d["alpha"] == ref["dfa"]["alpha"]
    assert list(d["box_sizes"]) == ref["dfa"]["box_sizes"]
    np.testing.assert_array_equal(d["fluctuations"], np.array(ref["dfa"]["fluctuations"]))
    assert biped.summary(x) == ref["intervals"]
    assert biped.lag1_autocorrelation(x) == ref["lag1"]
    assert list(biped.dfa_box_sizes(len(x))) == ref["dfa"]["box_sizes"]
    d2 = biped.dfa(x, box_sizes=[16, 32, 64])
    assert list(d2["box_sizes"]) == [16, 32, 64]


def test_measures_of_a_walk():
    w = biped.walk("average", 3, 2016, 60)
    g = biped.gait_measures(w["duration"], w["length"], w["speed"])
    s = biped.strides(w["duration"])
    assert g["strides"] == len(s) == 25
    assert g["stride_time"]["mean"] == pytest.approx(s.mean(), rel=1e-12)
    assert g["stride_time_dfa"] is None  # 25 strides: too short for DFA
    assert biped.dfa_min_len() == 153


def test_curves():
    t = np.linspace(0.0, 1.0, 50)
    y = np.sin(t)
    r = biped.resample(t, y, 0.0, 1.0)
    assert r.shape == (101,) and r[0] == y[0] and r[-1] == y[-1]
    strides = np.stack([r, r + 0.1, r - 0.1])
    v = biped.cycle_variability(strides)
    assert v["strides"] == 3 and len(v["sd"]) == 101
    assert v["mean_sd"] == pytest.approx(0.1, rel=1e-9)
    assert biped.rms_difference(r, r + 0.5) == pytest.approx(0.5)
    stance = np.sin(np.linspace(0, np.pi, 101))
    s = biped.stance_reaction(stance, reference=stance)
    assert s["peak_at_percent"] == 50.0 and s["rms_difference_bw"] == 0.0


def test_human_likeness_equals_cli(run_json):
    ref = run_json("human-likeness", "--subject", "slow", "--strides", "160", "--seed", "5")
    h = biped.human_likeness("slow", 3, strides=160, seed=5)
    assert h == ref
