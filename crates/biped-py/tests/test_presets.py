"""Presets (docs/presets.md): `preset="adult"` is the default, `preset="paper"` matches the
program's `--preset paper`, and an unknown preset is a ValueError naming the allowed ones."""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

import biped

from conftest import REPO

UNKNOWN = [
    lambda: biped.walk("average", 3, steps=5, preset="children"),
    lambda: biped.walk("average", steps=5, preset="Adult"),
    lambda: biped.table1(sims=1, steps=5, preset="children"),
    lambda: biped.human_likeness(strides=5, preset="children"),
]


@pytest.mark.parametrize("call", UNKNOWN)
def test_an_unknown_preset_names_the_allowed_ones(call):
    with pytest.raises(ValueError, match=r"`preset`: unknown preset `\w+`: allowed paper, adult"):
        call()


def test_adult_is_the_default():
    plain = biped.walk("slow", 2, 7, 12, walk=1)
    adult = biped.walk("slow", 2, 7, 12, walk=1, preset="adult")
    np.testing.assert_array_equal(plain["duration"], adult["duration"])
    assert plain["draws"] == adult["draws"]
    t = biped.table1(sims=1, steps=10, versions=[1], subjects=["fast"], preset="adult")
    assert "preset" not in t.spec


def test_paper_preset_walk_equals_cli(run_json):
    ref = run_json(
        "walk", "--subject", "average", "--version", "3", "--steps", "15", "--preset", "paper"
    )
    assert ref["preset"] == "paper"
    w = biped.walk("average", 3, 2016, 15, preset="paper")
    for field in ["duration", "length", "speed", "s_plus", "s_minus"]:
        expected = np.array([s[field] for s in ref["steps"]], dtype=float)
        np.testing.assert_array_equal(w[field], expected, err_msg=field)
    assert w["draws"] == ref["draws"]


def test_paper_preset_table1_equals_cli(cli, tmp_path):
    out = tmp_path / "study"
    subprocess.run(
        [
            str(cli), "table1", "--sims", "2", "--steps", "15", "--seed", "3",
            "--subjects", "fast", "--versions", "1,2", "--preset", "paper", "--out", str(out),
        ],
        check=True,
        capture_output=True,
        cwd=REPO,
    )
    ref = json.loads((out / "table1.json").read_text())
    t = biped.table1(sims=2, steps=15, seed=3, versions=[1, 2], subjects=["fast"], preset="paper")
    assert t.spec == ref["spec"]
    assert t.spec["preset"] == "paper"
    assert list(t) == ref["rows"]


def test_paper_preset_human_likeness():
    h = biped.human_likeness(strides=10, preset="paper")
    assert h["spec"]["preset"] == "paper"
    assert "preset" not in biped.human_likeness(strides=10)["spec"]
