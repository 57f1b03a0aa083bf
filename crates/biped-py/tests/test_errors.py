"""Bad input raises ValueError naming the field (and the allowed range), never a crash."""

from __future__ import annotations

import math

import numpy as np
import pytest

import biped

Q6 = np.zeros(6)

BAD = [
    (lambda: biped.Model("nope"), "`name`"),
    (lambda: biped.Model("compass", subject="slow"), "`subject`"),
    (lambda: biped.Model("human6", subject="tall"), "`subject`"),
    (lambda: biped.Model("human6", params={"m_hat": -1.0}), "`m_hat`"),
    (lambda: biped.Model("human6", params={"m_hat": math.nan}), "`m_hat`"),
    (lambda: biped.Model("compass", params={"legs": 3.0}), "`legs`"),
    (lambda: biped.Model("compass", params={"slope": 2.0}), "`slope`"),
    (lambda: biped.Model("compass", params={"a": "long"}), "`a`"),
    (lambda: biped.Model("human6").dynamics(np.zeros(5), Q6), "`q`"),
    (lambda: biped.Model("human6").dynamics(Q6, np.zeros(7)), "`dq`"),
    (lambda: biped.Model("human6").dynamics(np.zeros((4, 6)), np.zeros((3, 6))), "`dq`"),
    (lambda: biped.Model("human6").dynamics(np.zeros((2, 2, 6)), np.zeros((2, 2, 6))), "`q`"),
    (lambda: biped.Model("human6").dynamics(np.full(6, np.nan), Q6), "`q`"),
    (lambda: biped.Model("human6").dynamics(Q6, np.array([0, 0, 0, np.inf, 0, 0])), "`dq`"),
    (lambda: biped.Model("human6").energy(np.zeros((3, 6)), np.full((3, 6), 1e300)), "`energy[0]` is not finite"),
    (lambda: biped.Model("human6").forward_dynamics(Q6, Q6, np.zeros(5)), "`u`"),
    (lambda: biped.Model("human6").dynamics(np.zeros((2, 6)), np.full((2, 6), 1e300)), "`bias[0]"),
    (lambda: biped.Model("human6").dynamics(Q6, np.full(6, 1e300)), "`bias"),
    (lambda: biped.gait("medium"), "`subject`"),
    (lambda: biped.walk("average", 4), "`version`"),
    (lambda: biped.walk("average", 3, steps=0), "`steps`"),
    (lambda: biped.walk("average", 3, steps=-5), "`steps`"),
    (lambda: biped.walk("average", 3, seed=-1), "`seed`"),
    (lambda: biped.walk("average", 3, walk=-1), "`walk`"),
    (lambda: biped.walk("average", 3, steps=10**6, record=True), "`steps`"),
    (lambda: biped.resample([0.0, 1.0], [0.0, 1.0], 1.0, 0.0), "t0"),
    (lambda: biped.table1(sims=0), "`sims`"),
    (lambda: biped.table1(steps=10**9), "`steps`"),
    (lambda: biped.table1(versions=[4]), "`versions`"),
    (lambda: biped.table1(versions=[]), "`--versions`"),
    (lambda: biped.table1(versions=[1, 1]), "`--versions"),
    (lambda: biped.table1(subjects=["slow", "slow"]), "`--subjects"),
    (lambda: biped.table1(threads=-1), "`threads`"),
    (lambda: biped.human_likeness(strides=0), "`strides`"),
    (lambda: biped.dfa(np.ones(10)), "`dfa series`"),
    (lambda: biped.dfa(np.r_[np.ones(200), np.nan]), "`dfa series`"),
    (lambda: biped.summary([1.0]), "`x`"),
    (lambda: biped.summary(np.ones((3, 3))), "`x`"),
    (lambda: biped.gait_measures(np.ones(40), np.ones(39), np.ones(40)), "`step lengths`"),
    (lambda: biped.stance_reaction(np.ones(100)), "`stance`"),
    (lambda: biped.cycle_variability(np.ones((3, 100))), "`strides`"),
]


@pytest.mark.parametrize("call,field", BAD, ids=[f for _, f in BAD])
def test_bad_input_names_the_field(call, field):
    with pytest.raises(ValueError) as e:
        call()
    assert field in str(e.value)


def test_out_of_range_names_the_range():
    with pytest.raises(ValueError, match="allowed 1 to"):
        biped.walk("average", 3, steps=0)
    with pytest.raises(ValueError, match=r"out of range: allowed"):
        biped.Model("compass", params={"m_leg": 0.0})
